// `perigran phase-line` (analysis/phase_line.h):
//   - on real runs at a small budget (the as-simulated reading on a short tube, L = 20 and N = 80,
//     three strain rates, precision 0.04): each value's result is the one find-wc gives when run
//     directly on that value (the searches are deterministic given their runs), and the line is the
//     weighted least-squares line computed here from those w_c; the joint collapse over the
//     searches gives each width's ⟨τ⟩ within a factor 2, and lies within a factor 2 of two
//     markers that owe nothing to τ (where J/J̃ crosses midway, where χ_J peaks);
//   - the same command resumes and reuses every run; another --vary, an unknown key, a value that
//     is not a number and a value the scene refuses exit 2, naming what is wrong;
//   - the line fit on constructed points against the closed-form weighted least squares, its
//     χ² p-value against the closed forms for 1 and 2 degrees of freedom, and a bracket-only value
//     the line misses.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "analysis/phase_line.h"
#include "analysis/sweep_plan.h"
#include "shell.h"

using namespace perigran::analysis;

namespace {

const std::string kExe = PERIGRAN_EXECUTABLE;
// The as-simulated reading: on the short tube two of its three strain rates below have an answer
// and one only a bracket (its fit is contradicted), so the test sees both kinds.
const std::string kScene =
    std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper_as_simulated.toml";
const perigran::analysis::testing::ScratchRoot scratch("phase-line-test");
using perigran::analysis::testing::shell;

// Weighted least squares y = w_0 + s x, weights 1/σ², in closed form; errors scaled by
// sqrt(χ²/(n − 2)) where that exceeds 1.
struct Line {
  double w_0, s, w_0_error, s_error, chi2;
};
Line least_squares(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& sigma) {
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = 1 / (sigma[i] * sigma[i]);
    S += w, Sx += w * x[i], Sy += w * y[i], Sxx += w * x[i] * x[i], Sxy += w * x[i] * y[i];
  }
  const double D = S * Sxx - Sx * Sx;
  Line l{(Sxx * Sy - Sx * Sxy) / D, (S * Sxy - Sx * Sy) / D, std::sqrt(Sxx / D), std::sqrt(S / D),
         0};
  for (std::size_t i = 0; i < x.size(); ++i)
    l.chi2 += std::pow((y[i] - l.w_0 - l.s * x[i]) / sigma[i], 2);
  const int dof = static_cast<int>(x.size()) - 2;
  if (dof > 0 && l.chi2 / dof > 1) {
    l.w_0_error *= std::sqrt(l.chi2 / dof);
    l.s_error *= std::sqrt(l.chi2 / dof);
  }
  return l;
}

PhaseLinePoint point(double value, double w_c, double error) {
  PhaseLinePoint p;
  p.value = value, p.has_w_c = true, p.w_c = w_c, p.w_c_error = error;
  return p;
}

TEST(PhaseLine, LineFitIsWeightedLeastSquares) {
  // The as-printed committed grid's w_c(ε̇), with one error doubled to make the weights unequal.
  std::vector<PhaseLinePoint> points = {point(0.0456, 2.9127, 0.0064),
                                        point(0.0913, 2.8254, 0.0026), point(0.183, 2.6282, 0.0045),
                                        point(0.274, 2.5031, 0.0011)};
  const PhaseLineFit f = fit_phase_line(points, "control.strain_rate");
  const Line l = least_squares({0.0456, 0.0913, 0.183, 0.274}, {2.9127, 2.8254, 2.6282, 2.5031},
                               {0.0064, 0.0026, 0.0045, 0.0011});
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.points, 4);
  EXPECT_EQ(f.dof, 2);
  EXPECT_NEAR(f.slope, l.s, 1e-9);
  EXPECT_NEAR(f.w_0, l.w_0, 1e-9);
  EXPECT_NEAR(f.chi2, l.chi2, 1e-6 * l.chi2);
  EXPECT_NEAR(f.slope_error, l.s_error, 1e-9);
  EXPECT_NEAR(f.w_0_error, l.w_0_error, 1e-9);
  EXPECT_NEAR(f.p_value, std::exp(-l.chi2 / 2), 1e-12); // 2 dof: P(χ² >= x) = e^(−x/2)
  EXPECT_FALSE(f.is_line) << f.verdict;                 // χ² ≈ 10² on 2 dof
  EXPECT_NE(f.verdict.find("not a line"), std::string::npos) << f.verdict;
  for (const auto& p : points)
    EXPECT_NEAR(p.pull, (p.w_c - l.w_0 - l.s * p.value) / p.w_c_error, 1e-9);
}

