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

// A straight line y = slope t + intercept over its window (the τ lines).
struct Line {
  double slope = 0, intercept = 0;
  double t_begin = 0, t_end = 0; // the window it was fitted on
  std::size_t samples = 0;
  double at(double t) const { return slope * t + intercept; }
};

struct TransitionOptions {
  double period = 0;                 // wave period T = λ/c: smoothing width and time resolution
  double stationary_fraction = 0.25; // the last quarter of the run is its stationary window
  double min_jump = 0.4;             // |y_after − y(0)| needed for a transition
  double jammed_level = 0.8; // J/J̃ at or above it is jammed flow (the scene's run.jammed_level)
  double min_plateau_periods = 2; // a gentle segment shorter than this (in T): start-up jam
  double upper_fraction = 0.8; // tau_bound of a start-up jam: when ŷ has covered 80 % of its way
};

// What the two-line analysis made of one run.
enum class TransitionStatus : int {
  none =
      0, // no transition: J/J̃ ended on the side of jammed_level it started on, or moved < min_jump
  found = 1,      // τ is where the gentle and steep lines cross
  startup = 2,    // jammed during the start-up: no gentle stretch before the rise. τ is NaN;
                  // tau_bound (an upper bound) is given instead, never averaged into ⟨τ⟩
  unsettled = 3,  // the rise was not complete before the stationary window, or the run is too short
  no_crossing = 4 // no segmented fit satisfied the constraints (reported, should not happen)
};
const char* to_string(TransitionStatus status);

// τ by the paper's definition (its Fig. 2 (c, d), Sec. "Transition between jammed and unjammed
// flow"): a line fitted to J(t) before the transition (the gentle line) and one fitted to the rise
// (the steep line); τ is where they cross, counted from t = 0 ("the relaxation time from the start
// of the unjammed flow").
//
// A run from rest first spins up (at ε̇ = 0.183 J/J̃ needs ~100 time units, ~20 periods, to reach
// its slowly creeping unjammed level); at ε̇ = 0.0456 the spin-up runs straight into the creep.
// Neither line may be fitted to the spin-up. So the lines are fitted jointly, as one continuous
// piecewise-linear curve whose breakpoints are free (segmented_fit.h):
//     start-up | gentle | steep | after,  breakpoints t_s < τ < t_r,
// to J/J̃ averaged in bins of T/4 from t = 0 to a little past the time ŷ (J/J̃ smoothed over T)
// has come 90 % of its way from y(0) to y_after (the stationary level): to t90 + max(5T, t90/4).
// The gentle and steep lines are the middle segments; by continuity they cross at τ. Constraints:
// the steep segment rises (falls, for a drop) faster than the gentle one and than the one after;
// knots are at least T/2 apart. A version without a start-up segment (comoving starts, or a
// spin-up that is already the gentle line) competes, and the one with the lower BIC
// (n ln(SSE/n) + p ln n; p = 8 or 6) wins: a start-up segment must earn its two parameters.
// Outcomes (TransitionStatus):
//   none:      |y_after − y(0)| < min_jump, or y_after on the side of jammed_level that y(0) is on;
//   unsettled: ŷ still moves by more than min_jump/2 within the stationary window, or reaches
//              90 % of its way only there (the run ended too soon);
//   startup:   the gentle segment is shorter than min_plateau_periods·T, or climbs at half the
//              steep rate or more: there was no gentle stretch before the rise; tau_bound = t80;
//   found:     otherwise.
// Works for rises (rest start, unjammed → jammed) and drops (comoving start, jammed → unjammed).
struct Transition {
  bool found = false;
  TransitionStatus status = TransitionStatus::none;
  double tau = 0;       // NaN unless found
  double tau_bound = 0; // status startup: τ < tau_bound (= t80); NaN otherwise
  Line gentle, steep;
  double y_before = 0, y_after = 0; // y_before: mean J/J̃ over the gentle segment [t_s, τ]
  // t_s (end of the start-up), end of the gentle segment (= τ when found), t80 (NaN if unknown)
  double t_startup_end = 0, t_plateau_end = 0, t_reach = 0;
  std::string reason; // why not found (empty when found)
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

// The plain mean (NaN for no values) and the sample standard deviation (1/(n − 1); 0 for fewer
// than two values) of a list, as the fits' bootstraps and the searches use them.
double mean_of(const std::vector<double>& v);
double sample_standard_deviation(const std::vector<double>& v);

// Samples in one wave period at spacing dt, as an odd count >= 1.
std::size_t period_window(double period, double dt);

} // namespace perigran::analysis
