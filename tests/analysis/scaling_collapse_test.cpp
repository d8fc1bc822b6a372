// The joint scaling collapse (analysis/scaling_collapse.h) on data drawn from the paper's scaling
// forms with known w_c(ε̇), ν, ζ, α, β, ξ, γ: the fit must give them back within its own errors.
#include "analysis/scaling_collapse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace perigran::analysis {
namespace {

// The paper's four strain rates of Fig. 3, with critical widths near the as-simulated reading's.
const double kRates[] = {0.365, 0.183, 0.0913, 0.0456};
const double kWc[] = {1.67, 2.25, 2.68, 2.80};
const double kXs[] = {0.1, 0.25, 0.5, 1, 2, 4, 6};

// A normal deviate from the engine's bits alone (Box–Muller), so that the data are the same with
// any standard library.
struct Normal {
  std::mt19937_64 rng;
  explicit Normal(unsigned long long seed) : rng(seed) {}
  double uniform() { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; }
  double operator()() {
    return std::sqrt(-2 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
  }
};

struct Truth {
  double nu = 1.5, zeta = 3.5, alpha = 1, decay = 0.5, amplitude = 2;
  double xi = 1, gamma = 1.5, chi_decay = 0.3, chi_amplitude = 0.01;
};

// τ of every run: mean ε̇^−ζ A x^−α e^(−b x), spread ±1/4 of it (so χ_τ = ⟨τ⟩²/16: β = 2α).
// χ_J^max = C ε̇^ξ x^−γ e^(−b' x), within 2 %.
std::vector<CollapseRate> synthetic(const Truth& t, int runs, unsigned long long seed) {
  Normal normal(seed);
  std::vector<CollapseRate> rates;
  for (int r = 0; r < 4; ++r) {
    CollapseRate rate;
    rate.strain_rate = kRates[r];
    for (double x : kXs) {
      CollapseWidth w;
      w.w = kWc[r] - x * std::pow(kRates[r], t.nu);
      const double mean = std::pow(kRates[r], -t.zeta) * t.amplitude * std::pow(x, -t.alpha) *
                          std::exp(-t.decay * x);
      for (int i = 0; i < runs; ++i)
        w.times.push_back(mean * std::max(0.05, 1 + 0.25 * normal()));
      w.chi_J_max = t.chi_amplitude * std::pow(kRates[r], t.xi) * std::pow(x, -t.gamma) *
                    std::exp(-t.chi_decay * x) * (1 + 0.02 * normal());
      rate.widths.push_back(w);
    }
    rates.push_back(rate);
  }
  return rates;
}

void expect_near_within_errors(double value, double error, double truth, double slack,
                               const char* what) {
  EXPECT_GT(error, 0) << what;
  EXPECT_LE(std::abs(value - truth), 3 * error + slack)
      << what << " = " << value << " ± " << error << ", truth " << truth;
}

TEST(ScalingCollapse, RecoversCriticalWidthsAndExponentsWithNuFree) {
  const Truth t;
  const JointCollapse c = fit_joint_collapse(synthetic(t, 32, 7));
  ASSERT_TRUE(c.ok) << c.note;
  ASSERT_EQ(c.strain_rate.size(), 4u);
  EXPECT_TRUE(c.left_out.empty());
  EXPECT_EQ(c.points, 28);
  EXPECT_EQ(c.dof, 28 - 4 - 5);
  EXPECT_GT(c.bootstrap, 90);
  for (int r = 0; r < 4; ++r) {
    EXPECT_FALSE(c.w_c_at_bound[r]);
    expect_near_within_errors(c.w_c[r], c.w_c_error[r], kWc[r], 1e-4, "w_c");
    EXPECT_LT(c.w_c_error[r], 0.02) << "ε̇ = " << kRates[r];
  }
  EXPECT_FALSE(c.nu_fixed);
  EXPECT_TRUE(c.x_ranges_overlap) << c.x_groups;
  EXPECT_TRUE(c.determined()) << c.note;
  expect_near_within_errors(c.nu, c.nu_error, t.nu, 0.02, "ν");
  expect_near_within_errors(c.f.prefactor, c.f.prefactor_error, t.zeta, 0.05, "ζ");
  expect_near_within_errors(c.f.power, c.f.power_error, t.alpha, 0.03, "α");
  expect_near_within_errors(c.f.decay, c.f.decay * 0.2, t.decay, 0.1, "decay of f");
  // The fit is good: χ²/dof near 1 for σ's taken from the runs' own spread.
  EXPECT_LT(c.chi2 / c.dof, 3.0);
  ASSERT_TRUE(c.g.ok) << c.g.note;
  EXPECT_DOUBLE_EQ(c.g.prefactor, 2 * c.f.prefactor); // χ_τ's 2ζ is τ's, not its own
  expect_near_within_errors(c.g.power, c.g.power_error, 2 * t.alpha, 0.05, "β");
  ASSERT_TRUE(c.h.ok) << c.h.note;
  expect_near_within_errors(c.h.prefactor, c.h.prefactor_error, t.xi, 0.05, "ξ");
  expect_near_within_errors(c.h.power, c.h.power_error, t.gamma, 0.05, "γ");
  EXPECT_LT(c.x_min, 0.11);
  EXPECT_GT(c.x_max, 5.9);
}

TEST(ScalingCollapse, HoldsNuWhereAsked) {
  const Truth t;
  CollapseOptions o;
  o.fixed_nu = 1.5;
  const JointCollapse c = fit_joint_collapse(synthetic(t, 32, 11), o);
  ASSERT_TRUE(c.ok) << c.note;
  EXPECT_TRUE(c.nu_fixed);
  EXPECT_EQ(c.nu, 1.5);
  EXPECT_EQ(c.nu_error, 0);
  EXPECT_EQ(c.dof, 28 - 4 - 4);
  for (int r = 0; r < 4; ++r)
    expect_near_within_errors(c.w_c[r], c.w_c_error[r], kWc[r], 1e-4, "w_c");
  expect_near_within_errors(c.f.prefactor, c.f.prefactor_error, t.zeta, 0.02, "ζ");
}

// Without the decay, f is a pure power law and the collapse depends on ν and ζ only through
// αν − ζ (scaling_collapse.h): the fit must not claim a ν it cannot know.
TEST(ScalingCollapse, PurePowerLawLeavesNuOpen) {
  Truth t;
  t.decay = 0;
  const JointCollapse with_decay = fit_joint_collapse(synthetic(Truth{}, 32, 7));
  const JointCollapse c = fit_joint_collapse(synthetic(t, 32, 7));
  ASSERT_TRUE(c.ok && with_decay.ok);
  EXPECT_TRUE(c.nu_at_bound || c.nu_error > 5 * with_decay.nu_error)
      << "ν = " << c.nu << " ± " << c.nu_error << " against " << with_decay.nu_error;
  // What the data do fix: α and αν − ζ, and the w_c's.
  const double combination = c.f.power * c.nu - c.f.prefactor;
  EXPECT_NEAR(combination, t.alpha * t.nu - t.zeta, 0.1);
  for (int r = 0; r < 4; ++r)
    EXPECT_NEAR(c.w_c[r], kWc[r], 3 * c.w_c_error[r] + 2e-3);
}

// Each strain rate on its own stretch of x: one curve joins the pieces, but nothing is collapsed
// onto anything, and the fit must say so.
TEST(ScalingCollapse, DisjointRangesOfXAreNotACollapse) {
  const Truth t;
  Normal normal(5);
  std::vector<CollapseRate> rates;
  for (int r = 0; r < 4; ++r) { // x in [0.1, 0.2], [0.5, 1], [2.5, 5], [12.5, 25]
    CollapseRate rate;
    rate.strain_rate = kRates[r];
    for (double x0 : {0.1, 0.15, 0.2}) {
      const double x = x0 * std::pow(5.0, r);
      CollapseWidth w;
      w.w = kWc[r] - x * std::pow(kRates[r], t.nu);
      const double mean = std::pow(kRates[r], -t.zeta) * t.amplitude / x * std::exp(-t.decay * x);
      for (int i = 0; i < 16; ++i)
        w.times.push_back(mean * std::max(0.05, 1 + 0.25 * normal()));
      rate.widths.push_back(w);
    }
    rates.push_back(rate);
  }
  CollapseOptions o;
  o.fixed_nu = 1.5;
  o.bootstrap = 10;
  const JointCollapse c = fit_joint_collapse(rates, o);
  ASSERT_TRUE(c.ok) << c.note;
  EXPECT_FALSE(c.x_ranges_overlap);
  EXPECT_EQ(c.x_groups, "0.365 | 0.183 | 0.0913 | 0.0456");
  EXPECT_NE(c.note.find("fall apart into groups"), std::string::npos) << c.note;
}

TEST(ScalingCollapse, StrainRatesWithoutTimesAreLeftOutAndNamed) {
  std::vector<CollapseRate> rates = synthetic(Truth{}, 8, 3);
  for (auto& w : rates[3].widths)
    w.times.clear(); // ε̇ = 0.0456: no width where every run had a transition
  CollapseOptions o;
  o.bootstrap = 10;
  const JointCollapse c = fit_joint_collapse(rates, o);
  ASSERT_TRUE(c.ok) << c.note;
  ASSERT_EQ(c.left_out.size(), 1u);
  EXPECT_EQ(c.left_out[0], 0.0456);
  EXPECT_EQ(c.index_of(0.0456), -1);
  EXPECT_EQ(c.index_of(0.183), 1);
}

TEST(ScalingCollapse, RefusesTooFewPointsAndSaysWhy) {
  std::vector<CollapseRate> rates = synthetic(Truth{}, 8, 3);
  rates.resize(1);
  const JointCollapse c = fit_joint_collapse(rates);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.note.find("2 strain rates"), std::string::npos) << c.note;
}

} // namespace
} // namespace perigran::analysis
