// The joint scaling collapse of τ, χ_τ and χ_J^max over strain rates (scaling_collapse.h).
#include "analysis/scaling_collapse.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>

#include "analysis/flux_statistics.h"

namespace perigran::analysis {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLn10 = 2.302585092994046;
constexpr double kMinSigma = 0.02; // decades

// One point of a collapse: a width of a strain rate, its value and the σ of log10 of it.
struct Point {
  std::size_t rate = 0; // index into the fitted strain rates
  double w = 0, value = 0, sigma = 0;
};

// The data one fit sees: per width, the mean time, its σ in decades, χ_τ and χ_J^max.
struct Sample {
  std::vector<Point> tau, chi_tau, chi_J;
};

// σ of log10⟨τ⟩ from the runs' spread (scaling_collapse.h).
double log_sigma(const std::vector<double>& times, double mean) {
  const std::size_t n = times.size();
  if (n < 2 || !(mean > 0)) return 1 / kLn10;
  double ss = 0;
  for (double x : times)
    ss += (x - mean) * (x - mean);
  const double sem = std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n));
  return std::max(kMinSigma, sem / (mean * kLn10));
}

// A design matrix of at most four columns, row by row.
using Row = std::array<double, 4>;
using Matrix = std::vector<Row>;

// Linear least squares y ≈ A c (the first m columns) with weights 1/σ², by Householder QR on the
// weighted, column-normalised system (the columns differ by orders of magnitude). Returns the
// coefficients and sets chi2 (in σ units; infinite when the columns are dependent) and rms
// (unweighted, of y). A few columns and some tens of rows: no library needed.
std::vector<double> weighted_solve(const Matrix& A, const std::vector<double>& y,
                                   const std::vector<double>& sigma, std::size_t m, double& chi2,
                                   double& rms) {
  const std::size_t n = A.size();
  Matrix R(n);
  std::vector<double> b(n), scale(m, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < m; ++j)
      R[i][j] = A[i][j] / sigma[i], scale[j] += R[i][j] * R[i][j];
    b[i] = y[i] / sigma[i];
  }
  std::vector<double> c(m, 0.0);
  chi2 = kInf;
  for (std::size_t j = 0; j < m; ++j) {
    scale[j] = std::sqrt(scale[j]);
    if (!(scale[j] > 0) || !std::isfinite(scale[j])) return c;
    for (std::size_t i = 0; i < n; ++i)
      R[i][j] /= scale[j];
  }
  for (std::size_t j = 0; j < m; ++j) { // Householder reflection of column j below the diagonal
    double norm = 0;
    for (std::size_t i = j; i < n; ++i)
      norm += R[i][j] * R[i][j];
    norm = std::sqrt(norm);
    if (norm < 1e-10) return c; // column j depends on the others
    const double alpha = R[j][j] > 0 ? -norm : norm;
    std::vector<double> v(n, 0.0);
    for (std::size_t i = j; i < n; ++i)
      v[i] = R[i][j];
    v[j] -= alpha;
    double vv = 0;
    for (std::size_t i = j; i < n; ++i)
      vv += v[i] * v[i];
    if (!(vv > 0)) continue;
    for (std::size_t k = j; k < m; ++k) {
      double d = 0;
      for (std::size_t i = j; i < n; ++i)
        d += v[i] * R[i][k];
      for (std::size_t i = j; i < n; ++i)
        R[i][k] -= 2 * d / vv * v[i];
    }
    double d = 0;
    for (std::size_t i = j; i < n; ++i)
      d += v[i] * b[i];
    for (std::size_t i = j; i < n; ++i)
      b[i] -= 2 * d / vv * v[i];
  }
  for (std::size_t j = m; j-- > 0;) { // back substitution, then undo the column scaling
    double t = b[j];
    for (std::size_t k = j + 1; k < m; ++k)
      t -= R[j][k] * c[k];
    c[j] = t / R[j][j];
  }
  for (std::size_t j = 0; j < m; ++j)
    c[j] /= scale[j];
  chi2 = 0;
  double ss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double model = 0;
    for (std::size_t j = 0; j < m; ++j)
      model += A[i][j] * c[j];
    chi2 += (model - y[i]) * (model - y[i]) / (sigma[i] * sigma[i]);
    ss += (model - y[i]) * (model - y[i]);
  }
  rms = std::sqrt(ss / static_cast<double>(n));
  for (double v : c)
    if (!std::isfinite(v)) chi2 = kInf;
  return c;
}

