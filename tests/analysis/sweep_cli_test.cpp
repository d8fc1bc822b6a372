// The ensemble, sweep, collect and analyze commands on a fast scene (L = 20, N = 80, so
// ρ̄ = 0.296 as in the paper; a few thousand steps): shards, resume, MPI and a whole sweep give
// the same sweep.h5; collect rejects shards of another sweep; a real ensemble jams at w = 2.0 and
// does not at w = 2.8.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "analysis/ensemble.h"
#include "analysis/sweep_store.h"
#include "shell.h"
#include "tests/probe.h"

namespace fs = std::filesystem;
using namespace perigran::analysis;

namespace {

const std::string kExe = PERIGRAN_EXECUTABLE;
const std::string kScene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
const std::string kFast = "--set tube.length=20 --set control.N=80 ";

const perigran::analysis::testing::ScratchRoot scratch("analysis-test");
using perigran::analysis::testing::shell;

// A sweep file of two widths × `runs` seeds, in dir.
std::string write_sweep(const fs::path& dir, int runs, int steps) {
  fs::create_directories(dir);
  const fs::path path = dir / "sweep.toml";
  std::ofstream(path) << "scene = \"" << kScene << "\"\n[grid]\n\"control.w\" = [2.0, 2.8]\n"
                      << "[ensemble]\nruns = " << runs
                      << "\n[set]\n\"tube.length\" = 20.0\n\"control.N\" = 80\n"
                      << "\"run.steps\" = " << steps << "\n";
  return path.string();
}

void expect_same_results(const std::string& a_path, const std::string& b_path) {
  const SweepResults a = read_sweep_file(a_path), b = read_sweep_file(b_path);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.fingerprint, b.fingerprint);
  EXPECT_EQ(a.values, b.values);
  for (std::size_t p = 0; p < a.points.size(); ++p) {
    const auto &x = a.points[p], &y = b.points[p];
    EXPECT_EQ(x.J_mean, y.J_mean) << "point " << p;
    EXPECT_EQ(x.chi_J, y.chi_J);
    EXPECT_EQ(x.J_st_mean, y.J_st_mean);
    EXPECT_EQ(x.chi_J_max, y.chi_J_max);
    EXPECT_EQ(x.tau.transitions, y.tau.transitions);
    ASSERT_EQ(x.runs.size(), y.runs.size());
    for (std::size_t k = 0; k < x.runs.size(); ++k) {
      EXPECT_EQ(x.runs[k].seed, y.runs[k].seed);
      EXPECT_EQ(x.runs[k].J_st, y.runs[k].J_st);
      EXPECT_TRUE(x.runs[k].transition.tau == y.runs[k].transition.tau ||
                  (std::isnan(x.runs[k].transition.tau) && std::isnan(y.runs[k].transition.tau)));
    }
  }
  // No timestamps in the file: the bytes agree too.
  std::ifstream fa(a_path, std::ios::binary), fb(b_path, std::ios::binary);
  const std::string bytes_a((std::istreambuf_iterator<char>(fa)), {}),
      bytes_b((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_TRUE(bytes_a == bytes_b) << a_path << " and " << b_path << " differ in their bytes";
}

// One whole sweep, made once and compared against by the other tests.
const fs::path& whole_sweep() {
  static const fs::path dir = [] {
    const fs::path d = scratch("whole");
    const std::string sweep = write_sweep(d.parent_path() / "defs", 2, 3000);
    EXPECT_EQ(shell(kExe + " sweep " + sweep + " --out " + d.string() + " --jobs 2"), 0);
    return d;
  }();
  return dir;
}

} // namespace

TEST(Ensemble, SmallRealEnsembleJamsAtSmallWidthAndNotAtLargeWidth) {
  const fs::path narrow = scratch("ensemble-narrow"), wide = scratch("ensemble-wide");
  ASSERT_EQ(shell(kExe + " ensemble " + kScene + " --runs 2 --jobs 2 --out " + narrow.string() +
                  " " + kFast + "--set run.steps=3000 --set control.w=2.0"),
            0);
  ASSERT_EQ(shell(kExe + " ensemble " + kScene + " --runs 2 --jobs 2 --out " + wide.string() + " " +
                  kFast + "--set run.steps=3000 --set control.w=2.8"),
            0);
  const EnsembleSummary n = read_ensemble_file((narrow / "ensemble.h5").string());
  const EnsembleSummary w = read_ensemble_file((wide / "ensemble.h5").string());
  ASSERT_EQ(n.runs.size(), 2u);
  EXPECT_EQ(n.runs[0].seed, 1);
  EXPECT_EQ(n.runs[1].seed, 2);
  // w = 2.0 jams during the start-up from rest: flagged with a bound, never a silent τ.
  EXPECT_EQ(n.tau.transitions, 0);
  for (const auto& r : n.runs) {
    EXPECT_EQ(r.transition.status, TransitionStatus::startup) << r.transition.reason;
    EXPECT_TRUE(std::isnan(r.transition.tau));
    EXPECT_GT(r.transition.tau_bound, 0.0);
    EXPECT_LT(r.transition.tau_bound, 120.0);
  }
  EXPECT_GT(n.J_st_mean, 0.9); // jammed flow moves with the wave
  EXPECT_EQ(w.tau.transitions, 0);
  EXPECT_EQ(w.runs[0].transition.status, TransitionStatus::none) << w.runs[0].transition.reason;
  EXPECT_TRUE(std::isnan(w.runs[0].transition.tau));
  EXPECT_TRUE(std::isnan(w.tau.tau_mean));
  EXPECT_LT(w.J_st_mean, 0.3);
  EXPECT_EQ(n.t.size(), n.J_mean.size());
  EXPECT_EQ(n.t.size(), n.chi_J.size());
  EXPECT_NEAR(n.t.back(), 3000 * 5.48e-2, 1e-9);
  // The ensemble as run.h5 files: each run keeps its own.
  EXPECT_TRUE(fs::exists(narrow / "run-000" / "run.h5"));
  EXPECT_TRUE(fs::exists(narrow / "run-001" / "run.h5"));
}

TEST(Ensemble, BadInputExitsWithTwoAndNamesIt) {
  std::string out;
  EXPECT_EQ(
      shell(kExe + " ensemble " + kScene + " --runs 0 --out " + scratch("bad").string(), &out), 2);
  EXPECT_NE(out.find("--runs 0"), std::string::npos) << out;
  EXPECT_EQ(shell(kExe + " ensemble " + kScene + " --runs 2 --out " + scratch("bad2").string() +
                      " --set control.w=3.5",
                  &out),
            2);
  EXPECT_NE(out.find("control.w = 3.5"), std::string::npos) << out;
}

TEST(Sweep, ShardUnionEqualsTheWholeSweep) {
  const fs::path sharded = scratch("sharded");
  const std::string sweep = write_sweep(sharded.parent_path() / "defs", 2, 3000);
  ASSERT_EQ(shell(kExe + " sweep " + sweep + " --out " + sharded.string() + " --shard 1/2"), 0);
  ASSERT_EQ(shell(kExe + " sweep " + sweep + " --out " + sharded.string() + " --shard 0/2"), 0);
  EXPECT_FALSE(fs::exists(sharded / "sweep.h5")); // only collect merges shards
  ASSERT_EQ(shell(kExe + " collect " + sharded.string()), 0);
  expect_same_results((whole_sweep() / "sweep.h5").string(), (sharded / "sweep.h5").string());
  // The whole sweep run again into the collected folder: nothing to do, and it stays collectable.
  std::string out;
  EXPECT_EQ(shell(kExe + " sweep " + sweep + " --out " + sharded.string(), &out), 0) << out;
  EXPECT_EQ(shell(kExe + " collect " + sharded.string(), &out), 0) << out;
  expect_same_results((whole_sweep() / "sweep.h5").string(), (sharded / "sweep.h5").string());
}

TEST(Sweep, ResumeAfterAnInterruptionFinishesWithIdenticalResults) {
  const fs::path dir = scratch("resumed");
  const std::string sweep = write_sweep(dir.parent_path() / "defs", 2, 3000);
  const fs::path first_run = fs::path(SweepPlan::run_directory(dir.string(), 0, 0));
  // Start the sweep in its own process group, kill the whole group with SIGKILL once the first
  // run has finished: the parent and whichever child runs are gone at once, mid-run.
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const std::string log = (dir.parent_path() / "resumed.log").string();
    freopen(log.c_str(), "w", stderr);
    execl(kExe.c_str(), kExe.c_str(), "sweep", sweep.c_str(), "--out", dir.c_str(), (char*)nullptr);
    _exit(127);
  }
  setpgid(pid, pid);
  // Wait for the first run's marker, or for the sweep to end on its own (no wall-clock limit: the
  // verdict must not depend on how fast the machine is).
  int status = 0;
  bool ended = false;
  while (!fs::exists(first_run / "done") && !ended) {
    ended = waitpid(pid, &status, WNOHANG) == pid;
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(-pid, SIGKILL);
  if (!ended) waitpid(pid, &status, 0);
  ASSERT_TRUE(fs::exists(first_run / "done"));
  ASSERT_FALSE(fs::exists(dir / "sweep.h5")) << "the sweep finished before it could be interrupted";
  const auto first_time = fs::last_write_time(first_run / "run.h5");

  std::string out;
  ASSERT_EQ(shell(kExe + " sweep " + sweep + " --out " + dir.string(), &out), 0) << out;
  EXPECT_NE(out.find("already finished"), std::string::npos) << out;
  EXPECT_EQ(fs::last_write_time(first_run / "run.h5"), first_time)
      << "a finished run was run again";
  expect_same_results((whole_sweep() / "sweep.h5").string(), (dir / "sweep.h5").string());
}

TEST(Sweep, CollectRejectsShardsOfAnotherSweepAndMissingShards) {
  const fs::path dir = scratch("mismatch"), other = scratch("mismatch-other");
  const std::string sweep = write_sweep(dir.parent_path() / "defs-a", 2, 3000);
  const std::string different =
      write_sweep(dir.parent_path() / "defs-b", 2, 2000); // other run.steps
  ASSERT_EQ(shell(kExe + " sweep " + sweep + " --out " + dir.string() + " --shard 0/2"), 0);
  std::string out;
  EXPECT_EQ(shell(kExe + " collect " + dir.string(), &out), 2);
  EXPECT_NE(out.find("shard 1/2 has not finished"), std::string::npos) << out;

  ASSERT_EQ(shell(kExe + " sweep " + different + " --out " + other.string() + " --shard 1/2"), 0);
  fs::copy(other / "shards" / "shard-1-of-2.txt", dir / "shards" / "shard-1-of-2.txt");
  EXPECT_EQ(shell(kExe + " collect " + dir.string(), &out), 2);
  EXPECT_NE(out.find("shard-1-of-2.txt: fingerprint"), std::string::npos) << out;
  EXPECT_NE(out.find("different sweep"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "sweep.h5"));

  // A shard of the same sweep split another way.
  fs::remove(dir / "shards" / "shard-1-of-2.txt");
  ASSERT_EQ(shell(kExe + " sweep " + sweep + " --out " + dir.string() + " --shard 2/3"), 0);
  EXPECT_EQ(shell(kExe + " collect " + dir.string(), &out), 2);
  EXPECT_NE(out.find("shards must split the sweep the same way"), std::string::npos) << out;

  // The same --out for a different sweep is refused before anything runs.
  EXPECT_EQ(shell(kExe + " sweep " + different + " --out " + dir.string(), &out), 2);
  EXPECT_NE(out.find("holds a different sweep"), std::string::npos) << out;
}

TEST(Sweep, BadSweepFilesExitWithTwo) {
  const fs::path dir = scratch("badsweep");
  fs::create_directories(dir);
  std::string out;
  std::ofstream(dir / "a.toml") << "scene = \"" << kScene
                                << "\"\n[grid]\n\"control.w\" = [2.0, 9.0]\n";
  EXPECT_EQ(
      shell(kExe + " sweep " + (dir / "a.toml").string() + " --out " + (dir / "o").string(), &out),
      2);
  EXPECT_NE(out.find("control.w = 9"), std::string::npos) << out;
  std::ofstream(dir / "b.toml") << "scene = \"missing.toml\"\n";
  EXPECT_EQ(
      shell(kExe + " sweep " + (dir / "b.toml").string() + " --out " + (dir / "o").string(), &out),
      2);
  EXPECT_NE(out.find("no such file"), std::string::npos) << out;
  EXPECT_EQ(shell(kExe + " sweep " + (dir / "b.toml").string() + " --out " + (dir / "o").string() +
                      " --shard 2/2",
                  &out),
            2);
  EXPECT_NE(out.find("--shard 2/2"), std::string::npos) << out;
  std::ofstream(dir / "c.toml")
      << "scene = \"" << kScene << "\"\n[[grid]]\n\"control.w\" = [2.0]\n"
      << "\"run.steps\" = 100\n[[grid]]\n\"run.steps\" = 200\n\"control.w\" = 2.5\n";
  EXPECT_EQ(
      shell(kExe + " sweep " + (dir / "c.toml").string() + " --out " + (dir / "o").string(), &out),
      2);
  EXPECT_NE(out.find("[[grid]] block 2 has the keys run.steps, control.w, but block 1 has "
                     "control.w, run.steps"),
            std::string::npos)
      << out;
}

TEST(Sweep, GridBlocksAreTheUnionOfTheirProducts) {
  // Other widths and another run length per strain rate, in one sweep.
  const fs::path dir = scratch("blocks");
  fs::create_directories(dir);
  std::ofstream(dir / "s.toml")
      << "scene = \"" << kScene << "\"\n"
      << "[[grid]]\n\"control.strain_rate\" = 0.183\n\"control.w\" = [2.0, 2.8]\n"
      << "\"run.steps\" = 300\n"
      << "[[grid]]\n\"control.strain_rate\" = 0.0913\n\"control.w\" = [2.9]\n"
      << "\"run.steps\" = 600\n"
      << "[ensemble]\nruns = 1\n[set]\n\"tube.length\" = 20.0\n\"control.N\" = 80\n";
  std::string out;
  ASSERT_EQ(shell(kExe + " sweep " + (dir / "s.toml").string() + " --out " + (dir / "o").string() +
                      " --jobs 2",
                  &out),
            0)
      << out;
  const SweepResults r = read_sweep_file((dir / "o" / "sweep.h5").string());
  ASSERT_EQ(r.points.size(), 3u);
  EXPECT_DOUBLE_EQ(r.points[0].parameters.w, 2.0);
  EXPECT_DOUBLE_EQ(r.points[1].parameters.w, 2.8);
  EXPECT_DOUBLE_EQ(r.points[2].parameters.w, 2.9);
  EXPECT_DOUBLE_EQ(r.points[2].parameters.strain_rate, 0.0913);
  EXPECT_NEAR(r.points[0].t.back(), 300 * 5.48e-2, 1e-9);
  EXPECT_NEAR(r.points[2].t.back(), 600 * 5.48e-2, 1e-9);
}

#ifdef PERIGRAN_MPIRUN
TEST(Sweep, MpiSweepGivesTheSameResults) {
  // Root in containers and CI: OpenMPI refuses root unless told. The launcher is probed first
  // (two processes running `true`): an mpirun that cannot start processes here skips the test.
  const std::string mpirun = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
                             std::string(PERIGRAN_MPIRUN) + " --oversubscribe -np 2";
  if (const std::string why = perigran::testing::mpirun_unusable(PERIGRAN_MPIRUN, mpirun);
      !why.empty())
    GTEST_SKIP() << why;
  const fs::path dir = scratch("mpi");
  const std::string sweep = write_sweep(dir.parent_path() / "defs", 2, 3000);
  std::string out;
  ASSERT_EQ(shell(mpirun + " " + kExe + " sweep " + sweep + " --out " + dir.string(), &out), 0)
      << out;
  EXPECT_NE(out.find("MPI sweep"), std::string::npos) << out;
  expect_same_results((whole_sweep() / "sweep.h5").string(), (dir / "sweep.h5").string());
}
#endif

TEST(Analyze, WritesTheReportWithWcAndThePlots) {
  std::string out;
  ASSERT_EQ(shell(kExe + " analyze " + whole_sweep().string(), &out), 0) << out;
  std::ifstream in(whole_sweep() / "report.md");
  std::stringstream report;
  report << in.rdbuf();
  // Widths 2.0 (jammed) and 2.8 (not): the J_st jump is bracketed by them; w = 2.0 jams during the
  // start-up, so there is no τ to fit a divergence to, and the report says so.
  EXPECT_NE(report.str().find("w_c (J_st jump) = 2.40 ± 0.40"), std::string::npos) << report.str();
  EXPECT_NE(report.str().find("w_c (tau divergence): not fitted"), std::string::npos)
      << report.str();
  EXPECT_NE(report.str().find("w = 2: 2 of 2 runs jammed during the start-up"), std::string::npos)
      << report.str();
  EXPECT_FALSE(fs::exists(whole_sweep() / "plots" / "tau_vs_distance.png"));
  EXPECT_NE(report.str().find("plots/kymograph_p0001.png"), std::string::npos) << report.str();
  for (const char* plot :
       {"flux_vs_time.png", "J_st_vs_w.png", "chi_J_vs_time.png", "hysteresis.png",
        "kymograph_p0000.png", "kymograph_p0001.png"}) { // one kymograph per point
    const fs::path p = whole_sweep() / "plots" / plot;
    ASSERT_TRUE(fs::exists(p)) << p;
    std::ifstream png(p, std::ios::binary);
    char magic[8] = {};
    png.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << p;
    EXPECT_GT(fs::file_size(p), 10000u) << p;
  }
  const fs::path empty = scratch("empty"); // (scratch removes what it names)
  fs::create_directories(empty);
  EXPECT_EQ(shell(kExe + " analyze " + empty.string(), &out), 2);
  EXPECT_NE(out.find("neither sweep.h5 nor ensemble.h5"), std::string::npos) << out;
  EXPECT_EQ(shell(kExe + " analyze " + scratch("nowhere").string(), &out), 2);
  EXPECT_NE(out.find("nowhere: no such file or folder"), std::string::npos) << out;
}

TEST(Ensemble, MoreSeedsExtendAnEnsembleAndItsReportIsItsOwn) {
  const fs::path dir = scratch("extend");
  const std::string common =
      " --jobs 2 --out " + dir.string() + " " + kFast + "--set run.steps=1500 --set control.w=2.8";
  std::string out;
  ASSERT_EQ(shell(kExe + " ensemble " + kScene + " --runs 2" + common, &out), 0) << out;
  const EnsembleSummary two = read_ensemble_file((dir / "ensemble.h5").string());
  ASSERT_EQ(shell(kExe + " ensemble " + kScene + " --runs 3" + common, &out), 0) << out;
  EXPECT_NE(out.find("extending the ensemble"), std::string::npos) << out;
  EXPECT_NE(out.find("2 of 3 runs already finished"), std::string::npos) << out;
  const EnsembleSummary three = read_ensemble_file((dir / "ensemble.h5").string());
  ASSERT_EQ(three.runs.size(), 3u);
  EXPECT_EQ(three.runs[2].seed, 3);
  EXPECT_EQ(three.J_runs[0], two.J_runs[0]); // the first runs are kept, bit for bit
  EXPECT_EQ(three.J_runs[1], two.J_runs[1]);
  EXPECT_EQ(shell(kExe + " ensemble " + kScene + " --runs 2" + common, &out), 2); // fewer: refused
  EXPECT_NE(out.find("holds an ensemble of 3 runs"), std::string::npos) << out;
  // analyze on an ensemble: its own report, not a one-point sweep's.
  ASSERT_EQ(shell(kExe + " analyze " + dir.string(), &out), 0) << out;
  std::ifstream in(dir / "report.md");
  std::stringstream report;
  report << in.rdbuf();
  EXPECT_NE(report.str().find("# perigran analysis of an ensemble"), std::string::npos)
      << report.str();
  EXPECT_NE(report.str().find("| 3 | none |"), std::string::npos) << report.str();
  EXPECT_EQ(report.str().find("J_st jump"), std::string::npos) << report.str();
  EXPECT_TRUE(fs::exists(dir / "plots" / "flux_vs_time.png"));
  EXPECT_TRUE(fs::exists(dir / "plots" / "chi_J_vs_time.png"));
}

// A run stopped by a guard fails an ensemble unless guard_stops = "exclude": then it counts as
// done (not redone on resume), is left out of every statistic, and ensemble.h5, the report and
// info say so. guards.max_overlap = 0.975 stops seed 3 alone on this tiny scene (its overlap
// reaches 0.987; the other seeds stay below 0.97).
TEST(Ensemble, GuardStoppedRunsFailUnlessExcludedAndAreThenCounted) {
  const std::string common =
      " --runs 4 --jobs 2 " + kFast +
      "--set run.steps=400 --set control.w=2.0 --set guards.max_overlap=0.975";
  std::string out;
  const fs::path failing = scratch("guard-fail");
  EXPECT_EQ(shell(kExe + " ensemble " + kScene + common + " --out " + failing.string(), &out), 1);
  // The progress line gives the guard's own reason, not only "see run.log".
  EXPECT_NE(out.find("(seed 3) failed with status 3: run stopped at step"), std::string::npos)
      << out;
  EXPECT_NE(out.find("exceeds guards.max_overlap = 0.975"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(failing / "ensemble.h5"));
  // info on the folder without ensemble.h5 says what each run did, and why.
  ASSERT_EQ(shell(kExe + " info " + failing.string(), &out), 0) << out;
  EXPECT_NE(out.find("3 of 4 runs finished"), std::string::npos) << out;
  EXPECT_NE(out.find("run-000                finished"), std::string::npos) << out;
  EXPECT_NE(out.find("run-002                failed: run stopped at step"), std::string::npos)
      << out;
  // A run the plan holds that never started is listed too (plan.txt counts the runs).
  fs::remove_all(failing / "run-003");
  ASSERT_EQ(shell(kExe + " info " + failing.string(), &out), 0) << out;
  EXPECT_NE(out.find("2 of 4 runs finished"), std::string::npos) << out;
  EXPECT_NE(out.find("run-003                not started"), std::string::npos) << out;

  const fs::path dir = scratch("guard-exclude");
  const std::string excluding =
      kExe + " ensemble " + kScene + common + " --guard-stops exclude --out " + dir.string();
  ASSERT_EQ(shell(excluding, &out), 0) << out;
  EXPECT_NE(out.find("(seed 3) stopped by a guard, excluded"), std::string::npos) << out;
  EXPECT_NE(out.find("1 of 4 runs stopped by a guard and left out (seeds 3)"), std::string::npos)
      << out;
  const EnsembleSummary e = read_ensemble_file((dir / "ensemble.h5").string());
  ASSERT_EQ(e.runs.size(), 3u);
  ASSERT_EQ(e.excluded.size(), 1u);
  EXPECT_EQ(e.excluded[0].seed, 3);
  EXPECT_NE(e.excluded[0].reason.find("exceeds guards.max_overlap"), std::string::npos);
  for (const auto& r : e.runs)
    EXPECT_NE(r.seed, 3);
  EXPECT_EQ(e.J_runs.size(), 3u);
  ASSERT_EQ(shell(excluding, &out), 0) << out; // resumed: nothing is redone
  EXPECT_NE(out.find("4 of 4 runs already finished"), std::string::npos) << out;
  ASSERT_EQ(shell(kExe + " info " + dir.string(), &out), 0) << out;
  EXPECT_NE(out.find("1 more runs stopped by a guard"), std::string::npos) << out;
  ASSERT_EQ(shell(kExe + " analyze " + dir.string(), &out), 0) << out;
  std::ifstream in(dir / "report.md");
  const std::string report((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(report.find("seed 3: stopped by a guard"), std::string::npos) << report;
  // In a sweep file the same is [ensemble] guard_stops; other values are refused.
  const fs::path defs = scratch("guard-defs");
  fs::create_directories(defs);
  std::ofstream(defs / "bad.toml")
      << "scene = \"" << kScene << "\"\n[grid]\n\"control.w\" = [2.0]\n"
      << "[ensemble]\nruns = 1\nguard_stops = \"ignore\"\n";
  EXPECT_EQ(shell(kExe + " sweep " + (defs / "bad.toml").string() + " --out " +
                      scratch("guard-bad").string(),
                  &out),
            2);
  EXPECT_NE(out.find("guard_stops = ignore: expected \"fail\" or \"exclude\""), std::string::npos)
      << out;
}

// A --set (or [set]) of a grid key would be replaced at every point: refused.
TEST(Sweep, AFixedValueForAGridKeyIsRefused) {
  const fs::path defs = scratch("grid-set");
  const std::string sweep = write_sweep(defs, 1, 100);
  std::string out;
  EXPECT_EQ(shell(kExe + " sweep " + sweep + " --set control.w=2.4 --out " +
                      scratch("grid-set-out").string(),
                  &out),
            2);
  EXPECT_NE(out.find("--set control.w=2.4: control.w is a grid key of this sweep"),
            std::string::npos)
      << out;
}
