// perigran run SCENE.toml --out DIR [--set section.key=value ...] [--force]
// perigran run --resume DIR [--set run.steps=N]
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <unistd.h>

#include "analysis/run_pool.h"
#include "cli/commands.h"
#include "cli/run_options.h"
#include "sim/hdf5/h5_error.h"
#include "sim/number_text.h"
#include "sim/observe/diagnostics.h"
#include "sim/session/folder_lock.h"
#include "sim/session/output_estimate.h"
#include "sim/session/run_end.h"
#include "sim/session/run_session.h"
#include "sim/session/run_start.h"

namespace perigran::cli {

namespace fs = std::filesystem;

bool load_scene_or_report(const std::string& path, const std::vector<std::string>& overrides,
                          Scene& scene) {
  try {
    scene = load_scene_file(path, overrides);
    return true;
  } catch (const SceneError& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return false;
  }
}

namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) {
  g_signal = sig;
}

struct RunArgs {
  std::string scene_path, out_dir, resume_dir;
  std::vector<std::string> overrides;
  bool force = false;
  bool print_scene = false;
  std::int64_t halt_after = -1; // tests: stop as if interrupted after this many steps
};

// The terminal's progress line: steps, rate, t, J/J̃ and the time left.
void print_progress(const Scene& scene, const ParticleState& s, std::int64_t first,
                    std::int64_t total, double elapsed) {
  const double rate = (s.step - first) / std::max(elapsed, 1e-9);
  std::fprintf(stderr, "\r  step %lld/%lld  %8.0f steps/s  t = %-9.1f  J/J~ = %+.3f  ETA %s ",
               static_cast<long long>(s.step), static_cast<long long>(total), rate, s.time,
               flux(scene, s) / scene.derived.J_tilde, clock_text((total - s.step) / rate).c_str());
}

// How the step loop ended (end_run records it), said on stderr; returns the exit status.
int report_end(RunSession& session, const Scene& scene, const fs::path& dir, const GuardTrip& trip,
               bool halted, bool terminal, double elapsed, std::int64_t first) {
  // --halt-after stands in for SIGINT.
  const std::string interrupted_by = halted     ? std::string("--halt-after")
                                     : g_signal ? (g_signal == SIGINT ? "SIGINT" : "SIGTERM")
                                                : std::string();
  const RunEnd end =
      end_run(session, dir, trip, interrupted_by, halted ? SIGINT : static_cast<int>(g_signal));
  const ParticleState& s = session.simulation().state();
  if (end.kind == RunEndKind::guard || end.kind == RunEndKind::interrupted) {
    if (terminal) std::fprintf(stderr, "\n");
    std::cerr << "perigran: " << end.message << "\n";
    return end.exit_status;
  }
  if (end.kind == RunEndKind::stopped) {
    if (terminal) std::fprintf(stderr, "\r%100s\r", "");
    std::cerr << "perigran: " << end.message << "\n";
  }
  if (terminal) {
    std::fprintf(stderr, "\r%100s\r", "");
    std::cerr << "perigran: " << s.step << " steps in " << clock_text(elapsed) << " ("
              << static_cast<long long>((s.step - first) / std::max(elapsed, 1e-9))
              << " steps/s); J/J~ = " << flux(scene, s) / scene.derived.J_tilde << "\n"
              << "  " << (dir / "run.h5").string() << "\n";
    if (session.writes_frames())
      std::cerr << "  " << (dir / "particles.pvd").string()
                << (scene.output.wall_frames ? " and wall.pvd" : "") << " (open in ParaView)\n";
  }
  return end.exit_status;
}

// `again`: the command that starts the run over, for a fault before its first checkpoint.
int execute(const Scene& scene, const fs::path& dir, bool resume, std::int64_t halt_after,
            const std::string& again = "") {
  const bool terminal = isatty(STDERR_FILENO);
  try {
    std::unique_ptr<RunSession> session =
        resume ? RunSession::resume(scene, dir) : RunSession::start(scene, dir);
    for (const auto& warning : session->warnings())
      std::cerr << "perigran: warning: " << warning << "\n"; // batch logs too, not only a terminal
    Simulation& sim = session->simulation();

    g_signal = 0;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const auto started = std::chrono::steady_clock::now();
    auto last_print = started;
    const std::int64_t total = scene.run.steps, first = sim.state().step;
    bool halted = false;
    auto progress = [&](const ParticleState& s) {
      if (g_signal) return false;
      if (halt_after >= 0 && s.step - first >= halt_after) return halted = true, false;
      if (!terminal) return true;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_print < std::chrono::milliseconds(250)) return true;
      last_print = now;
      print_progress(scene, s, first, total, std::chrono::duration<double>(now - started).count());
      return true;
    };
    const std::int64_t every = halt_after > 0 ? std::min<std::int64_t>(500, halt_after) : 500;
    const GuardTrip trip = sim.run(std::max<std::int64_t>(0, total - first), progress, every);
    session->finish();
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return report_end(*session, scene, dir, trip, halted, terminal, elapsed, first);
  } catch (const RunFileDamaged& e) {
    // Continued from step 0 instead: the same bytes, at the cost of the steps done.
    std::error_code ec;
    fs::rename(dir / "run.h5", dir / "run.h5.damaged", ec);
    std::cerr << "perigran: " << e.what()
              << "\n  the run is deterministic, so it is run again from step 0 to the same bytes ("
              << (ec ? "run.h5 replaced" : "the damaged file kept as run.h5.damaged") << ")\n";
    return execute(scene, dir, false, halt_after, again);
  } catch (const FolderBusy& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 2;
  } catch (const OutputError& e) {
    if (terminal) std::fprintf(stderr, "\n");
    const std::string what = std::string(e.what()).rfind("run.h5:", 0) == 0
                                 ? (dir / e.what()).string()
                                 : std::string(e.what());
    std::error_code ec;
    if (fs::exists(dir / "checkpoint.h5", ec))
      std::cerr
          << "perigran: " << what
          << "\n  everything up to the last checkpoint is on disk; once the cause is removed, "
             "continue with: perigran run --resume "
          << dir.string() << "\n";
    else
      std::cerr << "perigran: " << what
                << "\n  no checkpoint was written yet; once the cause is removed, start it again: "
                << again << "\n";
    return kExitOutputError;
  } catch (const std::exception& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 1;
  }
}