struct Geometry {
  std::vector<double> rate, log_rate, w_top, span;
};

// The τ model at fixed ν and w_c's: columns −log10 ε̇ (ζ), 1 (c), −log10 x (α), −x/ln 10 (b).
struct TauSolution {
  double chi2 = kInf, rms = 0;
  std::vector<double> c; // ζ, c, α, b
};
TauSolution solve_tau(const Geometry& g, const std::vector<Point>& pts, double nu,
                      const std::vector<double>& w_c) {
  TauSolution s;
  const std::size_t n = pts.size();
  Matrix A(n);
  std::vector<double> y(n), sigma(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = pts[i];
    const double d = w_c[p.rate] - p.w;
    if (!(d > 0)) return s;
    const double x = d / std::pow(g.rate[p.rate], nu);
    A[i] = {-g.log_rate[p.rate], 1, -std::log10(x), -x / kLn10};
    y[i] = std::log10(p.value), sigma[i] = p.sigma;
  }
  s.c = weighted_solve(A, y, sigma, 4, s.chi2, s.rms);
  return s;
}

double logistic(double s) {
  return 1 / (1 + std::exp(-s));
}
double logit(double p) {
  p = std::clamp(p, 1e-6, 1 - 1e-6);
  return std::log(p / (1 - p));
}

// Nelder–Mead on an unconstrained parameter vector.
std::vector<double> nelder_mead(const std::function<double(const std::vector<double>&)>& f,
                                std::vector<double> start, double step, int max_evals) {
  const std::size_t n = start.size();
  std::vector<std::vector<double>> simplex(n + 1, start);
  for (std::size_t i = 0; i < n; ++i)
    simplex[i + 1][i] += step;
  std::vector<double> value(n + 1);
  for (std::size_t i = 0; i <= n; ++i)
    value[i] = f(simplex[i]);
  int evals = static_cast<int>(n + 1);
  std::vector<std::size_t> order(n + 1);
  while (evals < max_evals) {
    for (std::size_t i = 0; i <= n; ++i)
      order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return value[a] < value[b]; });
    const std::size_t best = order[0], worst = order[n], second = order[n - 1];
    if (std::abs(value[worst] - value[best]) <= 1e-10 * (1 + std::abs(value[best]))) break;
    std::vector<double> centre(n, 0.0);
    for (std::size_t i = 0; i <= n; ++i)
      if (i != worst)
        for (std::size_t j = 0; j < n; ++j)
          centre[j] += simplex[i][j] / static_cast<double>(n);
    auto along = [&](double t) {
      std::vector<double> p(n);
      for (std::size_t j = 0; j < n; ++j)
        p[j] = centre[j] + t * (simplex[worst][j] - centre[j]);
      return p;
    };
    const std::vector<double> reflected = along(-1);
    const double fr = f(reflected);
    ++evals;
    if (fr < value[best]) {
      const std::vector<double> expanded = along(-2);
      const double fe = f(expanded);
      ++evals;
      if (fe < fr)
        simplex[worst] = expanded, value[worst] = fe;
      else
        simplex[worst] = reflected, value[worst] = fr;
    } else if (fr < value[second]) {
      simplex[worst] = reflected, value[worst] = fr;
    } else {
      const std::vector<double> contracted = along(fr < value[worst] ? -0.5 : 0.5);
      const double fc = f(contracted);
      ++evals;
      if (fc < std::min(fr, value[worst])) {
        simplex[worst] = contracted, value[worst] = fc;
      } else { // shrink towards the best
        for (std::size_t i = 0; i <= n; ++i) {
          if (i == best) continue;
          for (std::size_t j = 0; j < n; ++j)
            simplex[i][j] = simplex[best][j] + 0.5 * (simplex[i][j] - simplex[best][j]);
          value[i] = f(simplex[i]);
          ++evals;
        }
      }
    }
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i <= n; ++i)
    if (value[i] < value[best]) best = i;
  return simplex[best];
}

