// τ on real runs of the paper's scene, not on made-up curves: a run from rest spins up for about
// 100 time units before its unjammed plateau, and that start-up fooled the earlier τ fit (it
// reported τ ≈ 60–90 at w = 2.5, where the runs leave their plateau at t ≈ 250–400).
//   - a small real ensemble at w = 2.5 (4 runs, 16,000 steps, a few seconds): each run's τ lies
//     between an independent marker of when its smoothed J/J̃ leaves the plateau and the time it
//     reaches the jammed level, shortly before it is midway; χ_J peaks after ⟨τ⟩;
//   - a real sweep over w = 2.45, 2.5, 2.55 (4 runs each, stopped once jammed): ⟨τ⟩ rises with w
//     toward w_c.
// The markers are computed here, with code of their own, from the runs' J/J̃ in ensemble.h5.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/critical_width.h"
#include "analysis/ensemble.h"
#include "analysis/sweep_plan.h"
#include "analysis/sweep_store.h"
#include "shell.h"
#include "sim/io/run_file.h"

namespace fs = std::filesystem;
using namespace perigran::analysis;

namespace {

const std::string kExe = PERIGRAN_EXECUTABLE;
const std::string kScene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";

const perigran::analysis::testing::ScratchRoot scratch("transition-test");
using perigran::analysis::testing::shell;

// J/J̃ averaged over the samples within ±T/2 of each sample (written out, not the library's).
std::vector<double> period_average(const std::vector<double>& t, const std::vector<double>& y,
                                   double T) {
  std::vector<double> out(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    double sum = 0;
    int n = 0;
    for (std::size_t j = 0; j < y.size(); ++j)
      if (std::abs(t[j] - t[i]) <= T / 2) sum += y[j], ++n;
    out[i] = sum / n;
  }
  return out;
}

struct Markers {
  double level = 0, jammed = 0;
  double t_leave = NAN, t_jammed = NAN, t_half = NAN;
};

// The run's level at t_plateau (well after the start-up, before any rise), its jammed level (mean
// over the last quarter), the last time before the half-way point at which the smoothed flux was
// within 0.1 of the plateau level, and the first time it came within 0.1 of the jammed level.
Markers markers(const std::vector<double>& t, const std::vector<double>& y, double T,
                double t_plateau) {
  const std::vector<double> s = period_average(t, y, T);
  Markers m;
  std::size_t i_p = 0;
  while (t[i_p] < t_plateau)
    ++i_p;
  m.level = s[i_p];
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 0.75 * t.back()) sum += y[i], ++n;
  m.jammed = sum / n;
  const double half = 0.5 * (m.level + m.jammed);
  std::size_t i_half = i_p;
  while (i_half < t.size() && s[i_half] < half)
    ++i_half;
  if (i_half < t.size()) m.t_half = t[i_half];
  for (std::size_t i = i_p; i < i_half; ++i)
    if (s[i] <= m.level + 0.1) m.t_leave = t[i];
  for (std::size_t i = i_p; i < t.size(); ++i)
    if (s[i] >= m.jammed - 0.1) {
      m.t_jammed = t[i];
      break;
    }
  return m;
}

} // namespace

