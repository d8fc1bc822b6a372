// Messages that point the right way: a mistyped command is named with the nearest command,
// --version says which commit and build it is, collect does not double its prefix, and
// --print-scene shows the resolved scene.
#include <gtest/gtest.h>

#include "cli_runner.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

#include <hdf5.h>

#include "sim/io/run_file.h"
#include "sim/scene/scene.h"
#include "test_scenes.h"

namespace fs = std::filesystem;

namespace {

using perigran::testing::run_cli;
} // namespace

TEST(CliMessages, AMistypedCommandIsNamedWithTheNearestOne) {
  std::string out;
  EXPECT_EQ(run_cli("rnu", &out), 2);
  EXPECT_NE(out.find("unknown command 'rnu'; did you mean 'run'?"), std::string::npos) << out;
  EXPECT_EQ(run_cli("analyse /tmp", &out), 2);
  EXPECT_NE(out.find("did you mean 'analyze'?"), std::string::npos) << out;
  EXPECT_EQ(run_cli("frobnicate", &out), 2);
  EXPECT_EQ(out.find("did you mean"), std::string::npos) << out; // nothing near: no guess
  EXPECT_NE(out.find("commands: run"), std::string::npos) << out;
}

TEST(CliMessages, VersionNamesTheCommitAndTheBuildType) {
  std::string out;
  EXPECT_EQ(run_cli("--version", &out), 0);
  EXPECT_NE(out.find("0.1.0 (commit "), std::string::npos) << out;
  EXPECT_NE(out.find(" build)"), std::string::npos) << out;
}

TEST(CliMessages, CollectSaysPerigranOnce) {
  std::string out;
  const fs::path empty =
      fs::temp_directory_path() / ("perigran-collect-empty-" + std::to_string(::getpid()));
  fs::create_directories(empty);
  EXPECT_EQ(run_cli("collect " + empty.string(), &out), 2);
  EXPECT_NE(out.find("not a sweep directory"), std::string::npos) << out;
  EXPECT_EQ(out.find("perigran: perigran:"), std::string::npos) << out;
  fs::remove_all(empty);
}

TEST(CliMessages, PrintSceneShowsTheResolvedSceneAndRunsNothing) {
  std::string out;
  const std::string scene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
  ASSERT_EQ(run_cli("run " + scene + " --set control.w=2.5 --print-scene", &out), 0) << out;
  EXPECT_NE(out.find("# Derived: N = 200 spheres, N_wall = 9984"), std::string::npos) << out;
  EXPECT_NE(out.find("b = 0.25"), std::string::npos) << out;
  EXPECT_NE(out.find("[control]\nw = 2.5\n"), std::string::npos) << out;
  EXPECT_NE(out.find("stop_when = \"never\""), std::string::npos) << out; // every key, defaults too
  // It is a scene: it loads back to the same resolved scene.
  const perigran::Scene printed = perigran::load_scene_string(out, {}, "printed");
  const perigran::Scene direct = perigran::load_scene_file(scene, {"control.w=2.5"});
  EXPECT_EQ(printed.resolved(), direct.resolved());
  // The same text is kept in run.h5.
  const fs::path dir = fs::temp_directory_path() / ("perigran-print-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(
      run_cli("run " + scene +
                  " --set control.w=2.5 --set run.steps=10 --set output.frame_every=0 --out " +
                  dir.string(),
              &out),
      0)
      << out;
  const perigran::RunFileContents run = perigran::read_run_file((dir / "run.h5").string());
  const std::string kept = run.attribute("resolved_toml");
  const std::string expected =
      perigran::load_scene_file(scene, {"control.w=2.5", "run.steps=10", "output.frame_every=0"})
          .annotated_toml();
  EXPECT_EQ(kept.substr(kept.find("\n[tube]")), expected.substr(expected.find("\n[tube]")));
  EXPECT_NE(run.attribute("resolved_toml").find("[control]\nw = 2.5\n"), std::string::npos);
  fs::remove_all(dir);
}

