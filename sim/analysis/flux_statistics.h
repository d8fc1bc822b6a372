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
Line fit_line(const std::vector<double>& t, const std::vector<double>& y, double t_begin, double t_end);

struct TransitionOptions {
  double period = 0;               // wave period T = λ/c: smoothing width and start-up to skip
  double stationary_fraction = 0.25; // the last quarter of the run is its stationary window
  double min_jump = 0.4;           // |y_after − y_before| needed to call it a transition
  double lower_fraction = 0.2;     // the steep fit covers the rise from 20 % …
  double upper_fraction = 0.8;     // … to 80 % of the jump
};

// τ from the paper's definition (Sec. "Transition between jammed and unjammed flow"): a line
// fitted to J(t) before the transition (the gentle line) and one fitted to the transition itself
// (the steep line); τ is where they cross. How the windows are chosen:
//   ŷ = y smoothed over one wave period T (moving average);
//   y_before = mean of y over [T, 3T] (after the start-up from the initial condition),
//   y_after  = mean of y over the stationary window (last quarter of the run), Δ = y_after − y_before;
//   no transition if |Δ| < min_jump (0.4 J̃: a slow creep of the unjammed flux is not one), or if
//   ŷ first reaches 80 % of the jump only inside
//   the stationary window (the run ended before the flow settled);
//   steep window  = [t20, t80]: t80 the first time ŷ has covered 80 % of Δ, t20 the last time
//                   before it that ŷ had covered at most 20 %;
//   gentle window = [T, t20 − T/2] (the smoothed curve starts moving half a window before the
//                   raw one); if it is shorter than T, the gentle line is the level y_before.
// Works for rises (rest start, unjammed → jammed) and drops (comoving start, jammed → unjammed).
struct Transition {
  bool found = false;
  double tau = 0;          // NaN-free only when found
  Line gentle, steep;
  double y_before = 0, y_after = 0;
  std::string reason;      // why not found (empty when found)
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
EnsembleMoments ensemble_moments(const std::vector<double>& t, const std::vector<std::vector<double>>& runs,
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
