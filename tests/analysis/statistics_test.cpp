// τ extraction, ensemble moments and the w_c / α estimates on synthetic data with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/critical_width.h"
#include "analysis/flux_statistics.h"
#include "analysis/run_pool.h"

using namespace perigran::analysis;

namespace {
constexpr double kPeriod = 10.0 / 1.83; // T = λ/c of the paper's scene at ε̇ = 0.183

// The transition of a sampled J/J̃(t) with the default options at the paper's period.
Transition transition_of(const std::vector<double>& t, const std::vector<double>& y) {
  TransitionOptions o;
  o.period = kPeriod;
  return find_transition(t, y, o);
}

// A run started from rest: J/J̃ spins up as (1 − e^(−t/t_spin)) toward the unjammed plateau
// 0.1 + 0.0005 t (a real run needs ~20 periods for this), rises from t_kink at `slope` up to
// `top`, then stays flat; sampled at dt. The gentle and steep lines cross exactly at the kink.
struct PiecewiseFlux {
  double t_kink, slope, top = 1.0, t_spin = 8.0;
  double operator()(double t) const {
    const double spin = 1.0 - std::exp(-t / t_spin);
    const double before = (0.1 + 0.0005 * t) * spin;
    if (t < t_kink) return before;
    const double at_kink = 0.1 + 0.0005 * t_kink;
    return std::min(top, at_kink + slope * (t - t_kink));
  }
};

void sample(const std::function<double(double)>& f, double dt, double t_end, double noise,
            unsigned seed, std::vector<double>& t, std::vector<double>& y) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  for (double s = 0; s <= t_end; s += dt)
    t.push_back(s), y.push_back(f(s) + gauss(rng));
}
} // namespace

TEST(TransitionTime, RecoversTheKinkOfANoisyPiecewiseLinearRise) {
  // The gentle and steep lines of this curve cross exactly at the kink.
  for (const double kink : {60.0, 150.0, 300.0}) {
    std::vector<double> t, y;
    PiecewiseFlux f{kink, 0.9 / 40};
    f.t_spin = 4.0; // a spin-up of ~12, well ahead of every kink (real runs: ~100 before τ ≳ 300)
    sample(f, 0.548, 600.0, 0.03, 7, t, y);
    TransitionOptions o;
    o.period = kPeriod;
    const Transition tr = find_transition(t, y, o);
    ASSERT_TRUE(tr.found) << tr.reason;
    EXPECT_NEAR(tr.tau, kink, 2.0) << "kink at " << kink;
    EXPECT_NEAR(tr.steep.slope, 0.9 / 40, 0.002);
    EXPECT_NEAR(tr.gentle.slope, 0.0005, 0.0004);
    EXPECT_LE(tr.gentle.t_end,
              tr.steep.t_begin); // fitted jointly: they meet at τ, and do not overlap
  }
}

TEST(TransitionTime, TheStartUpFromRestIsNeitherLine) {
  // A slow spin-up (t_spin = 25, so the start-up lasts ~75) ahead of a kink at 250: the old
  // choice of "the level over [T, 3T]" put the gentle line on the ramp and τ far too early.
  std::vector<double> t, y;
  PiecewiseFlux f{250.0, 0.9 / 60};
  f.t_spin = 25.0;
  sample(f, 0.548, 800.0, 0.03, 13, t, y);
  const Transition tr = transition_of(t, y);
  ASSERT_TRUE(tr.found) << tr.reason;
  EXPECT_NEAR(tr.tau, 250.0, 4.0);
  EXPECT_GT(tr.t_startup_end, 25.0); // past the steep part of the spin-up (63 % at t = t_spin)
  EXPECT_GE(tr.gentle.t_begin, tr.t_startup_end);
  EXPECT_NEAR(tr.gentle.slope, 0.0005, 0.0004);
  EXPECT_NEAR(tr.steep.slope, 0.9 / 60, 0.002);
  EXPECT_NEAR(tr.y_before, 0.1 + 0.0005 * 0.5 * (tr.t_startup_end + tr.t_plateau_end), 0.03);
}

