#include "analysis/segmented_fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace perigran::analysis {

double SegmentedFit::at(double t) const {
  double v = intercept + slopes.at(0) * t;
  for (std::size_t a = 0; a < knots.size(); ++a)
    if (t > knots[a]) v += (slopes[a + 1] - slopes[a]) * (t - knots[a]);
  return v;
}

namespace {

// Suffix sums over samples i > j: S0 = count, S1 = Σt, S2 = Σt², Y0 = Σy, Y1 = Σyt.
struct Suffix {
  std::vector<double> S0, S1, S2, Y0, Y1;
  double YY = 0;
  explicit Suffix(const std::vector<double>& t, const std::vector<double>& y) {
    const std::size_t n = t.size();
    S0.assign(n + 1, 0), S1.assign(n + 1, 0), S2.assign(n + 1, 0), Y0.assign(n + 1, 0),
        Y1.assign(n + 1, 0);
    for (std::size_t i = n; i-- > 0;) { // entry j holds the sums over i >= j
      S0[i] = S0[i + 1] + 1, S1[i] = S1[i + 1] + t[i], S2[i] = S2[i + 1] + t[i] * t[i];
      Y0[i] = Y0[i + 1] + y[i], Y1[i] = Y1[i + 1] + y[i] * t[i];
      YY += y[i] * y[i];
    }
  }
};

// Least squares for knots at sample indices idx (increasing): basis 1, t, (t − k_a)+. The hinge
// of knot a is non-zero for samples after it, i > idx[a], whose sums start at idx[a] + 1.
SegmentedFit solve(const std::vector<double>& t, const Suffix& s,
                   const std::vector<std::size_t>& idx) {
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 5, 5>; // no heap
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 5, 1>;
  const int m = 2 + static_cast<int>(idx.size());
  Matrix G(m, m);
  Vector b(m);
  std::vector<double> k(idx.size());
  std::vector<std::size_t> from(idx.size());
  for (std::size_t a = 0; a < idx.size(); ++a)
    k[a] = t[idx[a]], from[a] = idx[a] + 1;
  G(0, 0) = s.S0[0], G(0, 1) = G(1, 0) = s.S1[0], G(1, 1) = s.S2[0];
  b(0) = s.Y0[0], b(1) = s.Y1[0];
  for (std::size_t a = 0; a < idx.size(); ++a) {
    const std::size_t j = from[a];
    const int r = 2 + static_cast<int>(a);
    G(0, r) = G(r, 0) = s.S1[j] - k[a] * s.S0[j];
    G(1, r) = G(r, 1) = s.S2[j] - k[a] * s.S1[j];
    b(r) = s.Y1[j] - k[a] * s.Y0[j];
    for (std::size_t c = a; c < idx.size(); ++c) { // knot c >= knot a: sums over i > idx[c]
      const std::size_t jc = from[c];
      G(r, 2 + c) = G(2 + c, r) = s.S2[jc] - (k[a] + k[c]) * s.S1[jc] + k[a] * k[c] * s.S0[jc];
    }
  }
  SegmentedFit fit;
  const Eigen::LDLT<Matrix> ldlt(G);
  if (ldlt.info() != Eigen::Success) return fit;
  const Vector c = ldlt.solve(b);
  if (!c.allFinite()) return fit;
  fit.ok = true;
  fit.sse = std::max(0.0, s.YY - c.dot(b)); // Σy² − cᵀb at the least-squares solution
  fit.intercept = c(0);
  fit.knots = k;
  fit.slopes.push_back(c(1));
  for (std::size_t a = 0; a < idx.size(); ++a)
    fit.slopes.push_back(fit.slopes.back() + c(2 + a));
  return fit;
}

} // namespace

SegmentedFit fit_segments(const std::vector<double>& t, const std::vector<double>& y,
                          int knot_count, double min_gap,
                          const std::function<bool(const SegmentedFit&)>& accept) {
  SegmentedFit best;
  const std::size_t n = t.size();
  if (knot_count < 1 || knot_count > 3 || n < static_cast<std::size_t>(2 * knot_count + 4) ||
      y.size() != n)
    return best;
  const Suffix sums(t, y);
  double best_sse = std::numeric_limits<double>::infinity();
  // Knot candidates: samples at least min_gap from either end.
  std::vector<std::size_t> candidates;
  for (std::size_t i = 1; i + 1 < n; ++i)
    if (t[i] - t.front() >= min_gap && t.back() - t[i] >= min_gap) candidates.push_back(i);
  if (candidates.size() < static_cast<std::size_t>(knot_count)) return best;
  auto consider = [&](const std::vector<std::size_t>& idx) {
    if (t[idx.front()] - t.front() < min_gap || t.back() - t[idx.back()] < min_gap) return;
    for (std::size_t a = 1; a < idx.size(); ++a)
      if (!(idx[a] > idx[a - 1]) || t[idx[a]] - t[idx[a - 1]] < min_gap) return;
    const SegmentedFit fit = solve(t, sums, idx);
    if (!fit.ok || !(fit.sse < best_sse)) return;
    if (accept && !accept(fit)) return;
    best_sse = fit.sse, best = fit;
  };
  // Coarse pass: about 40 candidate positions per knot.
  const std::size_t stride = std::max<std::size_t>(1, candidates.size() / 40);
  std::vector<std::size_t> coarse;
  for (std::size_t c = 0; c < candidates.size(); c += stride)
    coarse.push_back(candidates[c]);
  const std::size_t C = coarse.size();
  std::vector<std::size_t> idx(knot_count);
  if (knot_count == 1)
    for (std::size_t a = 0; a < C; ++a)
      consider({coarse[a]});
  else if (knot_count == 2)
    for (std::size_t a = 0; a < C; ++a)
      for (std::size_t b = a + 1; b < C; ++b)
        consider({coarse[a], coarse[b]});
  else
    for (std::size_t a = 0; a < C; ++a)
      for (std::size_t b = a + 1; b < C; ++b)
        for (std::size_t c = b + 1; c < C; ++c)
          consider({coarse[a], coarse[b], coarse[c]});
  if (!best.ok) return best;
  // Fine passes: around the best knots, every combination of offsets {−2h, −h, 0, h, 2h} per knot,
  // repeated while it improves, with h halved from half a coarse step down to one sample. A few
  // hundred trials per level, whatever the number of samples (an exhaustive window of ±stride
  // samples per knot would cost stride³ trials: 10⁸ for a long run at a fast wave).
  auto centres = [&] {
    std::vector<long> c;
    for (double k : best.knots)
      c.push_back(static_cast<long>(std::lower_bound(t.begin(), t.end(), k) - t.begin()));
    return c;
  };
  const long last = static_cast<long>(n) - 2;
  for (long h = std::max<long>(1, static_cast<long>(stride) / 2);; h /= 2) {
    for (int round = 0; round < 20; ++round) {
      const double before = best_sse;
      const std::vector<long> c = centres();
      std::vector<long> offset(c.size(), -2);
      while (true) {
        std::vector<std::size_t> trial;
        bool inside = true;
        for (std::size_t a = 0; a < c.size(); ++a) {
          const long v = c[a] + offset[a] * h;
          if (v < 1 || v > last) inside = false;
          trial.push_back(static_cast<std::size_t>(std::clamp(v, 1L, last)));
        }
        if (inside) consider(trial);
        std::size_t a = 0; // next combination of offsets
        while (a < offset.size() && ++offset[a] > 2)
          offset[a++] = -2;
        if (a == offset.size()) break;
      }
      if (!(best_sse < before)) break;
    }
    if (h == 1) break;
  }
  return best;
}

} // namespace perigran::analysis