struct TauFit {
  bool ok = false;
  double nu = 0, chi2 = kInf, rms = 0;
  std::vector<double> w_c;
  std::vector<double> c; // ζ, c, α, b
};

// The τ fit from the given starts (ν and w_c's); the best of them.
TauFit fit_tau(const Geometry& g, const std::vector<Point>& pts, const CollapseOptions& o,
               const std::vector<std::pair<double, std::vector<double>>>& starts) {
  const std::size_t k = g.rate.size();
  const bool free_nu = !(o.fixed_nu > 0);
  auto unpack = [&](const std::vector<double>& s, double& nu, std::vector<double>& w_c) {
    nu = free_nu ? o.nu_min + (o.nu_max - o.nu_min) * logistic(s[k]) : o.fixed_nu;
    w_c.resize(k);
    for (std::size_t r = 0; r < k; ++r)
      w_c[r] = g.w_top[r] + g.span[r] * logistic(s[r]);
  };
  auto objective = [&](const std::vector<double>& s) {
    double nu;
    std::vector<double> w_c;
    unpack(s, nu, w_c);
    return solve_tau(g, pts, nu, w_c).chi2;
  };
  TauFit best;
  for (const auto& [nu0, w_c0] : starts) {
    std::vector<double> s(k + (free_nu ? 1 : 0));
    for (std::size_t r = 0; r < k; ++r)
      s[r] = logit((w_c0[r] - g.w_top[r]) / g.span[r]);
    if (free_nu) s[k] = logit((nu0 - o.nu_min) / (o.nu_max - o.nu_min));
    s = nelder_mead(objective, s, 1.0, 4000);
    s = nelder_mead(objective, s, 0.2, 2000); // a restart: Nelder–Mead can stall on a ridge
    TauFit fit;
    unpack(s, fit.nu, fit.w_c);
    const TauSolution sol = solve_tau(g, pts, fit.nu, fit.w_c);
    if (!std::isfinite(sol.chi2) || sol.chi2 >= best.chi2) continue;
    fit.ok = true, fit.chi2 = sol.chi2, fit.rms = sol.rms, fit.c = sol.c;
    best = fit;
  }
  return best;
}

