#include "analysis/flux_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace perigran::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_between(const std::vector<double>& t, const std::vector<double>& y, double t0,
                    double t1) {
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
  for (std::size_t i = 0; i < y.size(); ++i)
    prefix[i + 1] = prefix[i] + y[i];
  for (std::size_t i = 0; i < y.size(); ++i) {
    const std::size_t lo = i >= half ? i - half : 0;
    const std::size_t hi = std::min(y.size(), i + half + 1);
    out[i] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  return out;
}

Line fit_line(const std::vector<double>& t, const std::vector<double>& y, double t_begin,
              double t_end) {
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
    if (t[i] >= t_begin && t[i] <= t_end)
      stt += (t[i] - tm) * (t[i] - tm), sty += (t[i] - tm) * (y[i] - ym);
  line.slope = stt > 0 ? sty / stt : 0.0;
  line.intercept = ym - line.slope * tm;
  return line;
}

std::size_t period_window(double period, double dt) {
  if (!(dt > 0) || !(period > 0)) return 1;
  const auto n = static_cast<std::size_t>(std::lround(period / dt));
  return n | 1u; // odd, so the window is centred
}

double stationary_mean(const std::vector<double>& t, const std::vector<double>& y,
                       double stationary_fraction) {
  if (t.empty()) return kNaN;
  const double t_end = t.back();
  return mean_between(t, y, t_end - stationary_fraction * (t_end - t.front()), t_end);
}

const char* to_string(TransitionStatus status) {
  switch (status) {
  case TransitionStatus::none:
    return "none";
  case TransitionStatus::found:
    return "found";
  case TransitionStatus::startup:
    return "startup";
  case TransitionStatus::unsettled:
    return "unsettled";
  case TransitionStatus::no_crossing:
    return "no_crossing";
  }
  return "?";
}

namespace {
double median_between(const std::vector<double>& t, const std::vector<double>& y, double t0,
                      double t1) {
  std::vector<double> v;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) v.push_back(y[i]);
  if (v.empty()) return kNaN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0)
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  return m;
}
} // namespace

