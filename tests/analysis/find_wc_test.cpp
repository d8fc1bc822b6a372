// w_c checked against the runs (critical_width.h, report.cpp) and `perigran find-wc` on real runs.
//   - the contradiction of issue 33's item 4, constructed: ⟨τ⟩ = 145, 222, 384, 636 at
//     w = 2.1 … 2.225 and none of 8 runs jammed by t = 10,960 at 2.25, where the fit predicts
//     ⟨τ⟩ ≈ 1,600: flagged, with the runs' bracket [2.225, 2.25] beside the fit; the same runs at
//     a horizon shorter than 3 × the prediction are not flagged;
//   - `perigran analyze`'s path (analyze_results) on those ensembles: the summary flags the fit;
//   - find-wc on a short tube (L = 20, N = 80) at a small budget, against a bracket computed
//     here from ensembles run directly: every run jams below it, none above.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "analysis/critical_width.h"
#include "analysis/ensemble.h"
#include "analysis/report.h"
#include "shell.h"

using namespace perigran::analysis;

namespace {

const std::string kExe = PERIGRAN_EXECUTABLE;
const std::string kScene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
const perigran::analysis::testing::ScratchRoot scratch("find-wc-test");
using perigran::analysis::testing::shell;

// The item-4 fit: α = 1 through ⟨τ⟩(2.225) = 636 with w_c = 2.2664.
constexpr double kWc = 2.2664, kAmplitude = 636 * (kWc - 2.225);
double item4_tau(double w) {
  return kAmplitude / (kWc - w);
}

std::vector<WidthRuns> item4_widths(double horizon) {
  return {{2.15, 8, 8, 10960}, {2.2, 8, 8, 10960}, {2.225, 8, 8, 10960}, {2.25, 8, 0, horizon}};
}

TEST(FitCheck, FlagsARunThatOutlivesTheFitByFar) {
  EXPECT_NEAR(item4_tau(2.25), 1600, 20); // the issue's "≈ 1,600"
  const auto widths = item4_widths(10960);
  const auto flags = check_fit_against_runs(kWc, 0.0017, item4_tau, widths);
  ASSERT_EQ(flags.size(), 1u);
  EXPECT_TRUE(flags[0].below);
  EXPECT_DOUBLE_EQ(flags[0].w, 2.25);
  EXPECT_NE(flags[0].text.find("0 of 8 runs jammed by t = 10960"), std::string::npos)
      << flags[0].text;
  const RunBracket b = bracket_from_runs(widths);
  ASSERT_TRUE(b.has_lower && b.has_upper);
  EXPECT_DOUBLE_EQ(b.w_all_jammed, 2.225);
  EXPECT_DOUBLE_EQ(b.w_none_jammed, 2.25);
  EXPECT_NE(transition_finding(flags, b).find("a jump"), std::string::npos);
}

TEST(FitCheck, AShortHorizonIsNoContradiction) {
  // 0 of 8 by t = 3000 < 3 × 1600: the runs may jam later, as the fit says.
  EXPECT_TRUE(check_fit_against_runs(kWc, 0.0017, item4_tau, item4_widths(3000)).empty());
}

TEST(FitCheck, FlagsJamsAboveTheFittedWc) {
  std::vector<WidthRuns> widths = item4_widths(3000);
  widths.push_back({2.3, 8, 5, 10960}); // 5 of 8 jam above w_c + 2 errors
  const auto flags = check_fit_against_runs(kWc, 0.0017, item4_tau, widths);
  ASSERT_EQ(flags.size(), 1u);
  EXPECT_FALSE(flags[0].below);
  EXPECT_DOUBLE_EQ(flags[0].w, 2.3);
}

// One width's ensemble as sweep.h5 holds it: every run's τ (NaN: no transition by t_max).
EnsembleSummary ensemble(double w, const std::vector<double>& taus, double t_max) {
  EnsembleSummary e;
  e.parameters.w = w, e.parameters.strain_rate = 0.183, e.parameters.density = 0.296;
  e.parameters.initial = "rest", e.parameters.a = 1.5, e.parameters.period = 1 / 0.183;
  e.t = {0, t_max};
  e.J_mean = {0, 0.9};
  std::vector<double> found;
  for (double tau : taus) {
    RunSummary r;
    if (std::isfinite(tau)) {
      r.transition.found = true, r.transition.status = TransitionStatus::found;
      r.transition.tau = tau, r.t_stop = tau + 150, r.J_st = 0.88;
      found.push_back(tau);
    } else {
      r.transition.status = TransitionStatus::none, r.transition.tau = NAN, r.J_st = 0.56;
    }
    e.runs.push_back(r);
  }
  e.tau = tau_statistics(taus);
  e.J_st_mean = found.empty() ? 0.56 : 0.88;
  return e;
}

std::vector<double> spread_about(double mean) {
  std::vector<double> v;
  for (int k = 0; k < 8; ++k)
    v.push_back(mean * (0.85 + 0.3 * k / 7.0));
  return v;
}

TEST(FitCheck, AnalyzeFlagsTheItem4Sweep) {
  SweepResults r;
  for (auto [w, tau] :
       std::vector<std::pair<double, double>>{{2.1, 145}, {2.15, 222}, {2.2, 384}, {2.225, 636}})
    r.points.push_back(ensemble(w, spread_about(tau), 10960));
  r.points.push_back(ensemble(2.25, std::vector<double>(8, NAN), 10960));
  const Analysis a = analyze_results(r);
  std::string summary;
  for (const auto& line : a.summary_lines)
    summary += line + "\n";
  EXPECT_NE(summary.find("CONTRADICTED by the runs"), std::string::npos) << summary;
  EXPECT_NE(summary.find("flag: "), std::string::npos) << summary;
  EXPECT_NE(summary.find("w = 2.25: 0 of 8 runs jammed by t = 10960"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("w_c (the runs' own bracket): between w = 2.225 (every run jammed) and "
                         "2.25 (no run jammed by t = 10960)"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("transition: a jump"), std::string::npos) << summary;
}

double number_after(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return NAN;
  return std::stod(m[1]);
}

// How many runs of an ensemble jammed by its horizon (a jammed stop), read from ensemble.h5.
int jammed_runs(const std::string& dir, int& runs) {
  const EnsembleSummary e = read_ensemble_file(dir + "/ensemble.h5");
  runs = static_cast<int>(e.runs.size());
  int n = 0;
  for (const auto& r : e.runs)
    n += std::isfinite(r.t_stop);
  return n;
}

TEST(FindWc, ShortTubeAgreesWithEnsemblesRunDirectly) {
  const std::string common = " --set tube.length=20 --set output.timeseries_every=20";
  const auto out = scratch("short");
  std::string log;
  const int status =
      shell(kExe + " find-wc " + kScene + common +
                " --precision 0.02 --runs-per-width 4 --jobs 2 --out " + out.string(),
            &log);
  ASSERT_TRUE(status == 0 || status == 1) << log;
  const double w_c = number_after(log, R"(w_c \(tau divergence\) = ([0-9.]+) ±)");
  const double error = number_after(log, R"(w_c \(tau divergence\) = [0-9.]+ ± ([0-9.]+))");
  const double lower = number_after(log, R"(own bracket\): between w = ([0-9.]+))");
  const double upper = number_after(log, R"(\(every run jammed\) and ([0-9.]+))");
  ASSERT_TRUE(std::isfinite(w_c) && std::isfinite(lower) && std::isfinite(upper)) << log;
  EXPECT_LT(lower, upper);
  // The bracket, independently, at find-wc's longest horizon (1600 wave periods, t = 8743): 4 runs
  // 0.05 below find-wc's lower end all jam; 4 runs 0.05 above its upper end, none.
  const long steps = std::lround(std::ceil(1600 / 0.183 / 5.48e-2));
  int runs = 0;
  const auto below = scratch("below"), above = scratch("above");
  ASSERT_EQ(shell(kExe + " ensemble " + kScene + common +
                  " --runs 4 --jobs 2 --set control.w=" + std::to_string(lower - 0.05) +
                  " --set run.stop_when=jammed --set run.steps=" + std::to_string(steps) +
                  " --out " + below.string()),
            0);
  EXPECT_EQ(jammed_runs(below.string(), runs), runs);
  ASSERT_EQ(shell(kExe + " ensemble " + kScene + common +
                  " --runs 4 --jobs 2 --set control.w=" + std::to_string(upper + 0.05) +
                  " --set run.stop_when=jammed --set run.steps=" + std::to_string(steps) +
                  " --out " + above.string()),
            0);
  EXPECT_EQ(jammed_runs(above.string(), runs), 0);
  // The fitted w_c lies within that independent bracket (its errors allowed).
  EXPECT_GT(w_c + 2 * error, lower - 0.05) << log;
  EXPECT_LT(w_c - 2 * error, upper + 0.05) << log;
  // Resuming the same search reuses every run; another precision is refused, naming it.
  std::string again;
  shell(kExe + " find-wc " + kScene + common +
            " --precision 0.02 --runs-per-width 4 --jobs 2 --out " + out.string(),
        &again);
  EXPECT_NE(again.find("(0 run now"), std::string::npos) << again;
  std::string refused;
  EXPECT_EQ(shell(kExe + " find-wc " + kScene + common + " --precision 0.01 --out " + out.string(),
                  &refused),
            2);
  EXPECT_NE(refused.find("precision = 0.02, this command asks 0.01"), std::string::npos) << refused;
}

} // namespace
