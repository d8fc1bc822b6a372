#include "sim/session/bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <sys/resource.h>

#include "sim/observe/diagnostics.h"
#include "sim/session/run_session.h"
#include "sim/simd/vector_target.h"

namespace perigran {

namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

int run_bench(const Scene& scene, const BenchOptions& args, std::FILE* out) {
  std::fprintf(out, "scene %s: N = %lld, N_wall = %lld, %s, dt = %g, %lld steps per measurement\n",
               scene.source.c_str(), static_cast<long long>(scene.derived.N),
               static_cast<long long>(scene.derived.N_wall), to_string(scene.run.integrator),
               scene.run.dt, static_cast<long long>(args.steps));
  std::fprintf(out, "vector passes: %s (docs/speed.md, Instruction set)\n",
               simd::vector_target().c_str());

  // Both measurements start from the same placed state after a short warm-up into the flow.
  Simulation warm(scene);
  if (const GuardTrip trip = warm.run(2000)) {
    std::fprintf(stderr, "perigran: bench: the warm-up run stopped at step %lld: %s\n",
                 static_cast<long long>(trip.step), trip.what.c_str());
    return 1;
  }
  const ParticleState start = warm.state();

  Simulation bare(scene, start);
  auto t0 = std::chrono::steady_clock::now();
  if (const GuardTrip trip = bare.run(args.steps)) {
    std::fprintf(stderr, "perigran: bench: the run stopped at step %lld: %s\n",
                 static_cast<long long>(trip.step), trip.what.c_str());
    return 1;
  }
  const double bare_s = seconds_since(t0);
  const double bare_rate = args.steps / bare_s;
  std::fprintf(out,
               "outputs off : %10.0f steps/s  %12.0f particle-steps/s  (start-up: from step 2000, "
               "J/J~ %.3f, %lld contacts)\n",
               bare_rate, bare_rate * scene.derived.N,
               scene.derived.J_tilde > 0 ? flux(scene, start) / scene.derived.J_tilde : 0.0,
               static_cast<long long>(warm.contact_stats().contacts));
  // The same later in the run, where the paper's scene has jammed (or settled into its flow):
  // fewer spheres press into the wall, so the search and the contacts cost less.
  if (args.later_from > 2000) {
    if (const GuardTrip trip = warm.run(args.later_from - 2000)) {
      std::fprintf(stderr, "perigran: bench: the run to step %lld stopped at step %lld: %s\n",
                   static_cast<long long>(args.later_from), static_cast<long long>(trip.step),
                   trip.what.c_str());
      return 1;
    }
    const std::int64_t contacts = warm.contact_stats().contacts;
    const double Jn =
        scene.derived.J_tilde > 0 ? flux(scene, warm.state()) / scene.derived.J_tilde : 0.0;
    Simulation later(scene, warm.state());
    const auto t1 = std::chrono::steady_clock::now();
    if (const GuardTrip trip = later.run(args.steps)) {
      std::fprintf(stderr, "perigran: bench: the run stopped at step %lld: %s\n",
                   static_cast<long long>(trip.step), trip.what.c_str());
      return 1;
    }
    const double rate = args.steps / seconds_since(t1);
    std::fprintf(out,
                 "outputs off : %10.0f steps/s  %12.0f particle-steps/s  (from step %lld: J/J~ "
                 "%.3f, %lld contacts)\n",
                 rate, rate * scene.derived.N, static_cast<long long>(args.later_from), Jn,
                 static_cast<long long>(contacts));
  }
  if (args.outputs_off_only) return 0;

  // Outputs on, in layers, so that the cost of each shows. Each layer runs beside an outputs-off
  // run from the same state, in alternating blocks of steps: a shared or virtual machine's speed
  // may drift by tens of percent within minutes, and the drift then falls on both alike.
  const fs::path dir = fs::temp_directory_path() / ("perigran-bench-" + std::to_string(::getpid()));
  const std::int64_t block =
      std::max<std::int64_t>(1, std::min<std::int64_t>(args.block, args.steps));
  auto measure = [&](bool particle_frames, bool wall_frames, bool thread) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    double on_s = 0, off_s = 0;
    bool on_a_thread = false;
    {
      // The outputs as a run makes them (sim/session), from the warmed-up state: time series
      // every step, crossings, frames as asked, no checkpoints.
      Scene measured = scene;
      measured.output.timeseries_every = 1;
      measured.output.frame_every = particle_frames ? args.frame_every : 0;
      measured.output.frames_per_period = 0; // the steps schedule above, from the first step
      measured.output.frames_from = 0;
      measured.output.wall_frames = wall_frames;
      measured.output.frame_thread = thread;
      measured.output.checkpoint_every = 0;
      measured.run.stop_when = StopWhen::Never;
      auto session = RunSession::from_state(measured, dir, start);
      on_a_thread = session->frames_on_a_thread(); // not on one CPU (FrameWriter::threaded)
      Simulation alongside(scene, start);
      for (std::int64_t done = 0; done < args.steps; done += block) {
        const std::int64_t n = std::min(block, args.steps - done);
        auto t = std::chrono::steady_clock::now();
        if (const GuardTrip trip = alongside.run(n))
          throw std::runtime_error("the run stopped at step " + std::to_string(trip.step) + ": " +
                                   trip.what);
        off_s += seconds_since(t);
        t = std::chrono::steady_clock::now();
        if (const GuardTrip trip = session->simulation().run(n))
          throw std::runtime_error("the run stopped at step " + std::to_string(trip.step) + ": " +
                                   trip.what);
        on_s += seconds_since(t);
      }
      const auto t = std::chrono::steady_clock::now();
      session->finish();
      session->close();
      on_s += seconds_since(t);
    }
    std::uintmax_t bytes = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file()) bytes += e.file_size();
    const std::string what =
        !particle_frames
            ? "time series every step, fields every " + std::to_string(scene.output.fields_every) +
                  ", crossings"
            : std::string(wall_frames ? "+ particle and wall frames" : "+ particle frames") +
                  (!thread       ? " (in the step loop)"
                   : on_a_thread ? " (writer thread)"
                                 : " (writer thread asked: 1 CPU, so in the loop)");
    const double rate = args.steps / on_s, off_rate = args.steps / off_s;
    // The share depends on how fast the loop runs; the time a step the layer adds does not.
    std::fprintf(out,
                 "%-71s %10.0f steps/s  %5.1f%% slower (+%.2f us a step)  %6.1f MB written  "
                 "(outputs off alongside: %.0f)\n",
                 what.c_str(), rate, 100.0 * (1 - off_s / on_s), 1e6 * (on_s - off_s) / args.steps,
                 bytes / 1e6, off_rate);
  };
  std::fprintf(out,
               "outputs on (frames every %lld steps; each against outputs off alongside, in "
               "alternating blocks of %lld steps):\n",
               static_cast<long long>(args.frame_every), static_cast<long long>(block));
  measure(false, false, false);
  measure(true, false, false);
  measure(true, true, false);
  measure(true, false, true);
  measure(true, true, true);
  fs::remove_all(dir);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::fprintf(out, "peak memory : %.1f MB (resident)\n", usage.ru_maxrss / 1024.0);
  return 0;
}

} // namespace perigran
