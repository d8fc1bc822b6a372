#include "analysis/critical_width.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <set>

#include "analysis/flux_statistics.h"

namespace perigran::analysis {

double stokes_flux(double w, double a) {
  const double phi = 1.0 - w / (2.0 * a);
  return 3.0 * phi / (2.0 + phi * phi);
}

JumpEstimate jump_critical_width(const std::vector<double>& w, const std::vector<double>& J_st,
                                 double min_jump, double jammed_level) {
  JumpEstimate e;
  std::vector<std::size_t> order(w.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return w[a] < w[b]; });
  double largest = 0;
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const double below = J_st[order[k]], above = J_st[order[k + 1]];
    if (!(below >= jammed_level && above < jammed_level)) continue; // not out of jammed flow
    const double change = below - above;
    if (change > largest && w[order[k + 1]] > w[order[k]]) {
      largest = change;
      e.w_below = w[order[k]], e.w_above = w[order[k + 1]];
      e.J_below = J_st[order[k]], e.J_above = J_st[order[k + 1]];
    }
  }
  e.found = largest >= min_jump;
  return e;
}

LinearFit fit_linear(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& sigma) {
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
  if (x.size() > 2)
    scale = std::max(1.0, f.chi2 / static_cast<double>(x.size() - 2));
  else if (sigma.empty())
    scale = 0.0; // two points, no error bars: no error estimate
  f.slope_error = std::sqrt(scale / Stt);
  f.intercept_error = std::sqrt(scale * (1.0 / S + xm * xm / Stt));
  f.ok = true;
  return f;
}

PowerLawFit fit_tau_power_law(const std::vector<double>& w, const std::vector<double>& tau_mean,
                              const std::vector<double>& tau_error, double w_c_limit) {
  PowerLawFit fit;
  fit.points = static_cast<int>(w.size());
  if (w.size() < 4) {
    fit.note = "needs ⟨τ⟩ at >= 4 widths where every run had a transition; the sweep has " +
               std::to_string(w.size());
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
  double reach = std::max(0.5, w_max - w_min);
  if (w_c_limit > w_max) reach = std::min(reach, w_c_limit - w_max);
  const int trials = 4000;
  std::vector<double> trial_w, trial_chi2, trial_alpha;
  for (int k = 1; k <= trials; ++k) {
    const double wc = w_max + reach * k / trials;
    std::vector<double> log_distance;
    for (double wi : w)
      log_distance.push_back(std::log(wc - wi));
    const LinearFit line = fit_linear(log_distance, log_tau, sigma);
    trial_w.push_back(wc), trial_chi2.push_back(line.chi2), trial_alpha.push_back(-line.slope);
  }
  const std::size_t best =
      std::min_element(trial_chi2.begin(), trial_chi2.end()) - trial_chi2.begin();
  const double chi2_min = trial_chi2[best];
  const double threshold = chi2_min + std::max(1.0, chi2_min / static_cast<double>(w.size() - 3));
  double lo = trial_w[best], hi = trial_w[best], alpha_lo = trial_alpha[best],
         alpha_hi = trial_alpha[best];
  for (std::size_t k = 0; k < trial_w.size(); ++k)
    if (trial_chi2[k] <= threshold) {
      lo = std::min(lo, trial_w[k]), hi = std::max(hi, trial_w[k]);
      alpha_lo = std::min(alpha_lo, trial_alpha[k]), alpha_hi = std::max(alpha_hi, trial_alpha[k]);
    }
  fit.w_c = trial_w[best];
  fit.chi2 = chi2_min;
  fit.w_c_error = 0.5 * (hi - lo);
  fit.w_c_at_bound = best == 0 || best + 1 == trial_w.size();
  std::vector<double> log_distance;
  for (double wi : w)
    log_distance.push_back(std::log(fit.w_c - wi));
  const LinearFit line = fit_linear(log_distance, log_tau, sigma);
  fit.alpha = -line.slope;
  fit.amplitude = std::exp(line.intercept);
  const double spread = 0.5 * (alpha_hi - alpha_lo);
  fit.alpha_error = std::sqrt(line.slope_error * line.slope_error + spread * spread);
  fit.ok = true;
  if (fit.w_c_at_bound)
    fit.note = "the best w_c lies at the end of the trial range (" +
               std::to_string(trial_w.front()) + " to " + std::to_string(trial_w.back()) +
               "): the ⟨τ⟩ data do not fix w_c";
  return fit;
}

namespace {

// The regularized upper incomplete gamma function Q(s, x) (Numerical Recipes' gammq: the series
// below s + 1, the continued fraction above).
double gamma_q(double s, double x) {
  if (x <= 0) return 1;
  const double log_prefactor = -x + s * std::log(x) - std::lgamma(s);
  if (x < s + 1) {
    double term = 1 / s, sum = term;
    for (int n = 1; n < 500 && std::fabs(term) > 1e-15 * std::fabs(sum); ++n) {
      term *= x / (s + n);
      sum += term;
    }
    return std::max(0.0, 1 - sum * std::exp(log_prefactor));
  }
  const double tiny = 1e-300;
  double b = x + 1 - s, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - s);
    b += 2;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1) < 1e-15) break;
  }
  return std::exp(log_prefactor) * h;
}

} // namespace