// A scaling function at fixed ν and w_c's: log10 Q = prefactor·(±log10 ε̇) + c − p log10 x − b
// x/ln 10. held_prefactor: the strain-rate exponent is given (χ_τ's 2ζ) rather than fitted.
ScalingFunctionFit fit_scaling_function(const Geometry& g, const std::vector<Point>& pts, double nu,
                                        const std::vector<double>& w_c, double rate_sign, bool hold,
                                        double held_prefactor) {
  ScalingFunctionFit fit;
  std::vector<const Point*> use;
  std::vector<bool> rates_seen(g.rate.size(), false);
  for (const Point& p : pts)
    if (w_c[p.rate] > p.w && p.value > 0) use.push_back(&p), rates_seen[p.rate] = true;
  const int rates = static_cast<int>(std::count(rates_seen.begin(), rates_seen.end(), true));
  const int params = hold ? 3 : 4;
  if (static_cast<int>(use.size()) < params + 1 || rates < 2) {
    fit.note = "needs " + std::to_string(params + 1) + " points from >= 2 strain rates; has " +
               std::to_string(use.size()) + " from " + std::to_string(rates);
    return fit;
  }
  const std::size_t n = use.size();
  Matrix A(n);
  std::vector<double> y(n), sigma(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = *use[i];
    const double x = (w_c[p.rate] - p.w) / std::pow(g.rate[p.rate], nu);
    std::size_t col = 0;
    if (!hold) A[i][col++] = rate_sign * g.log_rate[p.rate];
    A[i][col++] = 1, A[i][col++] = -std::log10(x), A[i][col++] = -x / kLn10;
    y[i] = std::log10(p.value) - (hold ? rate_sign * held_prefactor * g.log_rate[p.rate] : 0);
    sigma[i] = p.sigma;
  }
  double chi2 = 0;
  const std::vector<double> c =
      weighted_solve(A, y, sigma, static_cast<std::size_t>(params), chi2, fit.residual);
  if (!std::isfinite(chi2)) {
    fit.note = "the least-squares problem is singular";
    return fit;
  }
  std::size_t col = 0;
  fit.prefactor = hold ? held_prefactor : c[col++];
  fit.log10_amplitude = c[col++], fit.power = c[col++], fit.decay = c[col++];
  fit.points = static_cast<int>(n);
  fit.ok = true;
  return fit;
}

} // namespace

double ScalingFunctionFit::log10_value(double x) const {
  return log10_amplitude - power * std::log10(x) - decay * x / kLn10;
}

bool JointCollapse::determined() const {
  if (!ok || nu_at_bound) return false;
  return std::none_of(w_c_at_bound.begin(), w_c_at_bound.end(), [](bool b) { return b; });
}

int JointCollapse::index_of(double rate) const {
  for (std::size_t i = 0; i < strain_rate.size(); ++i)
    if (std::abs(strain_rate[i] - rate) <= 1e-9 * std::max(1.0, std::abs(rate)))
      return static_cast<int>(i);
  return -1;
}

