// Continuous piecewise-linear least squares with free knots (a linear spline whose breakpoints
// are fitted): y ≈ c0 + c1 t + Σ_a c_{a+1} (t − k_a)+ over sorted samples (t_i, y_i).
// For fixed knots the fit is linear; the knots are searched on the samples' own times, first on a
// coarse grid, then around the best triple (or pair) sample by sample. Sums over t > k come from
// suffix sums, so one trial costs O(1): a few thousand samples and three knots take milliseconds.
#pragma once
#include <functional>
#include <vector>

namespace perigran::analysis {

struct SegmentedFit {
  bool ok = false;
  std::vector<double> knots;  // increasing, at sample times
  std::vector<double> slopes; // knots.size() + 1 slopes, left to right
  double intercept = 0;       // value of the leftmost segment at t = 0
  double sse = 0;             // sum of squared residuals
  double at(double t) const;  // the fitted spline
};

// Fits `knot_count` (1 to 3) knots with at least `min_gap` between neighbouring knots and between a
// knot and either end. `accept(fit)` can veto a candidate (e.g. "the steep segment must rise").
SegmentedFit fit_segments(const std::vector<double>& t, const std::vector<double>& y,
                          int knot_count, double min_gap,
                          const std::function<bool(const SegmentedFit&)>& accept = {});

} // namespace perigran::analysis
