// The run session in-process: a run checkpointed half way and resumed from its checkpoint (every
// component restoring its own slice: simulation with friction springs, run file, crossings, jam
// watch, frames) ends in exactly the state and run file of the same run made in one go.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sched.h>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "sim/io/frame_writer.h"
#include "sim/session/folder_lock.h"
#include "sim/session/run_session.h"
#include "test_scenes.h"

namespace fs = std::filesystem;
using namespace perigran;

TEST(RunSession, AResumedRunIsBitIdenticalToOneMadeInOneGo) {
  const Scene scene = perigran::testing::paper_scene(
      {"run.steps=600", "output.frame_every=100", "effects.friction=true", "run.stop_when=jammed",
       "output.checkpoint_every=0"});
  const fs::path whole = perigran::testing::fresh_dir("session", "whole");
  const fs::path split = perigran::testing::fresh_dir("session", "split");
  fs::create_directories(whole);
  fs::create_directories(split);
  ParticleState expected;
  {
    auto session = RunSession::start(scene, whole);
    ASSERT_FALSE(session->simulation().run(600));
    session->finish();
    session->close();
    expected = session->simulation().state();
  }
  {
    auto session = RunSession::start(scene, split);
    ASSERT_FALSE(session->simulation().run(300));
    session->finish();
    session->write_checkpoint();
    session->close();
    EXPECT_GT(session->simulation().contact_history()->size(), 0u)
        << "the friction springs are in the checkpoint";
  }
  const Checkpoint checkpoint = read_checkpoint((split / "checkpoint.h5").string());
  EXPECT_EQ(checkpoint.state.step, 300);
  EXPECT_FALSE(checkpoint.stopped_jammed);
  {
    auto session = RunSession::resume(scene, split);
    ASSERT_FALSE(session->simulation().run(300));
    session->finish();
    session->close();
    const ParticleState& s = session->simulation().state();
    EXPECT_EQ(s.step, 600);
    EXPECT_EQ(s.position, expected.position); // bitwise
    EXPECT_EQ(s.velocity, expected.velocity);
    EXPECT_EQ(s.angular_velocity, expected.angular_velocity);
  }
  const RunFileContents a = read_run_file((whole / "run.h5").string()),
                        b = read_run_file((split / "run.h5").string());
  EXPECT_EQ(a.J, b.J);
  EXPECT_EQ(a.t, b.t);
  ASSERT_EQ(a.crossings.size(), b.crossings.size());
  for (std::size_t i = 0; i < a.crossings.size(); ++i)
    EXPECT_EQ(a.crossings[i].t, b.crossings[i].t);
  const RunFields fa = read_run_fields((whole / "run.h5").string()),
                  fb = read_run_fields((split / "run.h5").string());
  EXPECT_EQ(fa.t, fb.t);
  EXPECT_EQ(fa.t.size(), 61u);
  EXPECT_EQ(fa.count, fb.count);
  ASSERT_EQ(fa.mean_vz.size(), fb.mean_vz.size());
  EXPECT_EQ(0, std::memcmp(fa.mean_vz.data(), fb.mean_vz.data(), fa.mean_vz.size() * 8))
      << "mean_vz bitwise, NaNs included";
  fs::remove_all(whole);
  fs::remove_all(split);
}

