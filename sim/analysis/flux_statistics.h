// Statistics of the flow rate J(t) of one run and of an ensemble of runs: the transition time τ
// by the paper's two-line fit, the stationary flux J_st, and the second moment χ_J(t).
// All series here are normalized, y(t) = J(t)/J̃, on a uniform time grid.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace perigran::analysis {

// Moving average over a centred window of `window` samples (odd; shrinks at the ends).
std::vector<double> moving_average(const std::vector<double>& y, std::size_t window);

// Straight line y = slope t + intercept fitted by least squares to the samples with
// t_begin <= t <= t_end.
struct Line {
  double slope = 0, intercept = 0;
  double t_begin = 0, t_end = 0; // the window it was fitted on
  std::size_t samples = 0;
  double at(double t) const { return slope * t + intercept; }
};
Line fit_line(const std::vector<double>& t, const std::vector<double>& y, double t_begin,
              double t_end);

struct TransitionOptions {
  double period = 0;                 // wave period T = λ/c: the smoothing width
  double stationary_fraction = 0.25; // the last quarter of the run is its stationary window
  double min_jump = 0.4;             // |y_after − y_plateau| needed to call it a transition
  double jammed_level = 0.8; // J/J̃ at or above it is jammed flow (the scene's run.jammed_level)
  double plateau_band = 0.1; // the plateau is where ŷ is within 10 % of the jump of its level
  double min_plateau_periods = 2; // a plateau shorter than this (in T) is no plateau: start-up jam
  double lower_fraction = 0.2;    // the steep fit covers the rise from 20 % …
  double upper_fraction = 0.8;    // … to 80 % of the jump
};

// What the two-line analysis made of one run.
enum class TransitionStatus : int {
  none = 0,      // no jump between the plateau and the stationary level (|Δ| < min_jump)
  found = 1,     // τ is where the gentle and steep lines cross
  startup = 2,   // jammed during the start-up: no plateau of min_plateau_periods before the rise.
                 // τ is NaN; tau_bound = t80 (an upper bound), never averaged into ⟨τ⟩
  unsettled = 3, // the rise was not complete before the stationary window, or the run is too short
  no_crossing =
      4 // the fitted lines cross outside [start-up end, t80] (should not happen; reported)
};
const char* to_string(TransitionStatus status);

// τ by the paper's definition (its Fig. 2 (c, d), Sec. "Transition between jammed and unjammed
// flow"): a line fitted to J(t) on the unjammed plateau before the transition (the gentle line)
// and one fitted to the rise itself (the steep line); τ is the time where they cross, counted from
// t = 0 ("the relaxation time from the start of the unjammed flow").
//
// A run started from rest first spins up (J/J̃ needs ~20 periods to reach its unjammed plateau);
// neither line may be fitted to that start-up. How the windows are found, with ŷ = y smoothed over
// one period T (centred moving average) and y_after = mean of y over the stationary window:
//   the plateau level y_p is the median of y over the plateau window, found by iteration from the
//     median of ŷ over [T, the first time ŷ is within 25 % of its way to y_after];
//   Δ = y_after − y_p; progress p(t) = (ŷ(t) − y_p)/Δ runs from 0 on the plateau to 1 jammed;
//   t80 = first time p ≥ 0.8; t50 = first time p ≥ 0.5;
//   the start-up ends at t_s = the first time ≥ T at which ŷ has come 90 % of its way from the
//     initial flux y(0) to y_p (none, t_s = T, when y(0) is already within 10 % of Δ of y_p);
//   the plateau ends at t_leave = one period (the smoothing width) before the last time ahead of
//     t50 at which p ≤ plateau_band, so that no sample of the rise enters the gentle fit;
//   plateau window = [t_s, t_leave]; y_p is re-taken over it until it moves by < 0.1 % of Δ;
//   gentle line: least squares on y over [t_s, t_leave];
//   steep line:  least squares on y over [t20, t80], t20 = the last time before t80 with p ≤ 0.2.
// Outcomes: see TransitionStatus. A run that ends on the other side of jammed_level from where it
// started, with no jump of min_jump from a plateau, or with no time on the way to form one, jammed
// during its start-up (status startup); one that does not cross it and does not jump has none.
// A plateau shorter than min_plateau_periods·T, or one along which
// the gentle line climbs at half the steep line's slope or more, is not a plateau: the run jammed
// during its start-up (status startup, τ NaN, tau_bound = t80).
// Works for rises (rest start, unjammed → jammed) and drops (comoving start, jammed → unjammed).
struct Transition {
  bool found = false;
  TransitionStatus status = TransitionStatus::none;
  double tau = 0;       // NaN unless found
  double tau_bound = 0; // status startup: τ < tau_bound (= t80); NaN otherwise
  Line gentle, steep;
  double y_before = 0, y_after = 0;                         // y_before: the plateau level y_p
  double t_startup_end = 0, t_plateau_end = 0, t_reach = 0; // t_s, t_leave, t80 (NaN if unknown)
  std::string reason;                                       // why not found (empty when found)
};
Transition find_transition(const std::vector<double>& t, const std::vector<double>& y,
                           const TransitionOptions& options);

// Stationary flux J_st/J̃ of one run: mean of y over the stationary window, the last
// `stationary_fraction` of the run's time.
double stationary_mean(const std::vector<double>& t, const std::vector<double>& y,
                       double stationary_fraction = 0.25);

// Ensemble moments on a common grid (runs[k][i] = y_k(t_i), all of the same length):
//   J_mean(t) = ⟨y⟩,  chi_J(t) = ⟨y²⟩ − ⟨y⟩² = (⟨J²⟩ − ⟨J⟩²)/J̃²  (the paper's second moment;
//   ⟨·⟩ is the plain average over the M runs, so χ_J is the population variance, 1/M).
// chi_J_max and t_chi_J_max are the peak of χ_J after a moving average over `peak_window`
// samples (one wave period), so that the peak is that of the curve, not of its sampling noise.
struct EnsembleMoments {
  std::vector<double> J_mean, chi_J;
  double chi_J_max = 0, t_chi_J_max = 0;
};
EnsembleMoments ensemble_moments(const std::vector<double>& t,
                                 const std::vector<std::vector<double>>& runs,
                                 std::size_t peak_window);

// Mean and fluctuation over the runs that had a transition: ⟨τ⟩ and χ_τ = ⟨τ²⟩ − ⟨τ⟩² (1/M').
struct TauStatistics {
  int transitions = 0;
  double tau_mean = 0, chi_tau = 0; // NaN when no run had a transition
};
TauStatistics tau_statistics(const std::vector<double>& tau); // NaN entries are skipped

// Samples in one wave period at spacing dt, as an odd count >= 1.
std::size_t period_window(double period, double dt);

} // namespace perigran::analysis