JointCollapse fit_joint_collapse(const std::vector<CollapseRate>& rates, const CollapseOptions& o) {
  JointCollapse out;
  out.nu_fixed = o.fixed_nu > 0;
  // The strain rates with times, and the widths they bring.
  std::vector<const CollapseRate*> used;
  for (const auto& r : rates) {
    const bool has_time = std::any_of(r.widths.begin(), r.widths.end(),
                                      [](const CollapseWidth& w) { return !w.times.empty(); });
    if (has_time && r.strain_rate > 0)
      used.push_back(&r);
    else
      out.left_out.push_back(r.strain_rate);
  }
  Geometry geo;
  for (const CollapseRate* r : used) {
    double top = -kInf;
    for (const auto& w : r->widths)
      if (!w.times.empty()) top = std::max(top, w.w);
    double span = o.w_c_span;
    if (o.w_c_limit > 0) span = std::min(span, o.w_c_limit - top);
    geo.rate.push_back(r->strain_rate), geo.log_rate.push_back(std::log10(r->strain_rate));
    geo.w_top.push_back(top), geo.span.push_back(std::max(span, 1e-6));
  }
  const std::size_t k = used.size();
  // The sample from the runs as they are, or resampled (bootstrap).
  auto make_sample = [&](std::mt19937_64* rng) {
    Sample s;
    auto pick = [&](std::size_t n) {
      std::vector<std::size_t> idx(n);
      std::uniform_int_distribution<std::size_t> u(0, n - 1);
      for (std::size_t i = 0; i < n; ++i)
        idx[i] = rng ? u(*rng) : i;
      return idx;
    };
    for (std::size_t r = 0; r < k; ++r)
      for (const auto& w : used[r]->widths) {
        if (!w.times.empty()) {
          std::vector<double> times;
          for (std::size_t i : pick(w.times.size()))
            times.push_back(w.times[i]);
          const TauStatistics st = tau_statistics(times);
          s.tau.push_back({r, w.w, st.tau_mean, log_sigma(times, st.tau_mean)});
          // χ_τ's σ: for exponential τ the variance's relative error is about 2/sqrt(n).
          if (times.size() >= 2 && st.chi_tau > 0)
            s.chi_tau.push_back(
                {r, w.w, st.chi_tau,
                 std::max(kMinSigma, 2 / std::sqrt(static_cast<double>(times.size())) / kLn10)});
        }
        if (w.chi_J_max > 0) {
          double chi = w.chi_J_max;
          const std::size_t M = w.ensemble ? w.ensemble->J_runs.size() : 0;
          if (rng && M > 0) {
            std::vector<std::vector<double>> runs;
            for (std::size_t i : pick(M))
              runs.push_back(w.ensemble->J_runs[i]);
            chi = ensemble_moments(w.ensemble->t, runs, chi_J_peak_window(*w.ensemble)).chi_J_max;
          }
          // The peak of a variance over n runs: relative error about sqrt(2/n).
          const double n = std::max<double>(2, static_cast<double>(M));
          if (chi > 0) s.chi_J.push_back({r, w.w, chi, std::sqrt(2 / n) / kLn10});
        }
      }
    return s;
  };
  const Sample data = make_sample(nullptr);
  const int nonlinear = static_cast<int>(k) + (out.nu_fixed ? 0 : 1);
  out.points = static_cast<int>(data.tau.size());
  out.dof = out.points - 4 - nonlinear;
  if (k < 2 || out.dof < 1) {
    out.note = "needs times at >= 2 strain rates and more points than the " +
               std::to_string(4 + nonlinear) + " parameters; has " + std::to_string(out.points) +
               " point" + (out.points == 1 ? "" : "s") + " from " + std::to_string(k) +
               " strain rate" + (k == 1 ? "" : "s");
    return out;
  }
  // Starts: each strain rate's own α = 1 line (1/⟨τ⟩ linear in w) where it has two widths, else
  // just above its largest width; ν at several values.
  std::vector<double> w_c0(k);
  for (std::size_t r = 0; r < k; ++r) {
    std::vector<std::pair<double, double>> pw; // (w, 1/⟨τ⟩)
    for (const Point& p : data.tau)
      if (p.rate == r) pw.emplace_back(p.w, 1 / p.value);
    double guess = geo.w_top[r] + 0.1 * geo.span[r];
    if (pw.size() >= 2) {
      std::sort(pw.begin(), pw.end());
      const auto& [w1, y1] = pw[pw.size() - 2];
      const auto& [w2, y2] = pw.back();
      if (y2 < y1 && w2 > w1) guess = w2 + y2 * (w2 - w1) / (y1 - y2);
    }
    w_c0[r] =
        std::clamp(guess, geo.w_top[r] + 0.01 * geo.span[r], geo.w_top[r] + 0.9 * geo.span[r]);
  }
  std::vector<std::pair<double, std::vector<double>>> starts;
  if (out.nu_fixed)
    starts.push_back({o.fixed_nu, w_c0});
  else
    for (double nu0 : {0.5, 1.0, 1.5, 2.5, 4.0})
      if (nu0 > o.nu_min && nu0 < o.nu_max) starts.push_back({nu0, w_c0});
  const TauFit best = fit_tau(geo, data.tau, o, starts);
  if (!best.ok) {
    out.note = "the τ fit found no finite χ²";
    return out;
  }
  out.ok = true;
  out.nu = best.nu, out.chi2 = best.chi2;
  for (std::size_t r = 0; r < k; ++r) {
    out.strain_rate.push_back(geo.rate[r]), out.w_c.push_back(best.w_c[r]);
    out.w_top.push_back(geo.w_top[r]);
    out.w_c_at_bound.push_back(best.w_c[r] - geo.w_top[r] < 1e-3 ||
                               geo.w_top[r] + geo.span[r] - best.w_c[r] < 1e-3);
  }
  out.nu_at_bound = !out.nu_fixed && (best.nu - o.nu_min < 1e-3 || o.nu_max - best.nu < 1e-3);
  out.f.ok = true, out.f.prefactor = best.c[0], out.f.log10_amplitude = best.c[1];
  out.f.power = best.c[2], out.f.decay = best.c[3], out.f.residual = best.rms;
  out.f.points = out.points;
  out.x_min = kInf, out.x_max = 0;
  for (const Point& p : data.tau) {
    const double x = (best.w_c[p.rate] - p.w) / std::pow(geo.rate[p.rate], best.nu);
    out.x_min = std::min(out.x_min, x), out.x_max = std::max(out.x_max, x);
  }
  {
    std::vector<std::pair<double, double>> ranges(k, {kInf, -kInf}); // log10 x per strain rate
    for (const Point& p : data.tau) {
      const double u = std::log10((best.w_c[p.rate] - p.w) / std::pow(geo.rate[p.rate], best.nu));
      ranges[p.rate].first = std::min(ranges[p.rate].first, u);
      ranges[p.rate].second = std::max(ranges[p.rate].second, u);
    }
    // Groups of strain rates whose ranges chain into one another, in order of x.
    std::vector<std::size_t> order(k);
    for (std::size_t r = 0; r < k; ++r)
      order[r] = r;
    std::sort(order.begin(), order.end(),
              [&](std::size_t x, std::size_t y) { return ranges[x].first < ranges[y].first; });
    std::vector<std::vector<std::size_t>> groups{{order[0]}};
    double reach = ranges[order[0]].second;
    for (std::size_t j = 1; j < k; ++j) {
      const std::size_t r = order[j];
      if (ranges[r].first > reach) groups.emplace_back();
      groups.back().push_back(r);
      reach = std::max(reach, ranges[r].second);
    }
    out.x_ranges_overlap = groups.size() == 1;
    for (const auto& group : groups) {
      std::string names;
      for (std::size_t r : group) {
        char rate[32];
        std::snprintf(rate, sizeof rate, "%g", geo.rate[r]);
        names += (names.empty() ? "" : ", ") + std::string(rate);
      }
      out.x_groups += (out.x_groups.empty() ? "" : " | ") + names;
    }
  }
  out.g = fit_scaling_function(geo, data.chi_tau, best.nu, best.w_c, -1, true, 2 * best.c[0]);
  out.h = fit_scaling_function(geo, data.chi_J, best.nu, best.w_c, +1, false, 0);

  // The bootstrap: the whole fit on resampled runs, started from the best fit.
  std::mt19937_64 rng(o.seed);
  std::vector<std::vector<double>> w_c_samples(k);
  std::vector<double> nu_s, zeta_s, alpha_s, beta_s, gamma_s, xi_s;
  for (int b = 0; b < o.bootstrap; ++b) {
    const Sample s = make_sample(&rng);
    const TauFit fit = fit_tau(geo, s.tau, o, {{best.nu, best.w_c}});
    if (!fit.ok) continue;
    ++out.bootstrap;
    for (std::size_t r = 0; r < k; ++r)
      w_c_samples[r].push_back(fit.w_c[r]);
    nu_s.push_back(fit.nu), zeta_s.push_back(fit.c[0]), alpha_s.push_back(fit.c[2]);
    const ScalingFunctionFit g =
        fit_scaling_function(geo, s.chi_tau, fit.nu, fit.w_c, -1, true, 2 * fit.c[0]);
    if (g.ok) beta_s.push_back(g.power);
    const ScalingFunctionFit h = fit_scaling_function(geo, s.chi_J, fit.nu, fit.w_c, +1, false, 0);
    if (h.ok) gamma_s.push_back(h.power), xi_s.push_back(h.prefactor);
  }
  for (std::size_t r = 0; r < k; ++r)
    out.w_c_error.push_back(sample_standard_deviation(w_c_samples[r]));
  out.nu_error = out.nu_fixed ? 0 : sample_standard_deviation(nu_s);
  out.f.prefactor_error = sample_standard_deviation(zeta_s);
  out.f.power_error = sample_standard_deviation(alpha_s);
  if (out.g.ok)
    out.g.power_error = sample_standard_deviation(beta_s),
    out.g.prefactor_error = 2 * out.f.prefactor_error;
  if (out.h.ok)
    out.h.power_error = sample_standard_deviation(gamma_s),
    out.h.prefactor_error = sample_standard_deviation(xi_s);
  std::string open;
  if (out.nu_at_bound) open += "ν is at its bound; ";
  for (std::size_t r = 0; r < k; ++r)
    if (out.w_c_at_bound[r]) {
      char rate[32];
      std::snprintf(rate, sizeof rate, "%g", geo.rate[r]);
      open += std::string("w_c at its bound for ε̇ = ") + rate + "; ";
    }
  if (!open.empty()) out.note = open.substr(0, open.size() - 2) + ": the data do not fix it";
  if (!out.x_ranges_overlap)
    out.note += std::string(out.note.empty() ? "" : "; ") +
                "the ranges of x fall apart into groups of strain rates (" + out.x_groups +
                "): within a group points collapse onto one another, between groups one f only "
                "joins the pieces end to end, a weaker test";
  return out;
}