std::string fit_quality_text(double chi2, int dof) {
  if (dof < 1 || !std::isfinite(chi2)) return "";
  char text[64];
  std::snprintf(text, sizeof text, "χ²/dof = %.3g (%d dof)", chi2 / dof, dof);
  std::string out = text;
  if (chi2_survival(chi2, dof) < 0.01)
    out += ": the form does not fit these widths within their errors, so w_c's error is "
           "statistical only and w_c moves with the widths fitted";
  return out;
}

double chi2_survival(double x, int dof) {
  if (dof <= 0) return 1;
  return gamma_q(0.5 * dof, 0.5 * x);
}

namespace {

struct MeanAndError {
  double mean = 0, error = 0;
};
MeanAndError mean_and_error(const std::vector<double>& v) {
  MeanAndError m;
  for (double x : v)
    m.mean += x;
  m.mean /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v)
    ss += (x - m.mean) * (x - m.mean);
  // Standard error of the mean; a single run gets a nominal 10 %.
  m.error = v.size() > 1 ? std::sqrt(ss / (static_cast<double>(v.size()) * (v.size() - 1)))
                         : 0.1 * m.mean;
  if (!(m.error > 0))
    m.error = 0.01 * std::abs(m.mean); // identical τ: a 1 % floor keeps the weights finite
  return m;
}

// α = 1: 1/⟨τ⟩ = (w_c − w)/A, weighted by σ(1/τ) = σ_τ/τ².
bool fit_inverse_tau(const std::vector<double>& w, const std::vector<MeanAndError>& tau,
                     double& w_c, double& amplitude, double* chi2 = nullptr) {
  std::vector<double> inverse, sigma;
  for (const auto& t : tau)
    inverse.push_back(1.0 / t.mean), sigma.push_back(t.error / (t.mean * t.mean));
  const LinearFit line = fit_linear(w, inverse, sigma);
  if (!line.ok || !(line.slope < 0)) return false;
  w_c = -line.intercept / line.slope;
  amplitude = -1.0 / line.slope;
  if (chi2) *chi2 = line.chi2;
  return std::isfinite(w_c);
}

} // namespace

DivergenceFit fit_tau_divergence(const std::vector<double>& w,
                                 const std::vector<std::vector<double>>& taus, int bootstrap,
                                 unsigned long long seed, double w_c_limit) {
  DivergenceFit fit;
  fit.points = static_cast<int>(w.size());
  std::vector<MeanAndError> tau;
  for (const auto& runs : taus) {
    if (runs.empty()) {
      fit.note = "a width without runs";
      return fit;
    }
    tau.push_back(mean_and_error(runs));
  }
  std::vector<double> means, errors;
  for (const auto& t : tau)
    means.push_back(t.mean), errors.push_back(t.error);
  const PowerLawFit free = fit_tau_power_law(w, means, errors, w_c_limit);
  fit.ok = free.ok;
  fit.note = free.note;
  fit.w_c = free.w_c, fit.alpha = free.alpha, fit.amplitude = free.amplitude,
  fit.w_c_at_bound = free.w_c_at_bound;
  if (free.ok) fit.chi2 = free.chi2;
  if (w.size() >= 3)
    fit.ok_alpha1 = fit_inverse_tau(w, tau, fit.w_c_alpha1, fit.amplitude_alpha1, &fit.chi2_alpha1);
  if (!fit.ok && !fit.ok_alpha1) return fit;
  // Bootstrap over runs.
  std::mt19937_64 rng(seed);
  std::vector<double> wc_free, alpha_free, wc_one;
  for (int b = 0; b < bootstrap; ++b) {
    std::vector<MeanAndError> resampled;
    for (const auto& runs : taus) {
      std::uniform_int_distribution<std::size_t> pick(0, runs.size() - 1);
      std::vector<double> sample;
      for (std::size_t k = 0; k < runs.size(); ++k)
        sample.push_back(runs[pick(rng)]);
      resampled.push_back(mean_and_error(sample));
    }
    std::vector<double> m, e;
    for (const auto& t : resampled)
      m.push_back(t.mean), e.push_back(t.error);
    if (fit.ok) {
      const PowerLawFit f = fit_tau_power_law(w, m, e, w_c_limit);
      if (f.ok && !f.w_c_at_bound)
        wc_free.push_back(f.w_c), alpha_free.push_back(f.alpha);
      else
        ++fit.bootstrap_at_bound;
    }
    double wc = 0, amplitude = 0;
    if (fit.ok_alpha1 && fit_inverse_tau(w, resampled, wc, amplitude)) wc_one.push_back(wc);
  }
  fit.bootstrap = bootstrap;
  fit.w_c_error = sample_standard_deviation(wc_free);
  fit.alpha_error = sample_standard_deviation(alpha_free);
  fit.w_c_alpha1_error = sample_standard_deviation(wc_one);
  return fit;
}

