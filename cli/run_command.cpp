// perigran run SCENE.toml --out DIR [--set section.key=value ...] [--force]
// perigran run --resume DIR [--set run.steps=N]
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <unistd.h>

#include "analysis/run_pool.h"
#include "cli/commands.h"
#include "sim/io/checkpoint.h"
#include "sim/io/run_file.h"
#include "sim/io/vtk_frames.h"
#include "sim/observe/jam_watch.h"
#include "sim/observe/section_crossings.h"
#include "sim/observe/timeseries.h"
#include "cli/output_folder.h"
#include "sim/run/preflight.h"
#include "sim/run/simulation.h"
#include "cli/run_options.h"
#include "sim/version.h"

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

std::string clock_text(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "--:--";
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buffer;
}

struct RunArgs {
  std::string scene_path, out_dir, resume_dir;
  std::vector<std::string> overrides;
  bool force = false;
  bool print_scene = false;
  std::int64_t halt_after = -1; // tests: stop as if interrupted after this many steps
};

// Everything attached to one run: the file, the observers, and the checkpoint that ties them.
struct RunOutputs {
  RunFile& file;
  std::shared_ptr<SectionCrossings> crossings;
  std::shared_ptr<FrameWriter> frames;
  std::shared_ptr<JamWatch> jam_watch; // only with run.stop_when = "jammed"
};

Checkpoint make_checkpoint(const Simulation& sim, RunOutputs& out) {
  out.file.flush(); // the checkpoint records what is on disk
  if (out.frames) out.frames->flush();
  Checkpoint c;
  c.scene_toml = sim.scene().to_toml();
  c.state = sim.state();
  c.stats = sim.contact_stats();
  if (const auto* history = sim.contact_history()) {
    c.springs = history->sorted();
    c.friction_evaluation = history->evaluation();
  }
  c.crossings = out.crossings->memory();
  c.run_file = out.file.lengths();
  if (out.jam_watch) c.jam_watch = out.jam_watch->memory();
  if (out.frames) {
    c.particle_frames = out.frames->particles().entries();
    if (out.frames->wall()) c.wall_frames = out.frames->wall()->entries();
  }
  return c;
}

// Writes a checkpoint every output.checkpoint_every steps.
class CheckpointWriter : public Observer {
public:
  CheckpointWriter(const Simulation& sim, RunOutputs& out, fs::path path)
      : sim_(sim), out_(out), path_(std::move(path)) {}
  void observe(const Snapshot& snap) override {
    if (snap.state.step == last_) return; // not twice for one step (e.g. at a resume)
    write_checkpoint(path_.string(), make_checkpoint(sim_, out_));
    last_ = snap.state.step;
  }

private:
  const Simulation& sim_;
  RunOutputs& out_;
  fs::path path_;
  std::int64_t last_ = -1;
};

