#include "analysis/flux_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace perigran::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_between(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) sum += y[i], ++n;
  return n ? sum / n : kNaN;
}
} // namespace

std::vector<double> moving_average(const std::vector<double>& y, std::size_t window) {
  const std::size_t half = window / 2;
  std::vector<double> out(y.size());
  // Prefix sums: each output is (S[hi] − S[lo]) / (hi − lo).
  std::vector<double> prefix(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) prefix[i + 1] = prefix[i] + y[i];
  for (std::size_t i = 0; i < y.size(); ++i) {
    const std::size_t lo = i >= half ? i - half : 0;
    const std::size_t hi = std::min(y.size(), i + half + 1);
    out[i] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  return out;
}

Line fit_line(const std::vector<double>& t, const std::vector<double>& y, double t_begin, double t_end) {
  // Centred sums: slope = Σ(t−t̄)(y−ȳ) / Σ(t−t̄)².
  Line line;
  line.t_begin = t_begin, line.t_end = t_end;
  double st = 0, sy = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_begin && t[i] <= t_end) st += t[i], sy += y[i], ++n;
  line.samples = n;
  if (n == 0) return line;
  const double tm = st / n, ym = sy / n;
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_begin && t[i] <= t_end) stt += (t[i] - tm) * (t[i] - tm), sty += (t[i] - tm) * (y[i] - ym);
  line.slope = stt > 0 ? sty / stt : 0.0;
  line.intercept = ym - line.slope * tm;
  return line;
}

std::size_t period_window(double period, double dt) {
  if (!(dt > 0) || !(period > 0)) return 1;
  const auto n = static_cast<std::size_t>(std::lround(period / dt));
  return n | 1u; // odd, so the window is centred
}

double stationary_mean(const std::vector<double>& t, const std::vector<double>& y, double stationary_fraction) {
  if (t.empty()) return kNaN;
  const double t_end = t.back();
  return mean_between(t, y, t_end - stationary_fraction * (t_end - t.front()), t_end);
}

Transition find_transition(const std::vector<double>& t, const std::vector<double>& y,
                           const TransitionOptions& o) {
  Transition result;
  result.tau = kNaN;
  if (t.size() != y.size()) throw std::invalid_argument("find_transition: t and y differ in length");
  const double T = o.period;
  if (t.size() < 8 || !(T > 0)) {
    result.reason = "too few samples or no wave period";
    return result;
  }
  const double t0 = t.front(), t_end = t.back();
  const double t_stationary = t_end - o.stationary_fraction * (t_end - t0);
  if (t_stationary < t0 + 4 * T) {
    result.reason = "run shorter than the start-up plus a stationary window (need > 4T + a quarter)";
    return result;
  }
  const double dt = (t_end - t0) / static_cast<double>(t.size() - 1);
  const std::vector<double> smooth = moving_average(y, period_window(T, dt));

  result.y_before = mean_between(t, y, t0 + T, t0 + 3 * T);
  result.y_after = mean_between(t, y, t_stationary, t_end);
  const double jump = result.y_after - result.y_before;
  if (!(std::abs(jump) >= o.min_jump)) {
    result.reason = "no jump: |J_after − J_before|/J~ = " + std::to_string(std::abs(jump)) + " < " +
                    std::to_string(o.min_jump);
    return result;
  }
  // progress(i) runs from 0 (level before) to 1 (level after), for rises and drops alike.
  auto progress = [&](std::size_t i) { return (smooth[i] - result.y_before) / jump; };
  std::size_t i80 = t.size();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 + T && progress(i) >= o.upper_fraction) {
      i80 = i;
      break;
    }
  if (i80 == t.size() || t[i80] >= t_stationary) {
    result.reason = "the flow had not settled before the stationary window (last quarter of the run)";
    return result;
  }
  std::size_t i20 = 0;
  for (std::size_t i = i80; i-- > 0;)
    if (progress(i) <= o.lower_fraction) {
      i20 = i;
      break;
    }
  result.steep = fit_line(t, y, t[i20], t[i80]);
  if (result.steep.samples < 3) { // a jump within a few samples: widen to three
    const std::size_t lo = i20 > 0 ? i20 - 1 : 0, hi = std::min(t.size() - 1, i80 + 1);
    result.steep = fit_line(t, y, t[lo], t[hi]);
  }
  const double gentle_end = t[i20] - T / 2;
  if (gentle_end - (t0 + T) >= T) {
    result.gentle = fit_line(t, y, t0 + T, gentle_end);
  } else { // the transition began within the start-up: the gentle line is the level before
    result.gentle.slope = 0, result.gentle.intercept = result.y_before;
    result.gentle.t_begin = t0, result.gentle.t_end = std::max(t0, gentle_end);
  }
  const double slope_difference = result.steep.slope - result.gentle.slope;
  if (slope_difference == 0) {
    result.reason = "the two fitted lines are parallel";
    return result;
  }
  result.tau = (result.gentle.intercept - result.steep.intercept) / slope_difference;
  if (!(result.tau >= t0 - T && result.tau <= t_end)) {
    result.reason = "the fitted lines cross outside the run (t = " + std::to_string(result.tau) + ")";
    result.tau = kNaN;
    return result;
  }
  result.found = true;
  return result;
}

EnsembleMoments ensemble_moments(const std::vector<double>& t, const std::vector<std::vector<double>>& runs,
                                 std::size_t peak_window) {
  EnsembleMoments m;
  const std::size_t n = t.size();
  m.J_mean.assign(n, 0.0);
  m.chi_J.assign(n, 0.0);
  if (runs.empty()) return m;
  for (const auto& run : runs)
    if (run.size() != n) throw std::invalid_argument("ensemble_moments: runs differ in length from t");
  const double M = static_cast<double>(runs.size());
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0;
    for (const auto& run : runs) s += run[i];
    const double mean = s / M;
    double ss = 0; // two-pass: Σ(y − ⟨y⟩)² / M, which is ⟨y²⟩ − ⟨y⟩² without cancellation
    for (const auto& run : runs) ss += (run[i] - mean) * (run[i] - mean);
    m.J_mean[i] = mean;
    m.chi_J[i] = ss / M;
  }
  const std::vector<double> smooth = moving_average(m.chi_J, std::max<std::size_t>(1, peak_window));
  std::size_t peak = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (smooth[i] > smooth[peak]) peak = i;
  if (n) m.chi_J_max = smooth[peak], m.t_chi_J_max = t[peak];
  return m;
}

TauStatistics tau_statistics(const std::vector<double>& tau) {
  TauStatistics s;
  double sum = 0, sum2 = 0;
  for (double v : tau)
    if (std::isfinite(v)) sum += v, sum2 += v * v, ++s.transitions;
  if (s.transitions == 0) {
    s.tau_mean = s.chi_tau = kNaN;
    return s;
  }
  s.tau_mean = sum / s.transitions;
  double ss = 0;
  for (double v : tau)
    if (std::isfinite(v)) ss += (v - s.tau_mean) * (v - s.tau_mean);
  s.chi_tau = ss / s.transitions;
  return s;
}

} // namespace perigran::analysis