RunBracket bracket_from_runs(const std::vector<WidthRuns>& widths) {
  RunBracket b;
  std::vector<WidthRuns> sorted;
  for (const auto& x : widths)
    if (x.runs > 0) sorted.push_back(x);
  std::sort(sorted.begin(), sorted.end(),
            [](const WidthRuns& x, const WidthRuns& y) { return x.w < y.w; });
  for (const auto& x : sorted)
    if (x.jammed == 0) {
      b.has_upper = true, b.w_none_jammed = x.w, b.horizon = x.horizon;
      break;
    }
  for (const auto& x : sorted) {
    if (b.has_upper && x.w >= b.w_none_jammed) break;
    if (x.jammed == x.runs) b.has_lower = true, b.w_all_jammed = x.w;
  }
  return b;
}

namespace {
std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.5g", v);
  return text;
}
} // namespace

std::vector<FitContradiction> check_fit_against_runs(double w_c, double w_c_error,
                                                     const std::function<double(double)>& tau_of,
                                                     const std::vector<WidthRuns>& widths,
                                                     double factor, const char* quantity) {
  std::vector<FitContradiction> out;
  for (const auto& x : widths) {
    if (x.runs <= 0) continue;
    FitContradiction c;
    c.w = x.w, c.runs = x.runs, c.jammed = x.jammed, c.horizon = x.horizon;
    const std::string counts = std::to_string(x.jammed) + " of " + std::to_string(x.runs);
    if (x.w < w_c) {
      const double tau = tau_of(x.w);
      if (!(tau > 0) || !std::isfinite(tau)) continue;
      if (2 * x.jammed < x.runs && x.horizon >= factor * tau) {
        c.below = true, c.tau_predicted = tau;
        c.text = "w = " + short_number(x.w) + ": " + counts +
                 " runs jammed by t = " + short_number(x.horizon) +
                 ", though the fit (w_c = " + short_number(w_c) + ") predicts " + quantity + " ≈ " +
                 short_number(tau) + " there, " + short_number(x.horizon / tau) +
                 " × shorter than the horizon";
        out.push_back(c);
      }
    } else if (x.w > w_c + 2 * w_c_error && 2 * x.jammed >= x.runs) {
      c.below = false;
      c.text = "w = " + short_number(x.w) + ": " + counts +
               " runs jammed by t = " + short_number(x.horizon) +
               ", though w lies above the fit's w_c = " + short_number(w_c) +
               " (more than 2 errors), where the fit has no transition";
      out.push_back(c);
    }
  }
  return out;
}

std::string transition_finding(const std::vector<FitContradiction>& contradictions,
                               const RunBracket& bracket) {
  bool below = false;
  for (const auto& c : contradictions)
    below |= c.below;
  std::string where;
  if (bracket.has_lower && bracket.has_upper)
    where = " between w = " + short_number(bracket.w_all_jammed) + " (every run jammed) and " +
            short_number(bracket.w_none_jammed) +
            " (none jammed by t = " + short_number(bracket.horizon) + ")";
  if (below)
    return "a jump, not the fitted divergence: ⟨τ⟩ stays finite and then the runs stop jamming "
           "more abruptly than the fitted law allows" +
           where + "; w_c is bracketed by the runs, and the fit's w_c is not an answer";
  if (!contradictions.empty()) return "the fit's w_c is too low: runs above it jam" + where;
  return "consistent with a divergence of ⟨τ⟩ at the fitted w_c" + where;
}

} // namespace perigran::analysis
