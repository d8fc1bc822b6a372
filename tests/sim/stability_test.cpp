// Hard cases stay numerically stable, or stop with a clear reason; interrupted runs continue
// bit-identically.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "cli_runner.h"
#include "sim/io/run_file.h"
#include "sim/observe/diagnostics.h"
#include "sim/run/preflight.h"
#include "sim/run/simulation.h"
#include "sim/session/run_session.h"
#include "test_scenes.h"

namespace fs = std::filesystem;
using namespace perigran;
using perigran::testing::paper_scene;

namespace {

using perigran::testing::run_cli;
fs::path fresh_dir(const std::string& name) {
  return perigran::testing::fresh_dir("stability", name);
}

std::string paper() {
  return perigran::testing::paper_scene_path();
}

// No NaN, no sphere beyond the wall, energy bounded (below every sphere moving at 3c).
void expect_stable(const Scene& scene, std::int64_t steps, const std::string& label) {
  Simulation sim(scene);
  const GuardTrip trip = sim.run(steps); // the guards check NaN, overlaps and escapes as it goes
  EXPECT_FALSE(trip) << label << ": " << trip.what;
  EXPECT_EQ(sim.state().step, steps) << label;
  EXPECT_TRUE(sim.state().position.allFinite() && sim.state().velocity.allFinite()) << label;
  EXPECT_FALSE(sim.check_guards(true)) << label;
  const double bound = 0.5 * scene.derived.N * std::pow(3 * std::max(scene.derived.c, 1.0), 2);
  EXPECT_LT(kinetic_energy(scene, sim.state()), bound) << label;
}

} // namespace

TEST(HardCases, DensestSceneFor20000Steps) {
  expect_stable(paper_scene({"control.N=600"}), 20000, "N = 600");
}
TEST(HardCases, NarrowBottleneck) {
  expect_stable(paper_scene({"control.w=1.2"}), 20000, "w = 1.2");
}
TEST(HardCases, SlowWave) {
  expect_stable(paper_scene({"control.strain_rate=0.0456"}), 20000, "strain 0.0456");
}
TEST(HardCases, FastWaveStartedWithTheWave) {
  expect_stable(paper_scene({"control.strain_rate=0.365", "run.initial=comoving"}), 20000,
                "strain 0.365 comoving");
}
TEST(HardCases, PapersSceneFor200000Steps) {
  expect_stable(paper_scene(), 200000, "paper, 200000 steps");
}

TEST(HardCases, HeavyOverlapsAtTheStart) {
  // No relaxation at all: random insertion leaves overlaps up to most of a diameter.
  const Scene scene = paper_scene({"setup.relax_iterations=0", "control.N=400"});
  Simulation sim(scene);
  ParticleState start = sim.state();
  double worst = 0;
  for (std::int64_t i = 0; i < start.size(); ++i)
    for (std::int64_t j = i + 1; j < start.size(); ++j) {
      Eigen::Vector3d d = start.position.col(i) - start.position.col(j);
      d.z() = std::remainder(d.z(), 50.0);
      worst = std::max(worst, 1.0 - d.norm());
    }
  EXPECT_GT(worst, 0.5); // the start really is heavily overlapped
  expect_stable(scene, 20000, "heavy overlaps");
}

TEST(HardCases, FastWaveFromRestStopsWithTheSphereThatLeft) {
  // At ε̇ = 0.365 the paper's l = 0.3 wall lets a sphere through (docs/paper-notes.md §8): the run
  // must stop with the step, the sphere and what happened, keep its outputs and exit non-zero.
  const fs::path dir = fresh_dir("escape");
  std::string output;
  EXPECT_EQ(
      run_cli("run " + paper() + " --out " + dir.string() + " --set control.strain_rate=0.365",
              &output),
      3);
  EXPECT_NE(output.find("left the tube"), std::string::npos) << output;
  const RunFileContents c = read_run_file((dir / "run.h5").string());
  ASSERT_FALSE(c.log.empty());
  EXPECT_EQ(c.log.back().kind, "error");
  EXPECT_NE(c.log.back().message.find("sphere"), std::string::npos);
  EXPECT_GT(c.t.size(), 2u); // the time series up to the stop is kept
  fs::remove_all(dir);
}

TEST(Guards, NonFiniteStateStopsAtOnce) {
  Scene scene = perigran::testing::straight_tube(2);
  ParticleState s(2);
  s.position.col(0) << 0, 0, 10;
  s.position.col(1) << 0, 0, 20;
  s.velocity(2, 1) = std::nan("");
  Simulation sim(scene, s);
  const GuardTrip trip = sim.run(10);
  ASSERT_TRUE(trip);
  EXPECT_EQ(trip.step, 1);
  EXPECT_EQ(trip.particle, 1);
  EXPECT_NE(trip.what.find("non-finite"), std::string::npos);
}