TEST(TransitionTime, AJamDuringTheStartUpIsFlaggedNotTimed) {
  // The flux runs straight from rest into the jammed level: no plateau, so no τ, but a bound.
  auto f = [](double s) { return std::min(1.0, 0.009 * s); };
  std::vector<double> t, y;
  sample(f, 0.548, 500.0, 0.03, 17, t, y);
  const Transition tr = transition_of(t, y);
  EXPECT_FALSE(tr.found);
  EXPECT_EQ(tr.status, TransitionStatus::startup) << tr.reason;
  EXPECT_TRUE(std::isnan(tr.tau));
  EXPECT_GT(tr.tau_bound, 0.5 / 0.009); // t80, measured from the ramp's own median level:
  EXPECT_LT(tr.tau_bound, 1.0 / 0.009); // on the way to the jammed level, before it is reached
  EXPECT_NE(tr.reason.find("start-up"), std::string::npos) << tr.reason;
}

TEST(TransitionTime, NoJumpMeansNoTransitionAndNaN) {
  std::vector<double> t, y;
  sample([](double s) { return 0.12 + 0.0002 * s; }, 0.548, 400.0, 0.03, 3, t, y);
  const Transition tr = transition_of(t, y);
  EXPECT_FALSE(tr.found);
  EXPECT_TRUE(std::isnan(tr.tau));
  EXPECT_EQ(tr.status, TransitionStatus::none);
  EXPECT_NE(tr.reason.find("no jump"), std::string::npos) << tr.reason;
}

TEST(TransitionTime, ARiseThatEndsInTheLastQuarterIsNotCounted) {
  std::vector<double> t, y;
  sample(PiecewiseFlux{330.0, 0.9 / 40}, 0.548, 400.0, 0.02, 5, t, y); // settles at t = 370 of 400
  const Transition tr = transition_of(t, y);
  EXPECT_FALSE(tr.found);
  EXPECT_NE(tr.reason.find("settled"), std::string::npos) << tr.reason;
}

TEST(TransitionTime, FindsTheDropOfAComovingStart) {
  // Jammed start J/J̃ = 1 decaying slowly, then dropping to 0.15 from t = 120 at −0.85/30.
  auto f = [](double s) {
    return s < 120 ? 1.0 - 0.0004 * s : std::max(0.15, 1.0 - 0.0004 * 120 - 0.85 / 30 * (s - 120));
  };
  std::vector<double> t, y;
  sample(f, 0.548, 500.0, 0.03, 11, t, y);
  const Transition tr = transition_of(t, y);
  ASSERT_TRUE(tr.found) << tr.reason;
  EXPECT_NEAR(tr.tau, 120.0, 2.0);
}

TEST(StationaryFlux, IsTheMeanOverTheLastQuarter) {
  std::vector<double> t, y;
  for (int i = 0; i <= 400; ++i)
    t.push_back(i), y.push_back(i < 300 ? 0.0 : 2.0);
  EXPECT_DOUBLE_EQ(stationary_mean(t, y), 2.0);
}

TEST(SecondMoment, TwoRunsAtZeroAndOneGiveAQuarter) {
  const std::vector<double> t = {0, 1, 2};
  const EnsembleMoments m = ensemble_moments(t, {{0, 0, 0}, {0, 1, 0}}, 1);
  EXPECT_DOUBLE_EQ(m.J_mean[1], 0.5);
  EXPECT_DOUBLE_EQ(m.chi_J[1], 0.25); // (⟨J²⟩ − ⟨J⟩²) = 0.5 − 0.25
  EXPECT_DOUBLE_EQ(m.chi_J[0], 0.0);
  EXPECT_DOUBLE_EQ(m.chi_J_max, 0.25);
  EXPECT_DOUBLE_EQ(m.t_chi_J_max, 1.0);
}