Transition find_transition(const std::vector<double>& t, const std::vector<double>& y,
                           const TransitionOptions& o) {
  Transition result;
  result.tau = result.tau_bound = kNaN;
  result.t_startup_end = result.t_plateau_end = result.t_reach = kNaN;
  if (t.size() != y.size())
    throw std::invalid_argument("find_transition: t and y differ in length");
  const double T = o.period;
  auto fail = [&](TransitionStatus status, std::string why) {
    result.status = status;
    result.reason = std::move(why);
    return result;
  };
  if (t.size() < 8 || !(T > 0))
    return fail(TransitionStatus::unsettled, "too few samples or no wave period");
  const double t0 = t.front(), t_end = t.back();
  const double t_stationary = t_end - o.stationary_fraction * (t_end - t0);
  if (t_stationary < t0 + 4 * T)
    return fail(TransitionStatus::unsettled,
                "run shorter than the start-up plus a stationary window (need > 4T + a quarter)");
  const double dt = (t_end - t0) / static_cast<double>(t.size() - 1);
  const std::vector<double> smooth = moving_average(y, period_window(T, dt));
  const std::size_t n = t.size();
  std::size_t i_T = 0; // first sample at or after t0 + T: the smoothing window is full from there
  while (i_T < n && t[i_T] < t0 + T)
    ++i_T;

  result.y_after = mean_between(t, y, t_stationary, t_end);
  // First guess of the plateau: the median of ŷ from T until ŷ has come 75 % of its way to y_after.
  // The start-up passes through its levels quickly and the rise leaves them; the plateau lingers.
  const double y0 = y.front(); // the flux the run starts from (0 from rest, ~1 comoving)
  double y_p = 0;
  {
    const double start = smooth[i_T];
    std::size_t i_near = i_T;
    while (i_near + 1 < n &&
           std::abs(smooth[i_near] - result.y_after) > 0.25 * std::abs(result.y_after - start))
      ++i_near;
    // Straight from the initial flux to the final level, with no time to linger on the way: the
    // run jammed (or unjammed) during its start-up. τ < the time it came 80 % of that way.
    if (std::abs(result.y_after - y0) >= o.min_jump &&
        t[i_near] - t[i_T] < o.min_plateau_periods * T) {
      std::size_t i80 = 0;
      while (i80 + 1 < n && (smooth[i80] - y0) / (result.y_after - y0) < o.upper_fraction)
        ++i80;
      result.tau_bound = t[i80];
      result.t_reach = t[i80];
      return fail(TransitionStatus::startup,
                  "jammed during the start-up: J/J~ went from " + std::to_string(y0) + " to " +
                      std::to_string(result.y_after) + " with no plateau; tau < " +
                      std::to_string(t[i80]));
    }
    y_p = median_between(t, smooth, t[i_T], t[std::max(i_near, i_T + 1)]);
  }
  std::size_t i_s = i_T, i_leave = i_T, i20 = i_T, i80 = n;
  double jump = 0;
  for (int iteration = 0; iteration < 20; ++iteration) {
    jump = result.y_after - y_p;
    result.y_before = y_p;
    if (!(std::abs(jump) >= o.min_jump)) {
      // No jump from the plateau; but if the run still ended on the other side of the jammed level
      // from where it started, its "plateau" was the start-up itself.
      if ((y0 < o.jammed_level) != (result.y_after < o.jammed_level)) {
        std::size_t i80 = 0;
        while (i80 + 1 < n && (smooth[i80] - y0) / (result.y_after - y0) < o.upper_fraction)
          ++i80;
        result.tau_bound = result.t_reach = t[i80];
        return fail(TransitionStatus::startup,
                    "jammed during the start-up: J/J~ went from " + std::to_string(y0) + " to " +
                        std::to_string(result.y_after) + " with no plateau of its own; tau < " +
                        std::to_string(t[i80]));
      }
      return fail(TransitionStatus::none,
                  "no jump: |J_after − J_plateau|/J~ = " + std::to_string(std::abs(jump)) + " < " +
                      std::to_string(o.min_jump));
    }
    // progress(i) runs from 0 (plateau) to 1 (level after), for rises and drops alike.
    auto progress = [&](std::size_t i) { return (smooth[i] - y_p) / jump; };
    i80 = n;
    std::size_t i50 = n;
    for (std::size_t i = i_T; i < n; ++i) {
      if (i50 == n && progress(i) >= 0.5) i50 = i;
      if (progress(i) >= o.upper_fraction) {
        i80 = i;
        break;
      }
    }
    if (i80 == n || t[i80] >= t_stationary)
      return fail(
          TransitionStatus::unsettled,
          "the flow had not settled before the stationary window (last quarter of the run)");
    result.t_reach = t[i80];
    // The start-up from the initial flux y(0) ends when ŷ has come 90 % of its way to the plateau
    // (from rest: J/J̃ from 0 to 0.9 y_p); a start already at the plateau level has none.
    i_s = i_T;
    if (std::abs(y_p - y0) >= o.plateau_band * std::abs(jump))
      while (i_s < i50 && (smooth[i_s] - y0) / (y_p - y0) < 1.0 - o.plateau_band)
        ++i_s;
    // The plateau ends where ŷ last left the band y_p ± plateau_band·Δ before the half-way point;
    // ŷ starts rising up to T/2 ahead of the raw curve, so the window ends one period earlier.
    i_leave = i50;
    while (i_leave > i_s && progress(i_leave) > o.plateau_band)
      --i_leave;
    const double t_band_exit = t[i_leave];
    while (i_leave > i_s && t[i_leave] > t_band_exit - T)
      --i_leave;
    i20 = i80;
    while (i20 > i_T && progress(i20) > o.lower_fraction)
      --i20;
    if (t[i_leave] - t[i_s] < o.min_plateau_periods * T) break; // no plateau; decided below
    const double next = median_between(t, y, t[i_s], t[i_leave]);
    const bool settled = std::abs(next - y_p) < 1e-3 * std::abs(jump);
    y_p = next;
    if (settled) break;
  }
  result.t_startup_end = t[i_s];
  result.t_plateau_end = t[i_leave];
  result.steep = fit_line(t, y, t[i20], t[i80]);
  if (result.steep.samples < 3) { // a jump within a few samples: widen to three
    const std::size_t lo = i20 > 0 ? i20 - 1 : 0, hi = std::min(n - 1, i80 + 1);
    result.steep = fit_line(t, y, t[lo], t[hi]);
  }
  const double plateau_length = t[i_leave] - t[i_s];
  if (plateau_length < o.min_plateau_periods * T) {
    result.tau_bound = t[i80];
    return fail(TransitionStatus::startup, "jammed during the start-up: the plateau lasts " +
                                               std::to_string(plateau_length / T) + " periods (< " +
                                               std::to_string(o.min_plateau_periods) + "); tau < " +
                                               std::to_string(t[i80]));
  }
  result.gentle = fit_line(t, y, t[i_s], t[i_leave]);
  // Along a plateau the flux creeps; if it climbs toward the jammed level at half the rise's rate
  // or more, the "plateau" is the tail of the start-up running into the rise.
  const double direction = jump > 0 ? 1.0 : -1.0;
  if (direction * result.gentle.slope >= 0.5 * direction * result.steep.slope) {
    result.tau_bound = t[i80];
    return fail(TransitionStatus::startup,
                "jammed during the start-up: no flat plateau before the rise (gentle "
                "slope " +
                    std::to_string(result.gentle.slope) + " vs steep " +
                    std::to_string(result.steep.slope) + ")");
  }
  const double slope_difference = result.steep.slope - result.gentle.slope;
  if (slope_difference == 0)
    return fail(TransitionStatus::no_crossing, "the two fitted lines are parallel");
  const double tau = (result.gentle.intercept - result.steep.intercept) / slope_difference;
  if (!(tau >= t[i_s] && tau <= t[i80]))
    return fail(TransitionStatus::no_crossing,
                "the fitted lines cross outside [start-up end, t80] (t = " + std::to_string(tau) +
                    ")");
  result.tau = tau;
  result.found = true;
  result.status = TransitionStatus::found;
  return result;
}

EnsembleMoments ensemble_moments(const std::vector<double>& t,
                                 const std::vector<std::vector<double>>& runs,
                                 std::size_t peak_window) {
  EnsembleMoments m;
  const std::size_t n = t.size();
  m.J_mean.assign(n, 0.0);
  m.chi_J.assign(n, 0.0);
  if (runs.empty()) return m;
  for (const auto& run : runs)
    if (run.size() != n)
      throw std::invalid_argument("ensemble_moments: runs differ in length from t");
  const double M = static_cast<double>(runs.size());
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0;
    for (const auto& run : runs)
      s += run[i];
    const double mean = s / M;
    double ss = 0; // two-pass: Σ(y − ⟨y⟩)² / M, which is ⟨y²⟩ − ⟨y⟩² without cancellation
    for (const auto& run : runs)
      ss += (run[i] - mean) * (run[i] - mean);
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