TEST(Guards, OverlapBeyondTheLimitStops) {
  Scene scene = perigran::testing::straight_tube(2, {"guards.max_overlap=0.3"});
  ParticleState s(2);
  s.position.col(0) << 0, 0, 10;
  s.position.col(1) << 0, 0, 10.5; // ξ = 0.5
  Simulation sim(scene, s);
  const GuardTrip trip = sim.run(10);
  ASSERT_TRUE(trip);
  EXPECT_NE(trip.what.find("exceeds guards.max_overlap = 0.3"), std::string::npos) << trip.what;
}

TEST(Checkpoints, ResumedRunIsBitIdenticalToTheUninterruptedOne) {
  for (const std::string extra :
       {"", " --set run.integrator=velocity_verlet --set effects.friction=true"}) {
    const fs::path a = fresh_dir("whole"), b = fresh_dir("parts");
    const std::string common =
        " --set run.steps=3000 --set output.frame_every=500 --set output.checkpoint_every=1000" +
        extra;
    ASSERT_EQ(run_cli("run " + paper() + " --out " + a.string() + common), 0);
    ASSERT_EQ(run_cli("run " + paper() + " --out " + b.string() + common + " --halt-after 1500"),
              130);
    EXPECT_LT(read_run_file((b / "run.h5").string()).step.back(), 3000);
    ASSERT_EQ(run_cli("run --resume " + b.string()), 0);
    const RunFileContents x = read_run_file((a / "run.h5").string()),
                          y = read_run_file((b / "run.h5").string());
    EXPECT_EQ(x.t, y.t) << extra;
    EXPECT_EQ(x.J, y.J) << extra; // bitwise: operator== on doubles
    EXPECT_EQ(x.kinetic_energy, y.kinetic_energy) << extra;
    EXPECT_EQ(x.max_overlap, y.max_overlap) << extra;
    EXPECT_EQ(x.contacts, y.contacts) << extra;
    ASSERT_EQ(x.crossings.size(), y.crossings.size());
    for (std::size_t i = 0; i < x.crossings.size(); ++i) {
      EXPECT_EQ(x.crossings[i].t, y.crossings[i].t);
      EXPECT_EQ(x.crossings[i].particle, y.crossings[i].particle);
    }
    const Checkpoint cx = read_checkpoint((a / "checkpoint.h5").string());
    const Checkpoint cy = read_checkpoint((b / "checkpoint.h5").string());
    EXPECT_EQ(cx.state.step, 3000);
    EXPECT_EQ(cx.state.position, cy.state.position);
    EXPECT_EQ(cx.state.velocity, cy.state.velocity);
    std::ifstream fa(a / "frames/particles_0000003000.vtp", std::ios::binary),
        fb(b / "frames/particles_0000003000.vtp", std::ios::binary);
    const std::string bytes_a((std::istreambuf_iterator<char>(fa)), {}),
        bytes_b((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_FALSE(bytes_a.empty());
    EXPECT_EQ(bytes_a, bytes_b);
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

TEST(Checkpoints, SigtermWritesACheckpointAndExitsCleanly) {
  const fs::path dir = fresh_dir("sigterm");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string out = dir.string();
    execl(PERIGRAN_EXECUTABLE, PERIGRAN_EXECUTABLE, "run", paper().c_str(), "--out", out.c_str(),
          "--set", "run.steps=100000000", "--set", "output.frame_every=0",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 100 && !fs::exists(dir / "checkpoint.h5"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const Checkpoint c = read_checkpoint((dir / "checkpoint.h5").string());
  const RunFileContents r = read_run_file((dir / "run.h5").string());
  EXPECT_GT(c.state.step, 0);
  EXPECT_EQ(r.step.back() <= c.state.step, true);
  EXPECT_NE(r.log.back().message.find("SIGTERM"), std::string::npos);
  EXPECT_EQ(run_cli("run --resume " + dir.string() + " --halt-after 200"), 130); // and it continues
  fs::remove_all(dir);
}

TEST(Checkpoints, DamagedCheckpointIsReportedAndNothingIsOverwritten) {
  const fs::path dir = fresh_dir("damaged");
  ASSERT_EQ(run_cli("run " + paper() + " --out " + dir.string() +
                    " --set run.steps=600 --set output.checkpoint_every=300 --halt-after 300"),
            130);
  fs::resize_file(dir / "checkpoint.h5", fs::file_size(dir / "checkpoint.h5") / 3);
  const auto run_bytes = fs::file_size(dir / "run.h5");
  const auto run_time = fs::last_write_time(dir / "run.h5");
  std::string output;
  EXPECT_EQ(run_cli("run --resume " + dir.string(), &output), 2);
  EXPECT_NE(output.find("checkpoint"), std::string::npos) << output;
  EXPECT_EQ(fs::file_size(dir / "run.h5"), run_bytes);
  EXPECT_EQ(fs::last_write_time(dir / "run.h5"), run_time);
  // A fresh run into it is refused too, pointing at --resume.
  EXPECT_EQ(run_cli("run " + paper() + " --out " + dir.string(), &output), 2);
  EXPECT_NE(output.find("--resume"), std::string::npos) << output;
  EXPECT_EQ(run_cli("run --resume " + dir.string() + " --set control.w=2.5", &output), 2);
  fs::remove_all(dir);
}

TEST(Preflight, FlagsExplicitEulerAndAStepNearTheBound) {
  const Preflight fine = preflight(paper_scene());
  EXPECT_TRUE(fine.warnings.empty());
  EXPECT_NEAR(fine.restitution, 0.9879, 1.1e-3);
  const Preflight euler = preflight(paper_scene({"run.integrator=explicit_euler"}));
  ASSERT_EQ(euler.warnings.size(), 1u);
  EXPECT_GT(euler.restitution, 1.05);
  EXPECT_NE(euler.warnings[0].find("super-elastic"), std::string::npos);
  const Scene scene = paper_scene();
  const Preflight near =
      preflight(paper_scene({"run.dt=" + std::to_string(0.8 * scene.derived.dt_stable)}));
  ASSERT_FALSE(near.warnings.empty());
  EXPECT_NE(near.warnings[0].find("stability bound"), std::string::npos);
}

TEST(Preflight, WarningsReachStderrOffATerminal) {
  // Batch logs have no terminal: the warning must be on stderr there too, not only in /events/log.
  const fs::path dir = fresh_dir("warn");
  std::string output;
  ASSERT_EQ(
      run_cli(
          "run " + paper() + " --out " + dir.string() +
              " --set run.integrator=explicit_euler --set run.steps=10 --set output.frame_every=0",
          &output),
      0)
      << output;
  EXPECT_NE(output.find("perigran: warning: explicit_euler is super-elastic"), std::string::npos)
      << output;
  EXPECT_EQ(run_cli("run /tmp --out " + fresh_dir("dir-scene").string(), &output),
            2); // a directory is no scene
  EXPECT_NE(output.find("/tmp: is a directory"), std::string::npos) << output;
  fs::remove_all(dir);
}

TEST(Checkpoints, ExtendingAFinishedRunContinuesFromItsEnd) {
  // The run ends with a checkpoint of its own: extending it gives, bit for bit, one longer run
  // (so a run shorter than output.checkpoint_every is not recomputed from step 0).
  const fs::path whole = fresh_dir("long"), extended = fresh_dir("extended");
  const std::string common = " --set output.frame_every=0";
  ASSERT_EQ(
      run_cli("run " + paper() + " --out " + whole.string() + common + " --set run.steps=6000"), 0);
  ASSERT_EQ(
      run_cli("run " + paper() + " --out " + extended.string() + common + " --set run.steps=3000"),
      0);
  EXPECT_EQ(read_checkpoint((extended / "checkpoint.h5").string()).state.step, 3000);
  std::string out;
  ASSERT_EQ(run_cli("run --resume " + extended.string() + " --set run.steps=6000", &out), 0) << out;
  const RunFileContents a = read_run_file((whole / "run.h5").string()),
                        b = read_run_file((extended / "run.h5").string());
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.J, b.J);
  EXPECT_EQ(a.kinetic_energy, b.kinetic_energy);
  ASSERT_EQ(a.crossings.size(), b.crossings.size());
  bool resumed_from_the_end = false;
  for (const auto& entry : b.log)
    if (entry.kind == "resume") resumed_from_the_end = entry.step == 3000;
  EXPECT_TRUE(resumed_from_the_end);

  // Nothing more to do: said, exit 0, no file changed.
  std::ifstream before_stream(extended / "run.h5", std::ios::binary);
  const std::string before((std::istreambuf_iterator<char>(before_stream)), {});
  EXPECT_EQ(run_cli("run --resume " + extended.string(), &out), 0);
  EXPECT_NE(out.find("nothing more to do"), std::string::npos) << out;
  // Fewer steps than already done: refused.
  EXPECT_EQ(run_cli("run --resume " + extended.string() + " --set run.steps=2000", &out), 2);
  EXPECT_NE(out.find("run.steps = 2000 is below the 6000 steps already done"), std::string::npos)
      << out;
  std::ifstream after_stream(extended / "run.h5", std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(after_stream)), {});
  EXPECT_TRUE(before == after) << "run.h5 changed";
  fs::remove_all(whole);
  fs::remove_all(extended);
}

TEST(Preflight, AStillWallMarksEveryNormalisedFluxUndefined) {
  // control.strain_rate = 0 (used by the accuracy study): J~ = 0, so J/J~ is NaN, and said.
  const fs::path dir = fresh_dir("still");
  std::string output;
  ASSERT_EQ(
      run_cli(
          "run " + paper() + " --out " + dir.string() +
              " --set control.strain_rate=0 --set run.steps=20 --set output.frames_per_period=0",
          &output),
      0)
      << output;
  EXPECT_NE(output.find("control.strain_rate = 0"), std::string::npos) << output;
  const RunFileContents r = read_run_file((dir / "run.h5").string());
  ASSERT_FALSE(r.J_over_Jtilde.empty());
  for (double v : r.J_over_Jtilde)
    EXPECT_TRUE(std::isnan(v));
  for (double v : r.J)
    EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(run_cli("run " + paper() + " --out " + fresh_dir("still2").string() +
                        " --set control.strain_rate=0 --set run.stop_when=jammed --set "
                        "output.frames_per_period=0",
                    &output),
            2);
  fs::remove_all(dir);
}