// What the run will write against the free space of its file system: said on stderr when it is
// large (100 MB and more), refused (false) when it exceeds the free space, unless `force`.
bool space_for(const Scene& scene, const fs::path& dir, std::int64_t first_step, bool force,
               const std::string& how_to_force) {
  const OutputEstimate estimate = estimate_outputs(scene, first_step);
  const double free = free_bytes(dir);
  const bool too_big = free >= 0 && estimate.total() > free;
  if (estimate.total() >= 1e8 || too_big)
    std::cerr << "perigran: " << dir.string() << ": the run will write about "
              << estimate.describe()
              << (free >= 0 ? "; " + human_bytes(free) + " are free there" : std::string()) << "\n";
  if (too_big && !force) {
    std::cerr << "perigran: " << dir.string()
              << ": refused: more than the free space; shorten the run (run.steps), write less "
                 "(output.frame_every, frames_per_period, fields_every, timeseries_every), choose "
                 "another folder, or "
              << how_to_force << "\n";
    return false;
  }
  return true;
}

int run(const RunArgs& args) {
  if (!args.resume_dir.empty()) {
    const fs::path dir = args.resume_dir;
    ResumePlan plan;
    try {
      plan = plan_resume(dir, args.overrides);
    } catch (const RunRefused& e) {
      std::cerr << e.what() << "\n";
      return 2;
    }
    if (!space_for(plan.scene, dir, plan.done, false, "free space and resume again")) return 2;
    if (!plan.nothing_to_do.empty()) {
      std::cerr << plan.nothing_to_do << "\n";
      return 0;
    }
    return execute(plan.scene, dir, true, args.halt_after);
  }
  if (args.print_scene) { // the resolved scene, and nothing run
    if (args.scene_path.empty()) {
      std::cerr << "perigran: --print-scene needs SCENE.toml\n";
      return 2;
    }
    Scene scene;
    if (!load_scene_or_report(args.scene_path, args.overrides, scene)) return 2;
    std::cout << scene.annotated_toml();
    return 0;
  }
  if (args.scene_path.empty() || args.out_dir.empty()) {
    std::cerr << "perigran: run needs SCENE.toml and --out DIR (or --resume DIR)\n";
    return 2;
  }
  Scene scene;
  if (!load_scene_or_report(args.scene_path, args.overrides, scene)) return 2;

  if (!space_for(scene, args.out_dir, 0, args.force, "pass --force to start anyway")) return 2;
  std::shared_ptr<FolderLock> lock;
  try {
    std::vector<std::string> notes;
    lock = prepare_run_folder(args.out_dir, args.force, notes);
    for (const auto& note : notes)
      std::cerr << "perigran run: " << note << "\n";
  } catch (const RunRefused& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  std::string again = "perigran run " + args.scene_path + " --out " + args.out_dir + " --force";
  for (const auto& o : args.overrides)
    again += " --set " + o;
  return execute(scene, args.out_dir, false, args.halt_after, again);
}

} // namespace

void add_run_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run one scene; write run.h5 and VTK frames into --out");
  cmd->add_option("scene", args->scene_path, "Scene file (TOML)");
  cmd->add_option("--out", args->out_dir, "Output directory");
  cmd->add_option("--set", args->overrides, "Override a scene key: section.key=value (repeatable)");
  cmd->add_flag("--force", args->force, "Overwrite the outputs of an earlier run in --out");
  cmd->add_flag("--print-scene", args->print_scene,
                "Print the resolved scene (every key, derived quantities as comments) as TOML and "
                "run nothing");
  cmd->add_option("--resume", args->resume_dir,
                  "Continue the run in this directory from its checkpoint.h5 (bit-identical)")
      ->excludes("--out")
      ->excludes("--force");
  // For tests, so not in --help (an empty group hides an option).
  cmd->add_option("--halt-after", args->halt_after,
                  "Stop as if interrupted after this many steps, writing a checkpoint (for tests)")
      ->group("");
  cmd->callback([args, &exit_status] { exit_status = run(*args); });
}

} // namespace perigran::cli