// perigran info tells a missing file, a folder, a file being written and a file that is not HDF5
// apart; takes a run's, an ensemble's or a sweep's folder; and summarises an ensemble.h5 instead
// of asking it for a /scene.
TEST(CliMessages, InfoSaysWhatItWasGiven) {
  std::string out;
  const std::string scene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
  const fs::path dir = perigran::testing::fresh_dir("info", "kinds");
  fs::create_directories(dir / "empty-folder");
  EXPECT_EQ(run_cli("info " + (dir / "missing.h5").string(), &out), 2);
  EXPECT_NE(out.find("missing.h5: no such file"), std::string::npos) << out;
  EXPECT_EQ(run_cli("info " + (dir / "empty-folder").string(), &out), 2);
  EXPECT_NE(out.find("a folder holding no run.h5, ensemble.h5 or sweep.h5"), std::string::npos)
      << out;
  std::ofstream(dir / "text.h5") << "not hdf5";
  EXPECT_EQ(run_cli("info " + (dir / "text.h5").string(), &out), 2);
  EXPECT_NE(out.find("is not an HDF5 file"), std::string::npos) << out;

  const std::string tiny = " --set tube.length=20 --set control.N=80 --set run.steps=200 ";
  ASSERT_EQ(run_cli("run " + scene + tiny + "--out " + (dir / "run").string(), &out), 0) << out;
  EXPECT_EQ(run_cli("info " + (dir / "run").string(), &out), 0) << out; // the folder will do
  EXPECT_NE(out.find("run.h5  (perigran"), std::string::npos) << out;
  EXPECT_NE(out.find("dt = 0.0548,"), std::string::npos) << out; // shortest round-trip digits
  {
    // A writer holds HDF5's file lock for as long as the file is open.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t writer = H5Fopen((dir / "run/run.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(writer, 0);
    EXPECT_EQ(run_cli("info " + (dir / "run/run.h5").string(), &out), 2);
    EXPECT_NE(out.find("is being written by another process"), std::string::npos) << out;
    H5Fclose(writer);
  }
  ASSERT_EQ(
      run_cli("ensemble " + scene + " --runs 2" + tiny + "--out " + (dir / "ens").string(), &out),
      0)
      << out;
  EXPECT_EQ(run_cli("info " + (dir / "ens").string(), &out), 0) << out;
  EXPECT_NE(out.find("ensemble.h5  (an ensemble of 2 runs)"), std::string::npos) << out;
  EXPECT_NE(out.find("J_st/J~ = "), std::string::npos) << out;
  EXPECT_EQ(out.find("/scene"), std::string::npos) << out;
  fs::remove_all(dir);
}

// The silent surprises of a new-user pass, each now said or refused.
TEST(CliMessages, ConflictingOrIgnoredInputIsRefusedNotDropped) {
  std::string out;
  const std::string scene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
  const fs::path dir = perigran::testing::fresh_dir("surprises", "cli");
  fs::create_directories(dir);
  // A density and an N that disagree in one file; a --set of the density replaces the file's N.
  std::ofstream(dir / "both.toml") << "[control]\nN = 80\ndensity = 0.5\n";
  EXPECT_EQ(run_cli("run " + (dir / "both.toml").string() + " --print-scene", &out), 2);
  EXPECT_NE(out.find("control.density = 0.5 and control.N = 80 disagree"), std::string::npos)
      << out;
  std::ofstream(dir / "n.toml") << "[tube]\nlength = 20.0\n[control]\nN = 80\n";
  ASSERT_EQ(run_cli("run " + (dir / "n.toml").string() + " --set control.density=0.5 --print-scene",
                    &out),
            0);
  EXPECT_NE(out.find("rho_bar = 0.5"), std::string::npos) << out;
  ASSERT_EQ(run_cli("run " + (dir / "n.toml").string() + " --print-scene", &out), 0);
  EXPECT_NE(out.find("\ndensity = 0.2962962962962963\n"), std::string::npos) << out; // what runs
  // A wave the lattice cannot resolve; a tube too long for the lattice names tube.length.
  EXPECT_EQ(
      run_cli("run " + scene + " --set tube.wavelength=1e-9 --set tube.length=50.0 --print-scene",
              &out),
      2);
  EXPECT_NE(out.find("tube.wavelength = 1e-09: expected >= 4 tube.lattice_constant"),
            std::string::npos)
      << out;
  EXPECT_EQ(
      run_cli("run " + scene + " --set tube.length=1e9 --set tube.wavelength=10.0 --print-scene",
              &out),
      2);
  EXPECT_NE(out.find("tube.length = 1000000000: expected L / tube.lattice_constant"),
            std::string::npos)
      << out;
  // --set takes one value: the scene after it stays the scene.
  EXPECT_EQ(run_cli("run --set control.w=2.5 " + scene + " --print-scene", &out), 0) << out;
  EXPECT_NE(out.find("[control]\nw = 2.5\n"), std::string::npos) << out;
  // The accuracy study varies run.dt itself.
  EXPECT_EQ(run_cli("accuracy --tiny --set run.dt=0.01 --out " + (dir / "acc").string(), &out), 2);
  EXPECT_NE(out.find("--set run.dt=0.01: the study varies run.dt itself"), std::string::npos)
      << out;
  // An ensemble without time series is refused before any run.
  EXPECT_EQ(run_cli("ensemble " + scene + " --runs 2 --set output.timeseries_every=0 --out " +
                        (dir / "ens").string(),
                    &out),
            2);
  EXPECT_NE(out.find("output.timeseries_every = 0: an ensemble needs"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "ens" / "run-000"));
  fs::remove_all(dir);
}