TEST(TransitionOnRealRuns, TauLiesBetweenLeavingThePlateauAndReachingTheJammedLevel) {
  const fs::path dir = scratch("w2.5");
  std::string out;
  ASSERT_EQ(shell(kExe + " ensemble " + kScene + " --runs 4 --jobs 2 --out " + dir.string() +
                      " --set control.w=2.5 --set run.steps=16000 --set output.frame_every=0",
                  &out),
            0)
      << out;
  const EnsembleSummary e = read_ensemble_file((dir / "ensemble.h5").string());
  ASSERT_EQ(e.runs.size(), 4u);
  const double T = e.parameters.period;
  for (std::size_t k = 0; k < e.runs.size(); ++k) {
    const Transition& tr = e.runs[k].transition;
    // J/J̃ spins up from rest in ~100 time units at ε̇ = 0.183; t = 150 is on the plateau of
    // every run of this ensemble (their rises start after t = 250).
    const Markers m = markers(e.t, e.J_runs[k], T, 150.0);
    ASSERT_EQ(tr.status, TransitionStatus::found) << "run " << k << ": " << tr.reason;
    ASSERT_TRUE(std::isfinite(m.t_leave) && std::isfinite(m.t_jammed)) << "run " << k;
    EXPECT_GT(m.jammed - m.level, 0.4)
        << "run " << k << " jumps from " << m.level << " to " << m.jammed;
    EXPECT_GE(tr.tau, m.t_leave) << "run " << k << " leaves its plateau (J/J~ = " << m.level
                                 << ") at t = " << m.t_leave;
    EXPECT_LE(tr.tau, m.t_jammed) << "run " << k
                                  << " reaches its jammed level at t = " << m.t_jammed;
    // τ marks where the rise begins: before the smoothed J/J̃ is midway to the jammed level, and
    // not long before (plateau to midway takes ~30–45 here; the old fit's τ was ~300 earlier).
    EXPECT_LE(tr.tau, m.t_half) << "run " << k << " is midway at t = " << m.t_half;
    EXPECT_LT(m.t_half - tr.tau, 100.0) << "run " << k << " is midway at t = " << m.t_half;
    // Neither line is fitted to the steep part of the spin-up (J/J̃ from 0 to ~0.2 in the first
    // ~80 time units), and the gentle line is the gentler of the two.
    EXPECT_GE(tr.gentle.t_begin, 80.0) << "run " << k;
    EXPECT_LT(tr.gentle.slope, 0.5 * tr.steep.slope) << "run " << k;
    EXPECT_GT(tr.steep.slope, 0.0) << "run " << k;
  }
  EXPECT_EQ(e.tau.transitions, 4);
  // analyze on one run's folder prints that run's τ and J_st (4 digits), the numbers the
  // ensemble holds, and τ lies between the run's own markers.
  for (std::size_t k = 0; k < e.runs.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "run-%03zu", k);
    ASSERT_EQ(shell(kExe + " analyze " + (dir / name).string(), &out), 0) << out;
    char tau[64], J_st[64];
    std::snprintf(tau, sizeof tau, "tau = %.4g ", e.runs[k].transition.tau);
    std::snprintf(J_st, sizeof J_st, "J_st/J~ = %.4g ", e.runs[k].J_st);
    EXPECT_NE(out.find(tau), std::string::npos) << tau << " in\n" << out;
    EXPECT_NE(out.find(J_st), std::string::npos) << J_st << " in\n" << out;
    EXPECT_FALSE(fs::exists(dir / name / "report.md")) << "one run's analysis writes no files";
  }
  // χ_J peaks while the runs jump at different times: after ⟨τ⟩, before the last run is jammed.
  EXPECT_GT(e.t_chi_J_max, e.tau.tau_mean);
  double last_jammed = 0;
  for (std::size_t k = 0; k < e.runs.size(); ++k)
    last_jammed = std::max(last_jammed, markers(e.t, e.J_runs[k], T, 150.0).t_jammed);
  EXPECT_LT(e.t_chi_J_max, last_jammed);
}