TEST(RunSession, ACheckpointWithoutAComponentsSliceIsRefusedByName) {
  const Scene scene = perigran::testing::paper_scene({"run.steps=100", "output.frame_every=0"});
  const fs::path dir = perigran::testing::fresh_dir("session", "sliceless");
  fs::create_directories(dir);
  {
    auto session = RunSession::start(scene, dir);
    ASSERT_FALSE(session->simulation().run(100));
    session->write_checkpoint();
    session->close();
  }
  // Drop the crossings' slice: the resume names it.
  const hid_t f = H5Fopen((dir / "checkpoint.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Ldelete(f, "section_crossings", H5P_DEFAULT);
  H5Fclose(f);
  try {
    RunSession::resume(scene, dir);
    FAIL() << "resumed without the crossings' slice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("section_crossings"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// On one CPU (taskset, a cpuset, a one-core batch slot) a writer thread would only take turns with
// the step loop: the frames are then written in the loop, and the run says so on stderr and in
// its log. The process's affinity is narrowed to one CPU for the first session and restored.
TEST(RunSession, OnOneCpuFramesAreWrittenInTheStepLoopAndTheRunSaysSo) {
  const Scene scene = perigran::testing::paper_scene(
      {"run.steps=200", "output.frame_every=50", "output.frame_thread=true"});
  cpu_set_t all;
  ASSERT_EQ(sched_getaffinity(0, sizeof all, &all), 0);
  auto run_with = [&](const cpu_set_t& cpus, const char* name, bool& threaded,
                      std::vector<std::string>& warnings) {
    ASSERT_EQ(sched_setaffinity(0, sizeof cpus, &cpus), 0);
    const fs::path dir = perigran::testing::fresh_dir("session", name);
    fs::create_directories(dir);
    {
      auto session = RunSession::start(scene, dir);
      threaded = session->frames_on_a_thread();
      warnings = session->warnings();
      ASSERT_FALSE(session->simulation().run(200));
      session->finish();
      session->close();
    }
    ASSERT_EQ(sched_setaffinity(0, sizeof all, &all), 0);
    EXPECT_TRUE(fs::exists(dir / "frames" / "particles_0000000200.vtp"));
    fs::remove_all(dir);
  };
  auto says_so = [](const std::vector<std::string>& warnings) {
    for (const auto& w : warnings)
      if (w.find("output.frame_thread") != std::string::npos &&
          w.find("1 CPU") != std::string::npos)
        return true;
    return false;
  };
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &all)) {
      CPU_SET(c, &one);
      break;
    }
  bool threaded = true;
  std::vector<std::string> warnings;
  run_with(one, "one-cpu", threaded, warnings);
  EXPECT_FALSE(threaded);
  EXPECT_TRUE(says_so(warnings));
  if (CPU_COUNT(&all) < 2) GTEST_SKIP() << "this machine lets the test use one CPU only";
  run_with(all, "all-cpus", threaded, warnings);
  EXPECT_TRUE(threaded);
  EXPECT_FALSE(says_so(warnings));
}

// A writer thread writes the frames a run would write in its step loop, byte for byte: the golden
// outputs (golden_outputs/cases.txt) are made in the loop (output.frame_thread = false), so that
// their run.h5 is the same on a machine of one CPU, where the default logs why it writes in the
// loop; this test covers the thread's frames and collections instead.
TEST(RunSession, AWriterThreadWritesTheFramesTheStepLoopWrites) {
  cpu_set_t all;
  ASSERT_EQ(sched_getaffinity(0, sizeof all, &all), 0);
  if (CPU_COUNT(&all) < 2) GTEST_SKIP() << "a writer thread needs two CPUs";
  auto run_with = [](bool thread, const char* name, bool& threaded) {
    const Scene scene = perigran::testing::paper_scene(
        {"run.steps=300", "output.frame_every=50", "output.flush_seconds=0",
         std::string("output.frame_thread=") + (thread ? "true" : "false")});
    const fs::path dir = perigran::testing::fresh_dir("session", name);
    fs::create_directories(dir);
    auto session = RunSession::start(scene, dir);
    threaded = session->frames_on_a_thread();
    EXPECT_FALSE(session->simulation().run(300));
    session->finish();
    session->close();
    return dir;
  };
  bool threaded = false, in_loop = true;
  const fs::path a = run_with(true, "thread", threaded), b = run_with(false, "loop", in_loop);
  EXPECT_TRUE(threaded);
  EXPECT_FALSE(in_loop);
  auto bytes = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  int particle_frames = 0, wall_files = 0, collections = 0;
  for (const auto& entry : fs::recursive_directory_iterator(b)) {
    if (!entry.is_regular_file() || entry.path().extension() == ".h5") continue;
    if (entry.path().filename() == perigran::kLockName) continue; // names its holder, not output
    const fs::path relative = fs::relative(entry.path(), b);
    SCOPED_TRACE(relative.string());
    ASSERT_TRUE(fs::exists(a / relative));
    EXPECT_EQ(bytes(a / relative), bytes(entry.path()));
    const std::string file = relative.filename().string();
    particle_frames += file.rfind("particles_", 0) == 0;
    wall_files += file.rfind("wall_", 0) == 0;
    collections += relative.extension() == ".pvd";
  }
  EXPECT_EQ(particle_frames, 7); // steps 0, 50, …, 300
  EXPECT_GE(wall_files, 1);      // fewer than 7 when a phase repeats (output.reuse_wall_frames)
  EXPECT_EQ(collections, 2);     // particles.pvd, wall.pvd
  fs::remove_all(a);
  fs::remove_all(b);
}