int execute(const Scene& scene, const fs::path& dir, const Checkpoint* resume,
            std::int64_t halt_after) {
  const bool terminal = isatty(STDERR_FILENO);
  try {
    std::unique_ptr<RunFile> file_holder;
    std::unique_ptr<Simulation> sim_holder;
    if (resume) {
      file_holder = std::make_unique<RunFile>((dir / "run.h5").string(), resume->run_file);
      file_holder->log(resume->state.time, resume->state.step, "resume",
                       "resumed from checkpoint.h5 at step " + std::to_string(resume->state.step));
      sim_holder = std::make_unique<Simulation>(scene, resume->state);
      if (auto* history = sim_holder->contact_history())
        history->restore(resume->springs, resume->friction_evaluation);
      sim_holder->resume_from(resume->state, resume->stats);
    } else {
      file_holder = std::make_unique<RunFile>((dir / "run.h5").string(), scene);
      file_holder->log(0, 0, "start",
                       "perigran " + std::string(kVersion) + " run of " + scene.source +
                           " (N = " + std::to_string(scene.derived.N) +
                           ", N_wall = " + std::to_string(scene.derived.N_wall) + ", " +
                           to_string(scene.run.integrator) + ")");
      sim_holder = std::make_unique<Simulation>(scene);
      for (const auto& note : sim_holder->setup_notes())
        file_holder->log(0, 0, "setup", note);
      const Preflight checks = preflight(scene);
      for (const auto& warning : checks.warnings) {
        file_holder->log(0, 0, "warning", warning);
        std::cerr << "perigran: warning: " << warning
                  << "\n"; // batch logs too, not only a terminal
      }
    }
    RunFile& file = *file_holder;
    Simulation& sim = *sim_holder;

    RunOutputs out{file, nullptr, nullptr, nullptr};
    if (scene.run.stop_when == StopWhen::Jammed) {
      out.jam_watch = std::make_shared<JamWatch>(scene);
      if (resume && !resume->jam_watch.window.empty()) out.jam_watch->restore(resume->jam_watch);
      sim.attach(out.jam_watch, {JamWatch::stride(scene)});
    }
    sim.attach(std::make_shared<TimeseriesRecorder>(file), {scene.output.timeseries_every});
    out.crossings =
        std::make_shared<SectionCrossings>(scene.output.section_z, scene.tube.length,
                                           [&file](const CrossingEvent& e) { file.append(e); });
    if (resume) out.crossings->restore(resume->crossings);
    sim.attach(out.crossings, {1});
    if (scene.output.frame_every > 0) {
      out.frames = std::make_shared<FrameWriter>(dir.string(), scene);
      if (resume) {
        out.frames->particles().restore(resume->particle_frames);
        if (out.frames->wall()) out.frames->wall()->restore(resume->wall_frames);
      }
      sim.attach(out.frames, {scene.output.frame_every});
    }
    const fs::path checkpoint_path = dir / "checkpoint.h5";
    auto checkpoints = std::make_shared<CheckpointWriter>(sim, out, checkpoint_path);
    sim.attach(checkpoints, {scene.output.checkpoint_every});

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
      const double elapsed = std::chrono::duration<double>(now - started).count();
      const double rate = (s.step - first) / std::max(elapsed, 1e-9);
      std::fprintf(stderr, "\r  step %lld/%lld  %8.0f steps/s  t = %-9.1f  J/J~ = %+.3f  ETA %s ",
                   static_cast<long long>(s.step), static_cast<long long>(total), rate, s.time,
                   flux(scene, s) / scene.derived.J_tilde,
                   clock_text((total - s.step) / rate).c_str());
      return true;
    };
    const std::int64_t every = halt_after > 0 ? std::min<std::int64_t>(500, halt_after) : 500;
    const GuardTrip trip = sim.run(std::max<std::int64_t>(0, total - first), progress, every);
    sim.finish_observers();
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const auto& s = sim.state();
    if (trip) {
      file.log(s.time, s.step, "error",
               "stopped by a guard at step " + std::to_string(trip.step) + ": " + trip.what);
      file.close();
      if (terminal) std::fprintf(stderr, "\n");
      std::cerr << "perigran: run stopped at step " << trip.step << " (t = " << s.time
                << "): " << trip.what << "\n  outputs in " << dir.string()
                << " hold everything up to that step\n";
      return analysis::kGuardStopStatus;
    }
    if (g_signal || halted) {
      const std::string why =
          halted ? std::string("--halt-after") : (g_signal == SIGINT ? "SIGINT" : "SIGTERM");
      file.log(s.time, s.step, "end",
               "interrupted by " + why + " at step " + std::to_string(s.step) +
                   "; checkpoint written, continue with --resume");
      write_checkpoint(checkpoint_path.string(), make_checkpoint(sim, out));
      file.close();
      if (terminal) std::fprintf(stderr, "\n");
      std::cerr << "perigran: interrupted at step " << s.step
                << "; checkpoint written. Continue with: "
                << "perigran run --resume " << dir.string() << "\n";
      return halted ? 0 : 128 + static_cast<int>(g_signal);
    }
    if (!sim.stop_reason().empty()) {
      // The run's question is answered: recorded for the analysis, which treats the rest of the
      // planned run as jammed.
      file.log(s.time, s.step, "stop",
               "stopped at step " + std::to_string(s.step) + " of " + std::to_string(total) + ": " +
                   sim.stop_reason());
      if (terminal) std::fprintf(stderr, "\r%100s\r", "");
      std::cerr << "perigran: stopped at step " << s.step << " (t = " << s.time << ") of " << total
                << ": " << sim.stop_reason() << "\n";
    }
    file.log(s.time, s.step, "end",
             "finished " + std::to_string(s.step) +
                 " steps"); // no wall-clock time: same run, same bytes
    // A final checkpoint: `--resume DIR --set run.steps=M` then continues from the end, not from
    // the last periodic checkpoint (step 0 for a run shorter than output.checkpoint_every).
    write_checkpoint(checkpoint_path.string(), make_checkpoint(sim, out));
    file.close();
    if (terminal) {
      std::fprintf(stderr, "\r%100s\r", "");
      std::cerr << "perigran: " << s.step << " steps in " << clock_text(elapsed) << " ("
                << static_cast<long long>((s.step - first) / std::max(elapsed, 1e-9))
                << " steps/s); J/J~ = " << flux(scene, s) / scene.derived.J_tilde << "\n"
                << "  " << (dir / "run.h5").string() << "\n";
      if (out.frames)
        std::cerr << "  " << (dir / "particles.pvd").string()
                  << (scene.output.wall_frames ? " and wall.pvd" : "") << " (open in ParaView)\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 1;
  }
}

