// The paper's scaling forms, fitted its way: over several strain rates at once, with the critical
// width of every strain rate a free parameter of the collapse. The paper: "the critical width w_c
// is determined from Eq. (t scaling). This is because the raw data … cannot reach the critical
// point within our simulation time." critical_width.h fits each strain rate alone instead.
//
//   τ        ≃ ε̇^−ζ  f(x)      Eq. "t scaling",       Fig. 3 (b)
//   χ_τ      ≃ ε̇^−2ζ g(x)      Eq. "chi_t scaling",   Fig. 3 (d)   (ζ is τ's, as in the paper)
//   χ_J^max  ∼ ε̇^ξ   h(x)      Eq. "chi^max scaling", Fig. 7 (b)
//   x = (w_c(ε̇) − w) / ε̇^ν
//
// Each scaling function has the shape the paper describes: a power law at x ∼ 1 that "might
// undergo exponential decay for x ≫ 1",
//   log10 F(x) = c − p log10 x − b x / ln 10      (F ∝ x^−p e^−b x; p = α, β or γ; b is the decay).
// For fixed ν and w_c's the τ model is linear in (ζ, c, α, b). Without the decay (b = 0) the
// collapse cannot fix ν: a pure power law makes τ = A ε̇^(αν − ζ) (w_c − w)^−α, which depends on ν
// and ζ only through αν − ζ. So ν is fixed by the data only as far as the points reach the decay,
// and its bootstrap error says how far that is.
//
// The τ fit:
//   data     per strain rate, the widths where every run had a transition (a run without one has
//            τ beyond its run, which would bias ⟨τ⟩ low), with each run's τ;
//   χ²       Σ (log10⟨τ⟩ − log10 model)² / σ², σ = (standard error of ⟨τ⟩)/(⟨τ⟩ ln 10), at least
//            0.02 decades; a width with one run gets 1/ln 10, the spread of an exponential τ;
//   search   Nelder–Mead over ν in [nu_min, nu_max] and each w_c in (w_top, w_top + w_c_span],
//            w_top the strain rate's largest width with τ (capped at w_c_limit when given), from
//            several starting ν; the linear part by weighted least squares at every step;
//   errors   a bootstrap over runs: every width's runs resampled with replacement and the whole
//            fit repeated (seeded: the same data give the same errors). A w_c or ν within 1e-3
//            of its bound in the best fit is reported as at its bound: the data do not fix it.
// χ_τ and χ_J^max then use that fit's w_c's and ν: g is fitted with ζ held at τ's (β, c, b
// free), h with ξ free (ξ, γ, c, b). In the bootstrap each resample's χ_τ and χ_J^max are
// recomputed from its runs and fitted with its own w_c's and ν, so their errors include those of
// the τ fit.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "analysis/critical_width.h"
#include "analysis/ensemble.h"

