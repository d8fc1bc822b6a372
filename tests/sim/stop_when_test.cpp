// run.stop_when = "jammed": a run ends once J/J̃, averaged over one period, has stayed at the
// jammed level for run.stop_hold_periods periods; the stop is in /events/log; stopping changes
// nothing before it; a resumed run stops at the same step; a comoving start is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_runner.h"
#include "sim/io/run_file.h"
#include "test_scenes.h"

namespace fs = std::filesystem;
using namespace perigran;

namespace {

using perigran::testing::run_cli;
fs::path fresh_dir(const std::string& name) {
  return perigran::testing::fresh_dir("stop", name);
}

const std::string kJammingRun =
    " --set control.w=2.3 --set run.steps=20000 --set output.frame_every=0 "
    "--set output.timeseries_every=1";

} // namespace

TEST(StopWhenJammed, StopsAfterTheHoldAndChangesNothingBeforeIt) {
  const fs::path stopped = fresh_dir("stopped"), full = fresh_dir("full");
  std::string out;
  ASSERT_EQ(run_cli("run " + perigran::testing::paper_scene_path() + " --out " + stopped.string() +
                        kJammingRun + " --set run.stop_when=jammed",
                    &out),
            0)
      << out;
  EXPECT_NE(out.find("stopped at step"), std::string::npos)
      << out; // said on stderr, not only in the file
  ASSERT_EQ(run_cli("run " + perigran::testing::paper_scene_path() + " --out " + full.string() +
                    kJammingRun),
            0);
  const RunFileContents s = read_run_file((stopped / "run.h5").string());
  const RunFileContents f = read_run_file((full / "run.h5").string());
  ASSERT_LT(s.step.back(), 20000);
  // The stop is logged, at the last row's time.
  bool logged = false;
  for (const auto& entry : s.log)
    if (entry.kind == "stop") {
      logged = true;
      EXPECT_EQ(entry.step, s.step.back());
      EXPECT_NE(entry.message.find("jammed"), std::string::npos) << entry.message;
    }
  EXPECT_TRUE(logged);
  // Bit for bit the same flux as the run that went on.
  ASSERT_LE(s.J.size(), f.J.size());
  for (std::size_t i = 0; i < s.J.size(); ++i)
    ASSERT_EQ(s.J[i], f.J[i]) << "row " << i;
  // Independently: over the last 20 periods every one-period mean of J/J̃ is >= 0.8, and the
  // criterion was not met earlier (some one-period mean in the 20 periods before the stop's
  // last-but-one sample is below 0.8).
  const double T = 10.0 / (0.183 * 10.0), dt = 5.48e-2;
  const auto per_period = static_cast<std::size_t>(std::lround(T / dt));
  auto period_mean_ending_at = [&](std::size_t i) {
    double sum = 0;
    for (std::size_t j = i + 1 - per_period; j <= i; ++j)
      sum += s.J_over_Jtilde[j];
    return sum / per_period;
  };
  const std::size_t last = s.J.size() - 1, hold = 20 * per_period;
  ASSERT_GT(last, hold + 2 * per_period);
  for (std::size_t i = last - hold + per_period; i <= last; i += per_period / 4)
    EXPECT_GE(period_mean_ending_at(i), 0.8 - 0.02) << "t = " << s.t[i];
  double lowest_before = 1e9;
  for (std::size_t i = last - hold - 2 * per_period; i + per_period < last - hold + per_period; ++i)
    lowest_before = std::min(lowest_before, period_mean_ending_at(i));
  EXPECT_LT(lowest_before, 0.8 + 0.02) << "the hold could have been complete earlier";
  fs::remove_all(stopped);
  fs::remove_all(full);
}

TEST(StopWhenJammed, AResumedRunStopsAtTheSameStep) {
  const fs::path whole = fresh_dir("whole"), parts = fresh_dir("parts");
  const std::string common =
      kJammingRun + " --set run.stop_when=jammed --set output.checkpoint_every=1000";
  ASSERT_EQ(
      run_cli("run " + perigran::testing::paper_scene_path() + " --out " + whole.string() + common),
      0);
  const RunFileContents w = read_run_file((whole / "run.h5").string());
  // Interrupt inside the hold (the jam starts before t ≈ 150 at w = 2.3, the stop comes ~110
  // later).
  const std::int64_t halt = w.step.back() - 800;
  ASSERT_GT(halt, 1000);
  ASSERT_EQ(run_cli("run " + perigran::testing::paper_scene_path() + " --out " + parts.string() +
                    common + " --halt-after " + std::to_string(halt)),
            130); // as SIGINT: interrupted, with a checkpoint
  ASSERT_EQ(run_cli("run --resume " + parts.string()), 0);
  const RunFileContents p = read_run_file((parts / "run.h5").string());
  EXPECT_EQ(p.step.back(), w.step.back());
  EXPECT_EQ(p.J, w.J);
  fs::remove_all(whole);
  fs::remove_all(parts);
}

TEST(StopWhenJammed, BadSettingsAreRefusedWithTheirNames) {
  std::string out;
  EXPECT_EQ(run_cli("run " + perigran::testing::paper_scene_path() + " --out " +
                        fresh_dir("bad1").string() +
                        " --set run.stop_when=jammed --set run.initial=comoving",
                    &out),
            2);
  EXPECT_NE(out.find("comoving"), std::string::npos) << out;
  EXPECT_EQ(run_cli("run " + perigran::testing::paper_scene_path() + " --out " +
                        fresh_dir("bad2").string() + " --set run.stop_when=sometimes",
                    &out),
            2);
  EXPECT_NE(out.find("run.stop_when"), std::string::npos) << out;
  EXPECT_EQ(run_cli("run " + perigran::testing::paper_scene_path() + " --out " +
                        fresh_dir("bad3").string() + " --set run.stop_hold_periods=0",
                    &out),
            2);
  EXPECT_NE(out.find("run.stop_hold_periods"), std::string::npos) << out;
}