TEST(PhaseLine, ChiSquareSurvivalMatchesClosedForms) {
  for (double x : {0.01, 0.5, 1.0, 3.84, 10.0, 40.0}) {
    EXPECT_NEAR(chi2_survival(x, 1), std::erfc(std::sqrt(x / 2)), 1e-10) << x;
    EXPECT_NEAR(chi2_survival(x, 2), std::exp(-x / 2), 1e-10) << x;
    // 4 dof: e^(−x/2) (1 + x/2).
    EXPECT_NEAR(chi2_survival(x, 4), std::exp(-x / 2) * (1 + x / 2), 1e-10) << x;
  }
  EXPECT_DOUBLE_EQ(chi2_survival(5, 0), 1);
}

TEST(PhaseLine, ABracketTheLineMissesIsSaid) {
  std::vector<PhaseLinePoint> points = {point(0.1, 2.8, 0.01), point(0.2, 2.6, 0.01),
                                        point(0.3, 2.4, 0.01)};
  PhaseLinePoint open;
  open.value = 0.4; // the line gives 2.2; the runs bracket w_c in [1.9, 2.0]
  open.search.bracket.has_lower = open.search.bracket.has_upper = true;
  open.search.bracket.w_all_jammed = 1.9, open.search.bracket.w_none_jammed = 2.0;
  points.push_back(open);
  const PhaseLineFit f = fit_phase_line(points, "control.strain_rate");
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.points, 3);
  EXPECT_NEAR(f.slope, -2, 1e-9);
  EXPECT_FALSE(points[3].line_in_bracket);
  EXPECT_FALSE(f.is_line);
  EXPECT_NE(f.verdict.find("misses the runs' bracket at ε̇ = 0.4"), std::string::npos) << f.verdict;
}

