// perigran run SCENE.toml --out DIR [--set section.key=value ...] [--force]
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "commands.h"
#include "io/run_file.h"
#include "io/vtk_frames.h"
#include "observe/section_crossings.h"
#include "observe/timeseries.h"
#include "run/simulation.h"
#include "run_options.h"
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
extern "C" void on_signal(int sig) { g_signal = sig; }

std::string clock_text(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "--:--";
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buffer;
}

struct RunArgs {
  std::string scene_path, out_dir;
  std::vector<std::string> overrides;
  bool force = false;
};

int run(const RunArgs& args) {
  Scene scene;
  if (!load_scene_or_report(args.scene_path, args.overrides, scene)) return 2;

  std::error_code ec;
  if (fs::exists(args.out_dir, ec)) {
    if (!fs::is_directory(args.out_dir, ec)) {
      std::cerr << "perigran: --out " << args.out_dir << ": exists and is not a directory\n";
      return 2;
    }
    if (!fs::is_empty(args.out_dir, ec) && !args.force) {
      std::cerr << "perigran: --out " << args.out_dir
                << ": directory exists and is not empty; pass --force to overwrite it\n";
      return 2;
    }
  }
  fs::create_directories(args.out_dir, ec);
  if (ec) {
    std::cerr << "perigran: --out " << args.out_dir << ": " << ec.message() << "\n";
    return 2;
  }
  if (args.force) { // remove what an earlier run wrote, nothing else
    for (const char* old : {"run.h5", "particles.pvd", "wall.pvd"}) fs::remove(fs::path(args.out_dir) / old, ec);
    fs::remove_all(fs::path(args.out_dir) / "frames", ec);
  }

  const bool terminal = isatty(STDERR_FILENO);
  try {
    RunFile file((fs::path(args.out_dir) / "run.h5").string(), scene);
    file.log(0, 0, "start",
             "perigran " + std::string(kVersion) + " run of " + scene.source + " (N = " +
                 std::to_string(scene.derived.N) + ", N_wall = " +
                 std::to_string(scene.derived.N_wall) + ", " + to_string(scene.run.integrator) + ")");
    Simulation sim(scene);
    for (const auto& note : sim.setup_notes()) file.log(0, 0, "setup", note);
    if (scene.run.integrator == Integrator::ExplicitEuler)
      file.log(0, 0, "warning",
               "explicit Euler is super-elastic for this contact at this time step (restitution > 1)");
    if (scene.run.dt > 0.5 * scene.derived.dt_stable)
      file.log(0, 0, "warning",
               "dt is more than half the stability bound " + std::to_string(scene.derived.dt_stable));

    sim.attach(std::make_shared<TimeseriesRecorder>(file), {scene.output.timeseries_every});
    sim.attach(std::make_shared<SectionCrossings>(scene.output.section_z, scene.tube.length,
                                                  [&file](const CrossingEvent& e) { file.append(e); }),
               {1});
    std::shared_ptr<FrameWriter> frames;
    if (scene.output.frame_every > 0) {
      frames = std::make_shared<FrameWriter>(args.out_dir, scene);
      sim.attach(frames, {scene.output.frame_every});
    }

    g_signal = 0;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const auto started = std::chrono::steady_clock::now();
    auto last_print = started;
    const std::int64_t total = scene.run.steps;
    auto progress = [&](const ParticleState& s) {
      if (g_signal) return false;
      if (!terminal) return true;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_print < std::chrono::milliseconds(250)) return true;
      last_print = now;
      const double elapsed = std::chrono::duration<double>(now - started).count();
      const double rate = s.step / std::max(elapsed, 1e-9);
      std::fprintf(stderr, "\r  step %lld/%lld  %8.0f steps/s  t = %-9.1f  J/J~ = %+.3f  ETA %s ",
                   static_cast<long long>(s.step), static_cast<long long>(total), rate, s.time,
                   flux(scene, s) / scene.derived.J_tilde, clock_text((total - s.step) / rate).c_str());
      return true;
    };
    const GuardTrip trip = sim.run(total, progress, 500);
    sim.finish_observers();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const auto& s = sim.state();
    if (trip) {
      file.log(s.time, s.step, "error", "stopped by a guard at step " + std::to_string(trip.step) + ": " + trip.what);
      file.close();
      if (terminal) std::fprintf(stderr, "\n");
      std::cerr << "perigran: run stopped at step " << trip.step << " (t = " << s.time << "): " << trip.what
                << "\n  outputs in " << args.out_dir << " hold everything up to that step\n";
      return 3;
    }
    if (g_signal) {
      file.log(s.time, s.step, "end",
               std::string("interrupted by ") + (g_signal == SIGINT ? "SIGINT" : "SIGTERM") +
                   " after " + std::to_string(s.step) + " steps");
      file.close();
      if (terminal) std::fprintf(stderr, "\n");
      std::cerr << "perigran: interrupted at step " << s.step << "; outputs in " << args.out_dir
                << " hold everything up to it\n";
      return 128 + static_cast<int>(g_signal);
    }
    file.log(s.time, s.step, "end",
             "finished " + std::to_string(s.step) + " steps in " + std::to_string(elapsed) + " s");
    file.close();
    if (terminal) {
      std::fprintf(stderr, "\r%100s\r", "");
      std::cerr << "perigran: " << s.step << " steps in " << clock_text(elapsed) << " ("
                << static_cast<long long>(s.step / std::max(elapsed, 1e-9)) << " steps/s); J/J~ = "
                << flux(scene, s) / scene.derived.J_tilde << "\n"
                << "  " << (fs::path(args.out_dir) / "run.h5").string() << "\n";
      if (frames)
        std::cerr << "  " << (fs::path(args.out_dir) / "particles.pvd").string()
                  << (scene.output.wall_frames ? " and wall.pvd" : "") << " (open in ParaView)\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 1;
  }
}

} // namespace

void add_run_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run one scene; write run.h5 and VTK frames into --out");
  cmd->add_option("scene", args->scene_path, "Scene file (TOML)")->required();
  cmd->add_option("--out", args->out_dir, "Output directory")->required();
  cmd->add_option("--set", args->overrides, "Override a scene key: section.key=value (repeatable)");
  cmd->add_flag("--force", args->force, "Overwrite the outputs of an earlier run in --out");
  cmd->callback([args, &exit_status] { exit_status = run(*args); });
}

} // namespace perigran::cli
