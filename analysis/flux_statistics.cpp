#include "analysis/flux_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "analysis/segmented_fit.h"
#include "sim/number_text.h"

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

namespace {
// A number in a reason: four significant digits, enough for a two-line fit on a T/4 grid
// ("5.265 periods", not "5.264910 periods").
std::string g4(double v) {
  return significant(v, 4);
}
} // namespace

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
  const std::size_t n = t.size();
  const double dt = (t_end - t0) / static_cast<double>(n - 1);
  const std::vector<double> smooth = moving_average(y, period_window(T, dt));
  const double y0 = y.front(); // the flux the run starts from (0 from rest, ~1 comoving)
  result.y_after = mean_between(t, y, t_stationary, t_end);
  const double change = result.y_after - y0;
  { // The stationary window must be stationary: a run that ends mid-rise has no level after.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < n; ++i)
      if (t[i] >= t_stationary + T / 2 && t[i] <= t_end - T / 2)
        lo = std::min(lo, smooth[i]), hi = std::max(hi, smooth[i]);
    if (hi - lo > 0.5 * o.min_jump)
      return fail(TransitionStatus::unsettled,
                  "the flow had not settled: J/J~ still moved by " + g4(hi - lo) +
                      " within the stationary window (last quarter of the run)");
  }
  if (!(std::abs(change) >= o.min_jump))
    return fail(TransitionStatus::none, "no jump: J/J~ went from " + g4(y0) + " to " +
                                            g4(result.y_after) + " (less than " + g4(o.min_jump) +
                                            ")");
  if ((y0 < o.jammed_level) == (result.y_after < o.jammed_level))
    return fail(TransitionStatus::none, "no transition: J/J~ ended at " + g4(result.y_after) +
                                            ", on the same side of the jammed level " +
                                            g4(o.jammed_level) + " as it started");
  const double direction = change > 0 ? 1.0 : -1.0;
  // Progress from y(0) to y_after, after the first period (the smoothing window is full there).
  auto first_reaching = [&](double fraction) {
    for (std::size_t i = 0; i < n; ++i)
      if (t[i] >= t0 + T / 2 && (smooth[i] - y0) / change >= fraction) return i;
    return n;
  };
  const std::size_t i80 = first_reaching(o.upper_fraction), i90 = first_reaching(0.9);
  if (i90 == n || t[i90] >= t_stationary)
    return fail(TransitionStatus::unsettled,
                "the flow had not settled before the stationary window (last quarter of the run)");
  result.t_reach = t[i80];
  // Bins of T/4 from t0 to a little past t90.
  const double t_cut = std::min(t_stationary, t[i90] + std::max(5 * T, 0.25 * (t[i90] - t0)));
  const double width = T / 4;
  std::vector<double> tb, yb;
  {
    double sum_t = 0, sum_y = 0;
    int count = 0;
    double bin_end = t0 + width;
    for (std::size_t i = 0; i < n && t[i] <= t_cut; ++i) {
      if (t[i] >= bin_end && count) {
        tb.push_back(sum_t / count), yb.push_back(sum_y / count);
        sum_t = sum_y = 0, count = 0;
        while (t[i] >= bin_end)
          bin_end += width;
      }
      sum_t += t[i], sum_y += y[i], ++count;
    }
    if (count) tb.push_back(sum_t / count), yb.push_back(sum_y / count);
  }
  // With a start-up segment: slopes (start-up, gentle, steep, after); without: (gentle, steep,
  // after).
  auto shape_ok = [direction](const SegmentedFit& f, std::size_t gentle) {
    const double g = direction * f.slopes[gentle], st = direction * f.slopes[gentle + 1],
                 after = direction * f.slopes[gentle + 2];
    return st > 0 && st > g && st > after;
  };
  const SegmentedFit with_startup =
      fit_segments(tb, yb, 3, T / 2, [&](const SegmentedFit& f) { return shape_ok(f, 1); });
  const SegmentedFit without_startup =
      fit_segments(tb, yb, 2, T / 2, [&](const SegmentedFit& f) { return shape_ok(f, 0); });
  const double nb = static_cast<double>(tb.size());
  auto bic = [nb](const SegmentedFit& f, int parameters) {
    return f.ok ? nb * std::log(std::max(f.sse, 1e-300) / nb) + parameters * std::log(nb)
                : std::numeric_limits<double>::infinity();
  };
  const bool use_startup = bic(with_startup, 8) < bic(without_startup, 6);
  SegmentedFit fit = use_startup ? with_startup : without_startup;
  if (!fit.ok)
    return fail(TransitionStatus::no_crossing,
                "no segmented fit with a steep rise between two gentler parts");
  std::size_t g = use_startup ? 1 : 0; // index of the gentle segment
  double t_s = t0;
  // The start-up ends at the first breakpoint, where the spin-up's slope gives way to the gentle
  // one.
  if (use_startup) t_s = fit.knots[0];
  const double tau = fit.knots[g], t_rise_end = fit.knots[g + 1];
  result.t_startup_end = t_s;
  result.t_plateau_end = tau;
  auto line_of = [&](std::size_t segment, double from, double to) {
    Line l;
    l.slope = fit.slopes[segment];
    l.intercept = fit.at(from) - l.slope * from;
    l.t_begin = from, l.t_end = to;
    for (double tt : tb)
      l.samples += tt >= from && tt <= to;
    return l;
  };
  result.gentle = line_of(g, t_s, tau);
  result.steep = line_of(g + 1, tau, t_rise_end);
  result.y_before = mean_between(t, y, t_s, tau);
  if (tau - t_s < o.min_plateau_periods * T ||
      direction * result.gentle.slope >= 0.5 * direction * result.steep.slope) {
    result.tau_bound = t[i80];
    return fail(TransitionStatus::startup,
                "jammed during the start-up: the gentle stretch before the rise lasts " +
                    g4((tau - t_s) / T) + " periods (needs " + g4(o.min_plateau_periods) +
                    ") at slope " + g4(result.gentle.slope) + " against the rise's " +
                    g4(result.steep.slope) + "; tau < " + g4(t[i80]));
  }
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

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0;
  for (double x : v)
    sum += x;
  return sum / static_cast<double>(v.size());
}

double sample_standard_deviation(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = mean_of(v);
  double ss = 0;
  for (double x : v)
    ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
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