TEST(SecondMoment, MatchesTheKnownVarianceOfASyntheticEnsemble) {
  // y_k(t) = μ(t) + σ(t) ξ_k with ξ ~ N(0, 1): χ_J(t) = σ(t)² up to sampling error
  // (relative standard error sqrt(2/M)); σ(t) peaks at t = 80 with σ² = 0.04.
  const int M = 2000;
  std::vector<double> t;
  for (int i = 0; i <= 200; ++i)
    t.push_back(i);
  auto sigma = [](double s) { return 0.2 * std::exp(-0.5 * std::pow((s - 80) / 15, 2)) + 0.01; };
  std::mt19937_64 rng(42);
  std::normal_distribution<double> gauss;
  std::vector<std::vector<double>> runs(M, std::vector<double>(t.size()));
  for (auto& run : runs)
    for (std::size_t i = 0; i < t.size(); ++i)
      run[i] = 0.5 + 0.002 * t[i] + sigma(t[i]) * gauss(rng);
  const EnsembleMoments m = ensemble_moments(t, runs, 5);
  for (std::size_t i = 0; i < t.size(); i += 10) {
    const double expected = sigma(t[i]) * sigma(t[i]);
    EXPECT_NEAR(m.chi_J[i], expected, 4 * std::sqrt(2.0 / M) * expected) << "t = " << t[i];
    EXPECT_NEAR(m.J_mean[i], 0.5 + 0.002 * t[i], 4 * sigma(t[i]) / std::sqrt(M));
  }
  EXPECT_NEAR(m.t_chi_J_max, 80.0, 3.0);
  EXPECT_NEAR(m.chi_J_max, std::pow(0.21, 2), 0.1 * std::pow(0.21, 2));
}

TEST(TauStatistics, MeanAndFluctuationSkipRunsWithoutTransition) {
  const TauStatistics s = tau_statistics({10.0, std::nan(""), 20.0, 30.0});
  EXPECT_EQ(s.transitions, 3);
  EXPECT_DOUBLE_EQ(s.tau_mean, 20.0);
  EXPECT_NEAR(s.chi_tau, 200.0 / 3.0, 1e-12); // ⟨τ²⟩ − ⟨τ⟩² = (100 + 400 + 900)/3 − 400
  EXPECT_TRUE(std::isnan(tau_statistics({std::nan("")}).tau_mean));
}

TEST(CriticalWidth, JumpIsBracketedByTheNeighbouringWidths) {
  const JumpEstimate e = jump_critical_width({2.4, 2.0, 2.2, 2.3}, {0.12, 0.98, 0.97, 0.95});
  ASSERT_TRUE(e.found);
  EXPECT_DOUBLE_EQ(e.w_below, 2.3);
  EXPECT_DOUBLE_EQ(e.w_above, 2.4);
  EXPECT_NEAR(e.w_c(), 2.35, 1e-12);
  EXPECT_NEAR(e.uncertainty(), 0.05, 1e-12);
  EXPECT_FALSE(jump_critical_width({2.0, 2.2}, {0.98, 0.9}).found);
  // A fall within the unjammed branch is no transition, however steep.
  EXPECT_FALSE(jump_critical_width({2.2, 2.6}, {0.50, 0.10}).found);
  // ... and a steeper unjammed fall beside the transition does not hide it.
  const JumpEstimate beside = jump_critical_width({2.0, 2.4, 2.8}, {0.98, 0.60, 0.10});
  ASSERT_TRUE(beside.found);
  EXPECT_DOUBLE_EQ(beside.w_below, 2.0);
  EXPECT_DOUBLE_EQ(beside.w_above, 2.4);
}

