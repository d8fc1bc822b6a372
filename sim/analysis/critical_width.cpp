#include "analysis/critical_width.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace perigran::analysis {

double stokes_flux(double w, double a) {
  const double phi = 1.0 - w / (2.0 * a);
  return 3.0 * phi / (2.0 + phi * phi);
}

JumpEstimate jump_critical_width(const std::vector<double>& w, const std::vector<double>& J_st, double min_jump) {
  JumpEstimate e;
  std::vector<std::size_t> order(w.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return w[a] < w[b]; });
  double largest = 0;
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const double change = std::abs(J_st[order[k + 1]] - J_st[order[k]]);
    if (change > largest && w[order[k + 1]] > w[order[k]]) {
      largest = change;
      e.w_below = w[order[k]], e.w_above = w[order[k + 1]];
      e.J_below = J_st[order[k]], e.J_above = J_st[order[k + 1]];
    }
  }
  e.found = largest >= min_jump;
  return e;
}

LinearFit fit_linear(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma) {
  LinearFit f;
  f.points = static_cast<int>(x.size());
  if (x.size() < 2) return f;
  double S = 0, Sx = 0, Sy = 0;
  std::vector<double> weight(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    weight[i] = sigma.empty() ? 1.0 : 1.0 / (sigma[i] * sigma[i]);
    S += weight[i], Sx += weight[i] * x[i], Sy += weight[i] * y[i];
  }
  const double xm = Sx / S;
  double Stt = 0, Sty = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double tcentred = x[i] - xm;
    Stt += weight[i] * tcentred * tcentred, Sty += weight[i] * tcentred * y[i];
  }
  if (!(Stt > 0)) return f;
  f.slope = Sty / Stt;
  f.intercept = (Sy - f.slope * Sx) / S;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - f.slope * x[i] - f.intercept;
    f.chi2 += weight[i] * r * r;
  }
  double scale = 1.0;
  if (x.size() > 2) scale = std::max(1.0, f.chi2 / static_cast<double>(x.size() - 2));
  else if (sigma.empty()) scale = 0.0; // two points, no error bars: no error estimate
  f.slope_error = std::sqrt(scale / Stt);
  f.intercept_error = std::sqrt(scale * (1.0 / S + xm * xm / Stt));
  f.ok = true;
  return f;
}

PowerLawFit fit_tau_power_law(const std::vector<double>& w, const std::vector<double>& tau_mean,
                              const std::vector<double>& tau_error) {
  PowerLawFit fit;
  fit.points = static_cast<int>(w.size());
  if (w.size() < 4) {
    fit.note = "needs ⟨τ⟩ at >= 4 widths where every run had a transition; the sweep has " + std::to_string(w.size());
    return fit;
  }
  const double w_max = *std::max_element(w.begin(), w.end());
  const double w_min = *std::min_element(w.begin(), w.end());
  std::vector<double> log_tau, sigma;
  for (std::size_t i = 0; i < w.size(); ++i) {
    log_tau.push_back(std::log(tau_mean[i]));
    // σ(log τ) = σ(τ)/τ; a floor of 2 % keeps one lucky point from dominating.
    sigma.push_back(std::max(0.02, tau_error[i] / tau_mean[i]));
  }
  // Trial w_c from just above the largest width to one span of the data (at least 0.5) beyond.
  const double reach = std::max(0.5, w_max - w_min);
  const int trials = 4000;
  std::vector<double> trial_w, trial_chi2, trial_alpha;
  for (int k = 1; k <= trials; ++k) {
    const double wc = w_max + reach * k / trials;
    std::vector<double> log_distance;
    for (double wi : w) log_distance.push_back(std::log(wc - wi));
    const LinearFit line = fit_linear(log_distance, log_tau, sigma);
    trial_w.push_back(wc), trial_chi2.push_back(line.chi2), trial_alpha.push_back(-line.slope);
  }
  const std::size_t best = std::min_element(trial_chi2.begin(), trial_chi2.end()) - trial_chi2.begin();
  const double chi2_min = trial_chi2[best];
  const double threshold = chi2_min + std::max(1.0, chi2_min / static_cast<double>(w.size() - 3));
  double lo = trial_w[best], hi = trial_w[best], alpha_lo = trial_alpha[best], alpha_hi = trial_alpha[best];
  for (std::size_t k = 0; k < trial_w.size(); ++k)
    if (trial_chi2[k] <= threshold) {
      lo = std::min(lo, trial_w[k]), hi = std::max(hi, trial_w[k]);
      alpha_lo = std::min(alpha_lo, trial_alpha[k]), alpha_hi = std::max(alpha_hi, trial_alpha[k]);
    }
  fit.w_c = trial_w[best];
  fit.w_c_error = 0.5 * (hi - lo);
  fit.w_c_at_bound = best == 0 || best + 1 == trial_w.size();
  std::vector<double> log_distance;
  for (double wi : w) log_distance.push_back(std::log(fit.w_c - wi));
  const LinearFit line = fit_linear(log_distance, log_tau, sigma);
  fit.alpha = -line.slope;
  fit.amplitude = std::exp(line.intercept);
  const double spread = 0.5 * (alpha_hi - alpha_lo);
  fit.alpha_error = std::sqrt(line.slope_error * line.slope_error + spread * spread);
  fit.ok = true;
  if (fit.w_c_at_bound)
    fit.note = "the best w_c lies at the end of the trial range (" + std::to_string(trial_w.front()) + " to " +
               std::to_string(trial_w.back()) + "): the ⟨τ⟩ data do not fix w_c";
  return fit;
}

} // namespace perigran::analysis