TEST(PhaseLine, VaryIsParsedAndBadInputNamed) {
  PhaseLineOptions o;
  parse_vary("control.strain_rate=0.365,0.183", o);
  EXPECT_EQ(o.key, "control.strain_rate");
  ASSERT_EQ(o.values.size(), 2u);
  EXPECT_DOUBLE_EQ(o.values[1], 0.183);
  EXPECT_EQ(phase_line_value_dir(o.key, 0.0456), "control.strain_rate=0.0456");
  auto message = [&](const std::string& text) {
    try {
      parse_vary(text, o);
    } catch (const SweepError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("control.w=2,3").find("the key control.w is not one phase-line varies"),
            std::string::npos);
  EXPECT_NE(message("tube.length=20,abc").find("the value \"abc\" is not a number"),
            std::string::npos);
  EXPECT_NE(message("contact.eta=0.01,0.010").find("given twice"), std::string::npos);
  EXPECT_NE(message("control.density=0.3").find("expected at least two"), std::string::npos);
  EXPECT_NE(message("control.density").find("expected KEY=v1,v2"), std::string::npos);
}

TEST(PhaseLine, ShortTubeAgreesWithFindWcRunDirectly) {
  const std::vector<std::string> sets = {"tube.length=20", "output.timeseries_every=20"};
  PhaseLineOptions o;
  o.scene_path = kScene, o.overrides = sets, o.precision = 0.04, o.runs_per_width = 4, o.jobs = 2;
  o.executable = kExe, o.out_dir = scratch("line").string();
  o.key = "control.strain_rate", o.values = {0.365, 0.183, 0.0913};
  const PhaseLineResult r = run_phase_line(o);
  ASSERT_EQ(r.points.size(), 3u);
  std::vector<double> x, y, sigma;
  for (const auto& p : r.points) {
    FindWcOptions f;
    f.scene_path = kScene, f.overrides = sets;
    f.overrides.push_back("control.strain_rate=" + std::to_string(p.value));
    f.precision = 0.04, f.runs_per_width = 4, f.jobs = 2, f.executable = kExe;
    f.out_dir = scratch("direct-" + std::to_string(p.value)).string();
    const FindWcResult d = find_critical_width(f);
    EXPECT_EQ(p.has_w_c, d.answered) << p.value;
    EXPECT_EQ(p.search.w_c_source, d.w_c_source) << p.value;
    EXPECT_DOUBLE_EQ(p.search.w_c, d.w_c) << p.value;
    EXPECT_DOUBLE_EQ(p.search.w_c_error, d.w_c_error) << p.value;
    EXPECT_EQ(p.search.bracket.has_lower, d.bracket.has_lower) << p.value;
    EXPECT_EQ(p.search.bracket.has_upper, d.bracket.has_upper) << p.value;
    EXPECT_DOUBLE_EQ(p.search.bracket.w_all_jammed, d.bracket.w_all_jammed) << p.value;
    EXPECT_DOUBLE_EQ(p.search.bracket.w_none_jammed, d.bracket.w_none_jammed) << p.value;
    EXPECT_EQ(p.search.widths.size(), d.widths.size()) << p.value;
    EXPECT_EQ(p.search.runs_total, d.runs_total) << p.value;
    EXPECT_EQ(p.search.why_not, d.why_not) << p.value;
    if (d.answered) x.push_back(p.value), y.push_back(d.w_c), sigma.push_back(d.w_c_error);
  }
  // Only the values with an answer are points of the line (here 0.183 and 0.0913).
  ASSERT_GE(x.size(), 2u);
  ASSERT_TRUE(r.line.ok);
  EXPECT_EQ(r.line.points, static_cast<int>(x.size()));
  const Line l = least_squares(x, y, sigma);
  EXPECT_NEAR(r.line.slope, l.s, 1e-9);
  EXPECT_NEAR(r.line.w_0, l.w_0, 1e-9);
  EXPECT_NEAR(r.line.slope_error, l.s_error, 1e-9);
  EXPECT_NEAR(r.line.w_0_error, l.w_0_error, 1e-9);
  // The joint collapse over the searches' real runs (scaling_collapse.h), held against the runs
  // themselves: its points are the widths where every run had τ, counted here, every w_c lies
  // above them, and its curve gives each such width's ⟨τ⟩, averaged here from the runs, within
  // a factor 2.
  ASSERT_TRUE(r.has_collapses);
  const JointCollapse& c = r.collapses.joint_paper_nu;
  ASSERT_TRUE(c.ok) << c.note;
  int in_fit = 0;
  for (const auto& p : r.points) {
    const int i = c.index_of(p.value);
    for (const auto& w : p.search.widths) {
      if (!w.in_fit) continue;
      ++in_fit;
      ASSERT_GE(i, 0) << p.value;
      double sum = 0;
      int n = 0;
      for (const auto& run : w.summary.runs)
        if (run.transition.found) sum += run.transition.tau, ++n;
      ASSERT_GT(n, 0);
      const double predicted = collapse_tau(c, static_cast<std::size_t>(i), w.w);
      EXPECT_LT(std::abs(std::log10(predicted / (sum / n))), std::log10(2.0))
          << "ε̇ = " << p.value << ", w = " << w.w << ": ⟨τ⟩ = " << sum / n << ", the collapse "
          << predicted;
      EXPECT_GT(c.w_c[i], w.w) << p.value;
    }
  }
  EXPECT_EQ(c.points, in_fit);
  // And against markers that owe nothing to the two-line τ: the time each run's J/J̃ first crosses
  // midway between the unjammed level (J_st at the search's smallest width where no run jammed)
  // and its own jammed J_st, and the time χ_J(t) peaks (the ensemble's spread is largest while
  // its runs are jamming one by one). τ marks the start of the rise, so both come a little later;
  // on these runs they lie within 0.9 to 1.5 times the collapse's ⟨τ⟩.
  int marked = 0;
  for (const auto& p : r.points) {
    const int i = c.index_of(p.value);
    if (i < 0) continue;
    double unjammed = -1;
    for (const auto& w : p.search.widths)
      if (w.outcome.runs > 0 && w.outcome.jammed == 0 && unjammed < 0)
        unjammed = w.summary.J_st_mean;
    ASSERT_GT(unjammed, 0) << "ε̇ = " << p.value << ": no width where no run jammed";
    for (const auto& w : p.search.widths) {
      if (!w.in_fit) continue;
      ++marked;
      const EnsembleSummary& e = w.summary;
      double sum = 0;
      int n = 0;
      for (std::size_t k = 0; k < e.runs.size(); ++k) {
        const double mid = 0.5 * (unjammed + e.runs[k].J_st);
        for (std::size_t j = 0; j < e.t.size(); ++j)
          if (e.J_runs[k][j] >= mid) {
            sum += e.t[j], ++n;
            break;
          }
      }
      const double predicted = collapse_tau(c, static_cast<std::size_t>(i), w.w);
      ASSERT_EQ(n, static_cast<int>(e.runs.size())) << "ε̇ = " << p.value << ", w = " << w.w;
      const std::string at = "ε̇ = " + std::to_string(p.value) + ", w = " + std::to_string(w.w) +
                             ": the collapse's ⟨τ⟩ = " + std::to_string(predicted);
      EXPECT_GT(sum / n, 0.5 * predicted) << at << ", midway at " << sum / n;
      EXPECT_LT(sum / n, 2.0 * predicted) << at << ", midway at " << sum / n;
      EXPECT_GT(e.t_chi_J_max, 0.5 * predicted) << at << ", χ_J peaks at " << e.t_chi_J_max;
      EXPECT_LT(e.t_chi_J_max, 2.0 * predicted) << at << ", χ_J peaks at " << e.t_chi_J_max;
    }
  }
  EXPECT_EQ(marked, in_fit);
  // The command on the same folder resumes: every run reused, the same summary.
  const std::string common = kScene + " --set tube.length=20 --set output.timeseries_every=20 " +
                             "--precision 0.04 --runs-per-width 4 --jobs 2 --out " + o.out_dir;
  std::string again;
  const int status = shell(
      kExe + " phase-line " + common + " --vary control.strain_rate=0.365,0.183,0.0913", &again);
  bool all = true;
  for (const auto& p : r.points)
    all = all && p.has_w_c;
  EXPECT_EQ(status, all ? 0 : 1) << again;
  EXPECT_NE(again.find("(0 run now"), std::string::npos) << again;
  EXPECT_NE(again.find("control.strain_rate = 0.0913: "), std::string::npos) << again;
  // Another value list into the same folder is refused, naming the setting and both values.
  std::string refused;
  EXPECT_EQ(
      shell(kExe + " phase-line " + common + " --vary control.strain_rate=0.183,0.274", &refused),
      2);
  EXPECT_NE(refused.find("--vary = control.strain_rate=0.365,0.183,0.0913, this command asks "
                         "control.strain_rate=0.183,0.274"),
            std::string::npos)
      << refused;
  // Bad input: exit 2, naming it, and nothing run.
  const auto fresh = scratch("bad").string();
  const std::string base = kExe + " phase-line " + kScene + " --out " + fresh;
  std::string bad;
  EXPECT_EQ(shell(base + " --vary control.w=2,3", &bad), 2);
  EXPECT_NE(bad.find("the key control.w is not one phase-line varies"), std::string::npos) << bad;
  EXPECT_EQ(shell(base + " --vary control.strain_rate=0.183,-1", &bad), 2);
  EXPECT_NE(bad.find("--vary control.strain_rate=-1: "), std::string::npos) << bad;
  EXPECT_EQ(
      shell(base + " --vary control.strain_rate=0.183,0.0913 --set control.strain_rate=0.1", &bad),
      2);
  EXPECT_NE(bad.find("sets the key --vary varies"), std::string::npos) << bad;
}

} // namespace