EnsembleWidths collapse_widths(const EnsembleSummary& e, double w, bool in_tau_fit) {
  EnsembleWidths out;
  out.tau.w = out.t80.w = w;
  if (in_tau_fit)
    for (const auto& run : e.runs)
      if (run.transition.found) out.tau.times.push_back(run.transition.tau);
  out.tau.chi_J_max = e.chi_J_max;
  out.tau.ensemble = &e;
  for (const auto& run : e.runs)
    if (std::isfinite(run.transition.t_reach) && run.transition.t_reach > 0)
      out.t80.times.push_back(run.transition.t_reach);
  if (out.t80.times.size() != e.runs.size() || e.runs.empty()) out.t80.times.clear();
  return out;
}

double collapse_tau(const JointCollapse& c, std::size_t i, double w) {
  if (!c.ok || i >= c.w_c.size() || !(w < c.w_c[i])) return HUGE_VAL;
  const double rate = c.strain_rate[i];
  const double x = (c.w_c[i] - w) / std::pow(rate, c.nu);
  return std::pow(rate, -c.f.prefactor) * std::pow(10.0, c.f.log10_value(x));
}

StrainRateCollapses
fit_strain_rate_collapses(const std::vector<CollapseRate>& tau_rates,
                          const std::vector<CollapseRate>& t80_rates, double w_c_limit,
                          const std::function<std::vector<WidthRuns>(double)>& outcomes_of) {
  StrainRateCollapses out;
  CollapseOptions o;
  o.w_c_limit = w_c_limit;
  out.joint = fit_joint_collapse(tau_rates, o);
  o.fixed_nu = 1.5; // the paper's ν
  out.joint_paper_nu = fit_joint_collapse(tau_rates, o);
  o.fixed_nu = 0;
  out.joint_t80 = fit_joint_collapse(t80_rates, o);
  auto check = [&](const JointCollapse& c, const char* quantity) {
    std::vector<std::vector<FitContradiction>> flags;
    for (std::size_t i = 0; c.ok && i < c.strain_rate.size(); ++i)
      flags.push_back(check_fit_against_runs(
          c.w_c[i], c.w_c_error[i], [&](double w) { return collapse_tau(c, i, w); },
          outcomes_of(c.strain_rate[i]), 3, quantity));
    return flags;
  };
  out.joint_contradictions = check(out.joint, "⟨τ⟩");
  out.joint_t80_contradictions = check(out.joint_t80, "⟨t80⟩");
  return out;
}

} // namespace perigran::analysis