TEST(CriticalWidth, PowerLawFitRecoversAlphaAndWc) {
  // τ = 5 (2.3 − w)^(−1) with 3 % noise and 3 % error bars.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> gauss(0.0, 0.03);
  std::vector<double> w, tau, error;
  for (double wi : {1.8, 1.9, 2.0, 2.1, 2.15, 2.2, 2.25}) {
    const double exact = 5.0 / (2.3 - wi);
    w.push_back(wi), tau.push_back(exact * (1 + gauss(rng))), error.push_back(0.03 * exact);
  }
  const PowerLawFit fit = fit_tau_power_law(w, tau, error);
  ASSERT_TRUE(fit.ok) << fit.note;
  EXPECT_NEAR(fit.alpha, 1.0, 0.15);
  EXPECT_NEAR(fit.w_c, 2.3, 0.03);
  EXPECT_GT(fit.alpha_error, 0.0);
  EXPECT_LT(fit.alpha_error, 0.3);
  EXPECT_FALSE(fit.w_c_at_bound);
  EXPECT_FALSE(
      fit_tau_power_law({2.0, 2.1, 2.2}, {10, 20, 50}, {1, 2, 5}).ok); // three widths: too few
}

TEST(StokesFlow, ThreePhiOverTwoPlusPhiSquared) {
  EXPECT_NEAR(stokes_flux(2.0, 1.5), 3 * (1.0 / 3) / (2 + 1.0 / 9), 1e-12); // φ = 1 − 2/3
  EXPECT_NEAR(stokes_flux(3.0, 1.5), 0.0, 1e-12);
}

TEST(CriticalWidth, TauDivergenceRecoversWcWithBootstrapErrorsThatCoverIt) {
  // 16 runs per width, τ exponentially distributed about 40/(2.6 − w) (α = 1): the free fit and
  // the α = 1 fit both find w_c = 2.6 within their bootstrap errors, which are neither 0 nor huge.
  std::mt19937_64 rng(21);
  std::vector<double> w;
  std::vector<std::vector<double>> taus;
  for (double wi : {2.3, 2.35, 2.4, 2.45, 2.5, 2.55}) {
    const double mean = 40.0 / (2.6 - wi);
    std::gamma_distribution<double> spread(16.0, mean / 16.0); // 25 % scatter per run
    std::vector<double> runs;
    for (int k = 0; k < 16; ++k)
      runs.push_back(spread(rng));
    w.push_back(wi), taus.push_back(runs);
  }
  const DivergenceFit fit = fit_tau_divergence(w, taus);
  ASSERT_TRUE(fit.ok) << fit.note;
  ASSERT_TRUE(fit.ok_alpha1);
  EXPECT_GT(fit.w_c_error, 0.002);
  EXPECT_LT(fit.w_c_error, 0.1);
  EXPECT_NEAR(fit.w_c, 2.6, 3 * fit.w_c_error + 0.01);
  EXPECT_NEAR(fit.alpha, 1.0, 3 * fit.alpha_error + 0.05);
  EXPECT_GT(fit.w_c_alpha1_error, 0.0);
  EXPECT_NEAR(fit.w_c_alpha1, 2.6, 3 * fit.w_c_alpha1_error + 0.005);
  EXPECT_EQ(fit.bootstrap, 200);
  // Seeded: the same data give the same errors.
  EXPECT_EQ(fit_tau_divergence(w, taus).w_c_error, fit.w_c_error);
}

// The progress line of ensemble and sweep: runs counted from 1, those finished before included;
// the time left is this invocation's time per ended run times the runs left.
TEST(StudyProgress, CountsFromOneAndEstimatesTheTimeLeft) {
  perigran::analysis::StudyProgress resumed(8, 2); // 2 of 8 finished by an earlier invocation
  EXPECT_EQ(resumed.one_ended_after(30.0), "[3/8, about 0:02:30 left]"); // 30 s a run, 5 left
  EXPECT_EQ(resumed.one_ended_after(40.0), "[4/8, about 0:01:20 left]"); // 20 s a run, 4 left
  perigran::analysis::StudyProgress fresh(2, 0);
  EXPECT_EQ(fresh.one_ended_after(3661.0), "[1/2, about 1:01:01 left]");
  EXPECT_EQ(fresh.one_ended_after(4000.0), "[2/2]");
}
