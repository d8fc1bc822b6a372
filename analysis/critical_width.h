// The paper's estimates of the critical width from a sweep's ensembles.
#pragma once
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace perigran::analysis {

// Stokes flow in an infinitely long peristaltic tube (Jaffrin & Shapiro; the paper's Eq. for
// J_st^fluid): J/J̃ = 3φ/(2 + φ²) with φ = b/a = 1 − w/(2a).
double stokes_flux(double w, double a);

// w_c from the jump of J_st/J̃ over w: the largest change of the ensemble mean between
// neighbouring widths (sorted), if it exceeds min_jump. w_c is bracketed by those two widths and
// reported as their midpoint ± half their distance.
struct JumpEstimate {
  bool found = false;
  double w_below = 0, w_above = 0; // the bracket
  double J_below = 0, J_above = 0; // J_st/J̃ on either side
  double w_c() const { return 0.5 * (w_below + w_above); }
  double uncertainty() const { return 0.5 * (w_above - w_below); }
};
// The largest fall of J_st/J̃ between neighbouring widths out of jammed flow (J_st/J̃ >=
// jammed_level on the narrow side, below it on the wide side), if it is at least min_jump: a fall
// within the unjammed branch is not a transition, however steep.
JumpEstimate jump_critical_width(const std::vector<double>& w, const std::vector<double>& J_st,
                                 double min_jump = 0.25, double jammed_level = 0.8);

// Weighted straight line y = slope x + intercept (weights 1/σ²; σ = 1 for all if sigma is empty).
// Errors are the standard ones, scaled by sqrt(χ²/(n − 2)) when that exceeds 1 (scatter larger
// than the error bars says), as usual for a fit whose error bars are themselves estimates.
struct LinearFit {
  bool ok = false;
  double slope = 0, intercept = 0, slope_error = 0, intercept_error = 0, chi2 = 0;
  int points = 0;
};
LinearFit fit_linear(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& sigma = {});

// P(χ² >= x) for `dof` degrees of freedom (the regularized upper incomplete gamma function).
double chi2_survival(double x, int dof);

// How well a fit's form describes its points: "χ²/dof = 1.3 (9 dof)", and where P(χ²) < 0.01
// "…: the form does not fit these widths within their errors, so w_c's error is statistical only
// and w_c moves with the widths fitted". Empty without dof.
std::string fit_quality_text(double chi2, int dof);

// ⟨τ⟩ ≈ A (w_c − w)^(−α), fitted to the widths where every run had a transition: for each trial
// w_c on a fine grid above the largest such width, log⟨τ⟩ against log(w_c − w) is a weighted
// straight line (slope −α; σ of log⟨τ⟩ = the standard error of ⟨τ⟩ over ⟨τ⟩); the w_c with the
// least χ² wins. Errors: w_c from the range where χ² ≤ χ²_min + max(1, χ²_min/(n − 3)); α from the
// line at the best w_c, in quadrature with half the spread of α over that range. Needs >= 4 widths.
struct PowerLawFit {
  bool ok = false;
  double w_c = 0, w_c_error = 0, alpha = 0, alpha_error = 0, amplitude = 0;
  bool w_c_at_bound = false; // the best w_c is at the end of the grid: the data do not fix it
  int points = 0;
  double chi2 = 0; // at the best w_c, over points − 3 degrees of freedom
  std::string note;
};
// w_c_limit > 0 caps the trial range (w = 2a, a straight tube, is the largest width there is).
PowerLawFit fit_tau_power_law(const std::vector<double>& w, const std::vector<double>& tau_mean,
                              const std::vector<double>& tau_error, double w_c_limit = 0);

// w_c the paper's way: from the divergence of the transition time, ⟨τ⟩ ≈ A (w_c − w)^(−α)
// (its Eq. "t scaling" at one strain rate), because the jump of J_st moves with the length of the
// runs. taus[i] holds the τ of every run at width w[i]; only widths where every run had a
// transition belong here (a run without one has τ beyond the run, which would bias ⟨τ⟩ low).
//   free α:  fit_tau_power_law on ⟨τ⟩(w) with its standard errors;
//   α = 1:   the paper's α, for which 1/⟨τ⟩ = (w_c − w)/A is a straight line in w (weighted
//            least squares; w_c = −intercept/slope, where 1/⟨τ⟩ reaches 0);
//   errors:  a bootstrap over runs: `bootstrap` times, every width's runs are resampled with
//            replacement and both fits repeated; the errors are the standard deviations of the
//            resampled w_c and α (seeded: the same data give the same errors).
struct DivergenceFit {
  bool ok = false;
  double w_c = 0, w_c_error = 0, alpha = 0, alpha_error = 0, amplitude = 0; // free α
  bool ok_alpha1 = false;
  double w_c_alpha1 = 0, w_c_alpha1_error = 0, amplitude_alpha1 = 0; // α = 1
  // χ² of each fit on the means (points − 3 and points − 2 degrees of freedom; NaN: not fitted).
  double chi2 = std::numeric_limits<double>::quiet_NaN(),
         chi2_alpha1 = std::numeric_limits<double>::quiet_NaN();
  bool w_c_at_bound = false;
  int points = 0, bootstrap = 0, bootstrap_at_bound = 0;
  std::string note;
};
DivergenceFit fit_tau_divergence(const std::vector<double>& w,
                                 const std::vector<std::vector<double>>& taus, int bootstrap = 200,
                                 unsigned long long seed = 1, double w_c_limit = 0);

// What the runs at one width did by their horizon, for checking a w_c against them.
struct WidthRuns {
  double w = 0;
  int runs = 0;       // runs counted (a run a guard stopped and that was excluded is not)
  int jammed = 0;     // jammed by the horizon: a transition found, a start-up jam, or a jammed stop
  double horizon = 0; // the time the runs that did not jam reached
};

// The bracket the runs themselves give, without any fit: the smallest width where no run jammed
// by its horizon (w_none_jammed), and the largest width below it where every run jammed
// (w_all_jammed). Either may be missing. horizon is the none-jammed width's horizon: a run there
// might still jam later, so w_none_jammed bounds w_c from above only at that horizon.
struct RunBracket {
  bool has_lower = false, has_upper = false;
  double w_all_jammed = 0, w_none_jammed = 0, horizon = 0;
};
RunBracket bracket_from_runs(const std::vector<WidthRuns>& widths);

// A width that contradicts a reported w_c:
//   below w_c: fewer than half its runs jammed by a horizon at least `factor` times the fit's
//              ⟨τ⟩ there (for τ spread like an exponential about ⟨τ⟩, a run outlives 3 ⟨τ⟩ with
//              probability e^−3 = 5 %: most runs doing so is not chance);
//   above w_c + 2 × its error: at least half its runs jammed (the fit says τ is infinite there).
struct FitContradiction {
  double w = 0;
  int runs = 0, jammed = 0;
  double horizon = 0, tau_predicted = 0; // tau_predicted: 0 above w_c
  bool below = true;
  std::string text; // "w = 2.25: 0 of 8 runs jammed by t = 10960, though the fit predicts …"
};
// tau_of(w) is the fit's ⟨τ⟩ at w < w_c; `quantity` names it in the text (⟨τ⟩, or ⟨t80⟩ for a
// fit of the time to the jammed level).
std::vector<FitContradiction> check_fit_against_runs(double w_c, double w_c_error,
                                                     const std::function<double(double)>& tau_of,
                                                     const std::vector<WidthRuns>& widths,
                                                     double factor = 3,
                                                     const char* quantity = "⟨τ⟩");
// "a divergence": no contradiction; else "a jump" with the bracket it lies in, in words.
std::string transition_finding(const std::vector<FitContradiction>& contradictions,
                               const RunBracket& bracket);

} // namespace perigran::analysis