TEST(TransitionOnRealRuns, MeanTauRisesWithTheWidthTowardWc) {
  const fs::path dir = scratch("sweep");
  fs::create_directories(dir.parent_path() / "defs");
  const fs::path sweep = dir.parent_path() / "defs" / "sweep.toml";
  std::ofstream(sweep)
      // Runs stop once jammed (run.stop_when): at w = 2.55 τ is ~1200, so they are planned to t =
      // 2740.
      << "scene = \"" << kScene << "\"\n[grid]\n\"control.w\" = [2.45, 2.5, 2.55]\n"
      << "[ensemble]\nruns = 4\n[set]\n\"run.steps\" = 50000\n\"output.frame_every\" = 0\n"
      << "\"run.stop_when\" = \"jammed\"\n";
  std::string out;
  ASSERT_EQ(shell(kExe + " sweep " + sweep.string() + " --out " + dir.string() + " --jobs 2", &out),
            0)
      << out;
  const SweepResults r = read_sweep_file((dir / "sweep.h5").string());
  ASSERT_EQ(r.points.size(), 3u);
  std::vector<std::pair<double, double>> tau_by_w;
  for (const auto& p : r.points) {
    ASSERT_GE(p.tau.transitions, 3) << "w = " << p.parameters.w;
    tau_by_w.emplace_back(p.parameters.w, p.tau.tau_mean);
  }
  std::sort(tau_by_w.begin(), tau_by_w.end());
  for (std::size_t i = 0; i + 1 < tau_by_w.size(); ++i)
    EXPECT_LT(tau_by_w[i].second, tau_by_w[i + 1].second)
        << "<tau>(w = " << tau_by_w[i].first << ") = " << tau_by_w[i].second
        << ", <tau>(w = " << tau_by_w[i + 1].first << ") = " << tau_by_w[i + 1].second;
  // Far from the old, start-up-fooled values (≈ 60–90 at w = 2.5).
  EXPECT_GT(tau_by_w.back().second, 250.0);
}

// The J_st jump on a real sweep, against a marker of its own: the runs' "stop" events (a run stops
// once it has been jammed for 20 periods; read from each run.h5, not from J_st). At t = 1096 the
// runs at w = 2.3 and 2.45 stop jammed (J_st/J̃ ≈ 0.94, 0.91) and none at 2.7 and 2.9, where the
// unjammed flux still falls (≈ 0.37 → 0.15): the jump must be the bracket the stops give.
TEST(TransitionOnRealRuns, TheJStJumpIsWhereRunsStopJamming) {
  const fs::path dir = scratch("jump");
  fs::create_directories(dir.parent_path() / "defs-jump");
  const fs::path sweep = dir.parent_path() / "defs-jump" / "sweep.toml";
  std::ofstream(sweep) << "scene = \"" << kScene
                       << "\"\n[grid]\n\"control.w\" = [2.3, 2.45, 2.7, 2.9]\n"
                       << "[ensemble]\nruns = 3\n[set]\n\"run.steps\" = 20000\n"
                       << "\"output.timeseries_every\" = 20\n\"run.stop_when\" = \"jammed\"\n";
  std::string out;
  ASSERT_EQ(shell(kExe + " sweep " + sweep.string() + " --out " + dir.string() + " --jobs 2", &out),
            0)
      << out;
  // The marker: the widest width where most runs stopped jammed, the narrowest where none did.
  const SweepResults r = read_sweep_file((dir / "sweep.h5").string());
  double widest_jammed = -1, narrowest_free = 1e9;
  for (std::size_t p = 0; p < r.points.size(); ++p) {
    int stopped = 0;
    for (int k = 0; k < 3; ++k) {
      const auto run = perigran::read_run_file(
          (fs::path(SweepPlan::run_directory(dir.string(), p, k)) / "run.h5").string());
      for (const auto& entry : run.log)
        stopped += entry.kind == "stop";
    }
    const double w = r.points[p].parameters.w;
    if (stopped >= 2) widest_jammed = std::max(widest_jammed, w);
    if (stopped == 0) narrowest_free = std::min(narrowest_free, w);
  }
  ASSERT_DOUBLE_EQ(widest_jammed, 2.45);
  ASSERT_DOUBLE_EQ(narrowest_free, 2.7);
  std::vector<double> w, J;
  for (const auto& p : r.points)
    w.push_back(p.parameters.w), J.push_back(p.J_st_mean);
  const JumpEstimate jump = jump_critical_width(w, J);
  ASSERT_TRUE(jump.found);
  EXPECT_DOUBLE_EQ(jump.w_below, widest_jammed);
  EXPECT_DOUBLE_EQ(jump.w_above, narrowest_free);
  // analyze reports the same bracket.
  ASSERT_EQ(shell(kExe + " analyze " + dir.string(), &out), 0) << out;
  std::ifstream in(dir / "report.md");
  const std::string report((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(report.find("jump of J_st/J̃ between w = 2.45 and 2.7"), std::string::npos) << report;
}