namespace perigran::analysis {

struct CollapseWidth {
  double w = 0;
  // Each run's transition time (τ, or another time that diverges at w_c; the fit does not care
  // which). Empty unless every counted run had one: then the width is in f and g.
  std::vector<double> times;
  // χ_J^max at this width (chi_J_max <= 0: not in h), and the ensemble whose runs' J/J̃ the
  // bootstrap resamples to recompute it (not owned: it must outlive the fit; null: the bootstrap
  // keeps chi_J_max as it is).
  double chi_J_max = 0;
  const EnsembleSummary* ensemble = nullptr;
};

struct CollapseRate {
  double strain_rate = 0;
  std::vector<CollapseWidth> widths;
};

struct CollapseOptions {
  double fixed_nu = 0; // > 0: ν held there (the paper's 3/2, say)
  double nu_min = 0.25, nu_max = 5;
  double w_c_span = 0.5; // how far above its largest width with a time a w_c may lie
  double w_c_limit = 0;  // > 0: no w_c beyond it (2a, the straight tube)
  int bootstrap = 100;   // resamples; 0: no errors
  unsigned long long seed = 1;
};

// One scaling function's fit: log10 F = c − power log10 x − decay x / ln 10, with the strain-rate
// exponent `prefactor` (ζ for f, 2ζ held for g, ξ for h). Errors are the bootstrap's.
struct ScalingFunctionFit {
  bool ok = false;
  double power = 0, power_error = 0;         // α, β, γ
  double prefactor = 0, prefactor_error = 0; // ζ, 2ζ (held: error from ζ's), ξ
  double decay = 0, log10_amplitude = 0;     // b, c
  double residual = 0;                       // rms of log10 about the curve
  int points = 0;
  std::string note; // why not fitted
  // log10 F(x) of the fitted curve.
  double log10_value(double x) const;
};

struct JointCollapse {
  bool ok = false;
  std::string note; // why not fitted, or what the data leave open
  // The strain rates in the τ fit, with their w_c's.
  std::vector<double> strain_rate, w_c, w_c_error;
  std::vector<bool> w_c_at_bound;
  std::vector<double> w_top; // each strain rate's largest width with a time
  double nu = 0, nu_error = 0;
  bool nu_fixed = false, nu_at_bound = false;
  ScalingFunctionFit f, g, h;
  double chi2 = 0; // of the τ fit, in units of its σ's
  int points = 0, dof = 0, bootstrap = 0;
  double x_min = 0, x_max = 0; // the τ points' range of x
  // Whether the strain rates' ranges of x overlap into one at the fitted ν and w_c's. Where they
  // do not, no point is collapsed onto another strain rate's: the pieces are only joined end to
  // end by one smooth f, a weaker test of the scaling form (`note` says so).
  bool x_ranges_overlap = false;
  std::string x_groups; // the strain rates whose ranges chain together, "0.365 | 0.183, 0.0913"
  // ok, with ν and every w_c off their bounds: the fit's numbers are the data's. Otherwise `note`
  // says which bound was reached.
  bool determined() const;
  // The strain rates given with no width that has a time (no w_c from this fit).
  std::vector<double> left_out;
  // The index into strain_rate of ε̇, or −1.
  int index_of(double strain_rate) const;
};

JointCollapse fit_joint_collapse(const std::vector<CollapseRate>& rates,
                                 const CollapseOptions& options = {});

// What one ensemble of width w brings to the collapses: for τ, every run's τ when in_tau_fit
// (every run had its transition, the rule of critical_width.h), and its χ_J^max with the runs
// for the bootstrap; for t80, every run's t80 when every run reached the jammed level.
struct EnsembleWidths {
  CollapseWidth tau, t80;
};
EnsembleWidths collapse_widths(const EnsembleSummary& e, double w, bool in_tau_fit);

// The joint collapse's ⟨τ⟩ (its time) at w for the strain rate of index i of c.strain_rate
// (HUGE_VAL at and beyond its w_c).
double collapse_tau(const JointCollapse& c, std::size_t i, double w);

// Figs. 3 and 7 (b) as `perigran analyze` and `perigran phase-line` report them: the collapse of τ
// with ν free (joint) and held at the paper's 3/2 (joint_paper_nu), and of t80, the time each run
// first reaches the jammed level (joint_t80), which exists where the two-line τ does not (a
// start-up jam). Each w_c of joint and joint_t80 is checked against the runs of its strain rate,
// as a strain rate's own fit is (critical_width.h), by the index of its strain_rate.
struct StrainRateCollapses {
  JointCollapse joint, joint_paper_nu, joint_t80;
  std::vector<std::vector<FitContradiction>> joint_contradictions, joint_t80_contradictions;
};
// tau_rates' times are τ, t80_rates' are t80, over the same strain rates; outcomes_of(ε̇) gives
// what the runs of each width did by their horizon.
StrainRateCollapses
fit_strain_rate_collapses(const std::vector<CollapseRate>& tau_rates,
                          const std::vector<CollapseRate>& t80_rates, double w_c_limit,
                          const std::function<std::vector<WidthRuns>(double)>& outcomes_of);

} // namespace perigran::analysis