// A run stopped by a guard is not continued by --resume: its error stays in the log.
TEST(CliMessages, ResumeRefusesARunAGuardStopped) {
  std::string out;
  const std::string scene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
  const fs::path dir = perigran::testing::fresh_dir("resume", "guard");
  // Overlaps pass 0.5 d within the first steps from rest at w = 2 (the wall squeezes the spheres).
  EXPECT_EQ(run_cli("run " + scene + " --set guards.max_overlap=0.5 --set run.steps=400 --out " +
                        dir.string(),
                    &out),
            3)
      << out;
  EXPECT_EQ(run_cli("run --resume " + dir.string() + " --set run.steps=800", &out), 2);
  EXPECT_NE(out.find("a run stopped by a guard cannot be continued"), std::string::npos) << out;
  const perigran::RunFileContents run = perigran::read_run_file((dir / "run.h5").string());
  ASSERT_FALSE(run.log.empty());
  EXPECT_EQ(run.log.back().kind, "error");
  EXPECT_EQ(run_cli("run --resume " + (dir / "nowhere").string(), &out), 2);
  EXPECT_NE(out.find("no such folder"), std::string::npos) << out;
  fs::remove_all(dir);
}

// perigran bench prints its figures: the bare step loop at the start-up and later in the run, then
// the outputs layer by layer (their values are machine-dependent and not asserted; the benchmark's
// job is to print them).
TEST(BenchCommand, PrintsTheBareRateAndEachOutputLayerOrOnlyTheBareRate) {
  std::string out;
  ASSERT_EQ(perigran::testing::run_cli("bench " + perigran::testing::paper_scene_path() +
                                           " --steps 200 --outputs-off-only --later-from 2500",
                                       &out),
            0)
      << out;
  EXPECT_NE(out.find("N = 200, N_wall = 9984"), std::string::npos) << out;
  EXPECT_NE(out.find("vector passes: "), std::string::npos) << out; // which instruction set
  EXPECT_NE(out.find("(start-up: from step 2000"), std::string::npos) << out;
  EXPECT_NE(out.find("(from step 2500: J/J~"), std::string::npos) << out;
  EXPECT_EQ(out.find("outputs on"), std::string::npos) << out;
  ASSERT_EQ(perigran::testing::run_cli("bench " + perigran::testing::paper_scene_path() +
                                           " --steps 200 --later-from 0 --block 64",
                                       &out),
            0)
      << out;
  // Each layer is measured beside an outputs-off run, in alternating blocks (the last one shorter).
  EXPECT_NE(out.find("in alternating blocks of 64 steps"), std::string::npos) << out;
  for (const char* layer : {"time series every step, fields every 10, crossings",
                            // "(writer thread)", or on one CPU "(writer thread asked: 1 CPU, …)"
                            "+ particle and wall frames (writer thread", "us a step)",
                            "(outputs off alongside: ", "peak memory"})
    EXPECT_NE(out.find(layer), std::string::npos) << layer << "\n" << out;
}