int run(const RunArgs& args) {
  if (!args.resume_dir.empty()) {
    const fs::path dir = args.resume_dir;
    Checkpoint checkpoint;
    Scene scene;
    try {
      std::error_code ec;
      if (!fs::is_directory(dir, ec))
        throw std::runtime_error(fs::exists(dir, ec) ? "not a folder" : "no such folder");
      checkpoint = read_checkpoint((dir / "checkpoint.h5").string());
      // Only the length of the run may change on resume; anything else would not continue it.
      for (const auto& o : args.overrides)
        if (o.rfind("run.steps=", 0) != 0)
          throw SceneError("--set " + o + ": only run.steps may be changed with --resume");
      scene = load_scene_string(checkpoint.scene_toml, args.overrides,
                                (dir / "checkpoint.h5").string());
      const RunFileContents before = read_run_file((dir / "run.h5").string()); // damaged: clear
      // A guard stopped it: its last state is not a solution, and its checkpoint is older than
      // the stop; continuing would rerun into the same stop and drop the error from the log.
      for (const auto& entry : before.log)
        if (entry.kind == "error")
          throw std::runtime_error("the run was " + entry.message +
                                   "; a run stopped by a guard cannot be continued (run it again "
                                   "with other parameters, e.g. a smaller run.dt)");
    } catch (const std::exception& e) {
      std::cerr << "perigran: --resume " << dir.string() << ": " << e.what()
                << "\n  nothing was changed\n";
      return 2;
    }
    const std::int64_t done = checkpoint.state.step;
    if (scene.run.steps < done) {
      std::cerr << "perigran: --resume " << dir.string() << ": run.steps = " << scene.run.steps
                << " is below the " << done << " steps already done; nothing was changed\n";
      return 2;
    }
    const bool stopped = std::isfinite(checkpoint.jam_watch.stopped_time);
    if (scene.run.steps == done || stopped) {
      std::cerr << "perigran: --resume " << dir.string() << ": nothing more to do: the run "
                << (stopped ? "stopped jammed (run.stop_when)" : "is finished") << " at step "
                << done << (stopped ? "" : " of run.steps = " + std::to_string(scene.run.steps))
                << "; no file was changed" << (stopped ? "" : " (extend it with --set run.steps=N)")
                << "\n";
      return 0;
    }
    return execute(scene, dir, &checkpoint, args.halt_after);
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

  const OwnOutputs own{"run",
                       {"run.h5", "particles.pvd*", "wall.pvd*", "checkpoint.h5*", "frames"}};
  const FolderCheck folder = prepare_output_folder(args.out_dir, own, args.force);
  if (!folder.ok) return 2;
  if (!folder.own.empty()) {
    if (!args.force) {
      std::cerr << "perigran run: --out " << args.out_dir
                << ": holds an earlier run; pass --force to replace it"
                << (fs::exists(fs::path(args.out_dir) / "checkpoint.h5")
                        ? " or --resume " + args.out_dir + " to continue it"
                        : std::string())
                << "\n";
      return 2;
    }
    if (!remove_entries(args.out_dir, folder.own))
      return 2; // what an earlier run wrote, nothing else
  }
  return execute(scene, args.out_dir, nullptr, args.halt_after);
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
  cmd->add_option("--halt-after", args->halt_after,
                  "Stop as if interrupted after this many steps, writing a checkpoint (for tests)");
  cmd->callback([args, &exit_status] { exit_status = run(*args); });
}

} // namespace perigran::cli
