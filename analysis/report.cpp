#include "analysis/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "analysis/kymograph.h"
#include "analysis/plots.h"

namespace perigran::analysis {

namespace fs = std::filesystem;

namespace {

std::string format(const char* pattern, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, v);
  return buffer;
}

// A table cell: the number, or "—" where it was not measured (NaN: no transition, one run, ...).
std::string cell(const char* pattern, double v) {
  return std::isfinite(v) ? format(pattern, v) : "—";
}

// "2.25 ± 0.05": the value to the uncertainty's second decimal at least.
std::string with_error(double value, double error) {
  if (!std::isfinite(value)) return "—";
  if (!std::isfinite(error)) return format("%.3f", value) + " ± —"; // no spread to estimate it
  int decimals = 2;
  if (error > 0 && std::isfinite(error))
    decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(error))) + 1, 2, 5);
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.*f ± %.*f", decimals, value, decimals, error);
  return buffer;
}

std::string series_name(const Series& s) {
  return "ε̇ = " + format("%g", s.strain_rate) + ", ρ̄ = " + format("%.3g", s.density) + ", " +
         s.initial;
}
std::string series_plot_name(const Series& s) {
  return "strain rate " + format("%g", s.strain_rate) + ", density " + format("%.3g", s.density) +
         ", " + s.initial;
}

// The legend's key to the dashed stretch after a run's jammed stop (no data of its own).
Curve stopped_jammed_key() {
  Curve key;
  // Grey long dashes: the τ fit lines are black short dashes, and must not read alike.
  key.color = 8, key.line_style = 3;
  key.label = "after a jammed stop: hold level";
  return key;
}

// Up to `count` indices spread evenly over a series' points.
std::vector<std::size_t> spread(const std::vector<std::size_t>& points, std::size_t count) {
  if (points.size() <= count) return points;
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < count; ++k)
    out.push_back(points[k * (points.size() - 1) / (count - 1)]);
  return out;
}

} // namespace

WidthRuns width_outcome(const EnsembleSummary& e) {
  WidthRuns x;
  x.w = e.parameters.w;
  x.runs = static_cast<int>(e.runs.size());
  for (const auto& r : e.runs)
    x.jammed += r.transition.status == TransitionStatus::found ||
                r.transition.status == TransitionStatus::startup || std::isfinite(r.t_stop);
  x.horizon = e.t.empty() ? 0 : e.t.back();
  return x;
}

double predicted_tau(const Series& s, double w) {
  const DivergenceFit& d = s.divergence;
  if (!(w < s.w_c)) return HUGE_VAL;
  if (s.w_c_source == "free α") return d.amplitude * std::pow(s.w_c - w, -d.alpha);
  return d.amplitude_alpha1 / (s.w_c - w);
}

namespace {

std::string bracket_text(const RunBracket& b) {
  if (b.has_lower && b.has_upper)
    return "between w = " + format("%g", b.w_all_jammed) + " (every run jammed) and " +
           format("%g", b.w_none_jammed) + " (no run jammed by t = " + format("%g", b.horizon) +
           ")";
  if (b.has_lower)
    return "above w = " + format("%g", b.w_all_jammed) +
           " (every run jammed there; no width where none did)";
  if (b.has_upper)
    return "below w = " + format("%g", b.w_none_jammed) +
           " (no run jammed by t = " + format("%g", b.horizon) + "; no width where every run did)";
  return "not bracketed (no width where every run jammed, none where none did)";
}

bool contradicted_below(const Series& s) {
  for (const auto& c : s.contradictions)
    if (c.below) return true;
  return false;
}

// The summary a user quotes, one line per result: w_c from the τ divergence (the fit the report
// stands by, then each fit), from the J_st jump, w_c' and the hysteresis, w_c(ε̇) and the
// collapses, with warnings where the runs are too short.
void write_summary_lines(Analysis& a) {
  if (a.primary < 0) {
    a.summary_lines.push_back("w_c: not estimated (the sweep has no series started from rest)");
  } else {
    const Series& s = a.series[a.primary];
    const DivergenceFit& d = s.divergence;
    // The line a user quotes: the w_c this report stands by (the free-α fit's, or the α = 1 fit's
    // when the data do not fix the free one), then each fit on a line of its own.
    if (!s.w_c_source.empty())
      a.summary_lines.push_back(
          "w_c (tau divergence) = " + with_error(s.w_c, s.w_c_error) + "  (" + s.w_c_source +
          " fit of ⟨τ⟩ ≈ A (w_c − w)^−α over " + std::to_string(d.points) +
          " widths; error: bootstrap over runs, " + std::to_string(d.bootstrap) + " resamples; " +
          series_name(s) + ")" +
          (contradicted_below(s) ? "  CONTRADICTED by the runs (flags below): not an answer" : ""));
    else
      a.summary_lines.push_back(
          "w_c (tau divergence): not fitted (" +
          (d.note.empty() ? std::string("no width where every run had a transition") : d.note) +
          ")");
    if (d.ok && !d.w_c_at_bound)
      a.summary_lines.push_back("free α: w_c = " + with_error(d.w_c, d.w_c_error) + ", alpha = " +
                                with_error(d.alpha, d.alpha_error) + "  (paper: α = 1)");
    else if (d.ok)
      a.summary_lines.push_back(
          "free α: not determined: the best w_c lies at the end of its range (" +
          format("%.3f", d.w_c) + ", α → " + format("%.2f", d.alpha) +
          "): ⟨τ⟩ grows faster than a power law with a nearby w_c");
    if (d.ok_alpha1)
      a.summary_lines.push_back(
          "w_c (tau divergence, alpha = 1) = " + with_error(d.w_c_alpha1, d.w_c_alpha1_error) +
          "  (1/⟨τ⟩ linear in w, the paper's α)");
    if (!s.w_c_source.empty())
      a.summary_lines.push_back("w_c used for w_c(ε̇) and the collapses: the " + s.w_c_source +
                                " fit's, per strain rate" +
                                (s.w_c_source != "α = 1" ? ""
                                 : d.ok ? " (the free fit's w_c is at the end of its range)"
                                        : " (too few widths for a free α: it needs 4)"));
    a.summary_lines.push_back("w_c (the runs' own bracket): " + bracket_text(s.run_bracket) +
                              "  (" + series_name(s) + ")");
    if (!s.finding.empty()) a.summary_lines.push_back("transition: " + s.finding);
    for (const auto& series : a.series)
      for (const auto& c : series.contradictions)
        a.summary_lines.push_back("flag: " + series_name(series) + ": the τ-divergence w_c " +
                                  with_error(series.w_c, series.w_c_error) +
                                  " contradicts the runs: " + c.text);
    for (const auto& series : a.series)
      for (const auto& c : series.contradictions_alpha1)
        a.summary_lines.push_back(
            "flag: " + series_name(series) + ": the α = 1 w_c " +
            with_error(series.divergence.w_c_alpha1, series.divergence.w_c_alpha1_error) +
            " contradicts the runs: " + c.text);
    for (const auto& series : a.series)
      if (series.largest_tau > 0 && 3 * series.largest_tau > series.t_max)
        a.summary_lines.push_back("warning: " + series_name(series) +
                                  ": runs to t = " + format("%g", series.t_max) +
                                  " are shorter than 3 × the largest ⟨τ⟩ in its fit (" +
                                  format("%.4g", series.largest_tau) +
                                  "); lengthen them (run.steps) so that no τ is cut off");
    if (s.jump.found)
      a.summary_lines.push_back(
          "w_c (J_st jump) = " + with_error(s.jump.w_c(), s.jump.uncertainty()) +
          "  (jump of J_st/J̃ between w = " + format("%g", s.jump.w_below) + " and " +
          format("%g", s.jump.w_above) + " in runs to t = " + format("%g", s.t_max) +
          "; it moves with the run length, " + series_name(s) + ")");
    else
      a.summary_lines.push_back("w_c (J_st jump): no jump of J_st/J̃ >= 0.25 out of jammed flow "
                                "(J_st/J̃ >= 0.8) between neighbouring widths of " +
                                series_name(s) + " in runs to t = " + format("%g", s.t_max));
    if (a.primary_comoving >= 0) {
      const Series& c = a.series[a.primary_comoving];
      if (c.jump.found) {
        a.summary_lines.push_back("w_c' = " + with_error(c.jump.w_c(), c.jump.uncertainty()) +
                                  "  (jump of J_st/J̃ between w = " + format("%g", c.jump.w_below) +
                                  " and " + format("%g", c.jump.w_above) + ", " + series_name(c) +
                                  ")");
        if (s.jump.found) {
          const double difference =
              c.jump.w_c() - s.jump.w_c(); // both from jumps, at the same run length
          const double error = std::hypot(c.jump.uncertainty(), s.jump.uncertainty());
          a.summary_lines.push_back("w_c' − w_c = " + with_error(difference, error) +
                                    (difference > error
                                         ? "  (hysteresis: w_c' > w_c)"
                                         : "  (no hysteresis resolved at this spacing of w)"));
        }
      } else {
        a.summary_lines.push_back("w_c': no jump of J_st/J̃ >= 0.25 out of jammed flow (J_st/J̃ >= "
                                  "0.8) between neighbouring widths of " +
                                  series_name(c));
      }
    }
    if (a.w_c_divergence_vs_strain_rate.ok)
      a.summary_lines.push_back("w_c(ε̇) (tau divergence) = (" +
                                with_error(a.w_c_divergence_vs_strain_rate.slope,
                                           a.w_c_divergence_vs_strain_rate.slope_error) +
                                ") ε̇ + (" +
                                with_error(a.w_c_divergence_vs_strain_rate.intercept,
                                           a.w_c_divergence_vs_strain_rate.intercept_error) +
                                ") over " + std::to_string(a.w_c_divergence_vs_strain_rate.points) +
                                " strain rates; with the paper's slope −3.75: w_max = " +
                                with_error(a.w_max_paper_slope, a.w_max_paper_slope_error));
    auto collapse_line = [&](const char* what, const CollapseFit& c, const char* exponent,
                             double paper) {
      if (c.ok)
        a.summary_lines.push_back(std::string(what) + ": " + exponent + " = " +
                                  format("%.2f", c.kappa) + " (paper " + format("%g", paper) +
                                  "), ν = " + format("%.2f", c.nu) + " (paper 1.5), rms " +
                                  format("%.3f", c.residual) + " decades");
      else
        a.summary_lines.push_back(std::string(what) + ": not fitted (" + c.note + ")");
    };
    collapse_line("collapse of τ ε̇^ζ", a.tau_collapse, "ζ", PaperExponents::zeta);
    collapse_line("collapse of χ_τ ε̇^2ζ", a.chi_tau_collapse, "2ζ", 2 * PaperExponents::zeta);
    collapse_line("collapse of χ_J^max ε̇^−ξ", a.chi_J_collapse, "−ξ", -PaperExponents::xi);
    if (a.w_c_vs_strain_rate.ok)
      a.summary_lines.push_back(
          "w_c(ε̇) (J_st jump) = (" +
          with_error(a.w_c_vs_strain_rate.slope, a.w_c_vs_strain_rate.slope_error) + ") ε̇ + (" +
          with_error(a.w_c_vs_strain_rate.intercept, a.w_c_vs_strain_rate.intercept_error) +
          ")  over " + std::to_string(a.w_c_vs_strain_rate.points) + " strain rates");
  }
}

// The sweep's points grouped into series: one per (strain rate, density, initial condition).
void group_into_series(const SweepResults& results, Analysis& a) {
  std::map<std::tuple<long long, long long, std::string>, std::size_t> index;
  for (std::size_t p = 0; p < results.points.size(); ++p) {
    const auto& par = results.points[p].parameters;
    const auto key = std::make_tuple(std::llround(par.strain_rate * 1e9),
                                     std::llround(par.density * 1e9), par.initial);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, a.series.size()).first;
      Series s;
      s.strain_rate = par.strain_rate, s.density = par.density, s.initial = par.initial;
      a.series.push_back(s);
    }
    a.series[it->second].points.push_back(p);
  }
}

// One series: its points in order of w, the J_st jump, and for a rest start the τ divergence
// over the widths where every run (or at least 3/4, the others jammed in the start-up) had its
// transition.
void fit_series(const SweepResults& results, Series& s) {
  std::sort(s.points.begin(), s.points.end(), [&](std::size_t x, std::size_t y) {
    return results.points[x].parameters.w < results.points[y].parameters.w;
  });
  std::vector<double> w, J;
  for (std::size_t p : s.points)
    w.push_back(results.points[p].parameters.w), J.push_back(results.points[p].J_st_mean);
  s.jump = jump_critical_width(w, J);
  for (std::size_t p : s.points)
    if (!results.points[p].t.empty()) s.t_max = std::max(s.t_max, results.points[p].t.back());
  if (s.initial != "rest") return;
  // τ divergence: every run of a width must have had its transition.
  std::vector<double> dw;
  std::vector<std::vector<double>> taus;
  for (std::size_t p : s.points) {
    const auto& e = results.points[p];
    int counts[5] = {0, 0, 0, 0, 0};
    std::vector<double> found;
    for (const auto& r : e.runs) {
      ++counts[std::clamp(static_cast<int>(r.transition.status), 0, 4)];
      if (r.transition.found) found.push_back(r.transition.tau);
    }
    const int M = static_cast<int>(e.runs.size());
    const std::string at = "w = " + format("%g", e.parameters.w) + ": ";
    if (M == 0) continue;
    const int found_runs = counts[static_cast<int>(TransitionStatus::found)];
    const int startup_runs = counts[static_cast<int>(TransitionStatus::startup)];
    // A width enters the fit when every run had its transition, or when at least 3/4 did and
    // the others jammed during the start-up (their τ is below a bound and left out: ⟨τ⟩ is then
    // a slight overestimate, said in the report). A run with no transition within the run has
    // τ beyond it, which no mean can hold.
    if (found_runs == M || (4 * found_runs >= 3 * M && found_runs + startup_runs == M)) {
      s.divergence_points.push_back(p);
      dw.push_back(e.parameters.w), taus.push_back(found);
      s.largest_tau = std::max(s.largest_tau, e.tau.tau_mean);
      if (startup_runs)
        s.included_with_startup.push_back(
            at + std::to_string(startup_runs) + " of " + std::to_string(M) +
            " runs jammed during the start-up; ⟨τ⟩ is over the other " +
            std::to_string(found_runs));
    } else if (startup_runs > 0 && found_runs + startup_runs == M) {
      s.excluded.push_back(at + std::to_string(startup_runs) + " of " + std::to_string(M) +
                           " runs jammed during the start-up (no gentle stretch to time τ from)");
    } else if (found_runs > 0) {
      s.excluded.push_back(at + std::to_string(M - found_runs - startup_runs) + " of " +
                           std::to_string(M) +
                           " runs had no transition by t = " + format("%g", s.t_max) +
                           " (their τ lies beyond the run; ⟨τ⟩ would be biased low)");
    }
  }
  const double two_a = s.points.empty() ? 0 : 2 * results.points[s.points.front()].parameters.a;
  s.divergence = fit_tau_divergence(dw, taus, 200, 1, two_a);
  if (s.divergence.ok && !s.divergence.w_c_at_bound)
    s.w_c = s.divergence.w_c, s.w_c_error = s.divergence.w_c_error, s.w_c_source = "free α";
  else if (s.divergence.ok_alpha1)
    s.w_c = s.divergence.w_c_alpha1, s.w_c_error = s.divergence.w_c_alpha1_error,
    s.w_c_source = "α = 1";
  // The w_c against every width of the series: a fit is only an answer if the runs agree.
  for (std::size_t p : s.points)
    s.outcomes.push_back(width_outcome(results.points[p]));
  s.run_bracket = bracket_from_runs(s.outcomes);
  if (!s.w_c_source.empty()) {
    s.contradictions = check_fit_against_runs(
        s.w_c, s.w_c_error, [&](double w) { return predicted_tau(s, w); }, s.outcomes);
    s.finding = transition_finding(s.contradictions, s.run_bracket);
  }
  const DivergenceFit& d = s.divergence;
  if (d.ok_alpha1 && s.w_c_source != "α = 1")
    s.contradictions_alpha1 = check_fit_against_runs(
        d.w_c_alpha1, d.w_c_alpha1_error,
        [&](double w) {
          return w < d.w_c_alpha1 ? d.amplitude_alpha1 / (d.w_c_alpha1 - w) : HUGE_VAL;
        },
        s.outcomes);
}

// The primary series: rest start, most widths, then nearest ε̇ = 0.183 and ρ̄ = 0.296 (the
// paper's); and the comoving series at its strain rate and density, if any.
void choose_primary(Analysis& a) {
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    const Series& s = a.series[k];
    if (s.initial != "rest") continue;
    if (a.primary < 0) {
      a.primary = static_cast<int>(k);
      continue;
    }
    const Series& best = a.series[a.primary];
    auto distance = [](const Series& x) {
      return std::abs(x.strain_rate - 0.183) + std::abs(x.density - 0.296);
    };
    if (s.points.size() > best.points.size() ||
        (s.points.size() == best.points.size() && distance(s) < distance(best)))
      a.primary = static_cast<int>(k);
  }
  if (a.primary >= 0) {
    const Series& primary = a.series[a.primary];
    for (std::size_t k = 0; k < a.series.size(); ++k) {
      const Series& s = a.series[k];
      if (s.initial == "comoving" && std::abs(s.strain_rate - primary.strain_rate) < 1e-9 &&
          std::abs(s.density - primary.density) < 1e-9)
        a.primary_comoving = static_cast<int>(k);
    }
  }
}

// w_c from the J_st jump against ε̇ (rest starts at the primary's density) and against ρ̄ (at the
// primary's ε̇).
void fit_jump_widths(Analysis& a) {
  if (a.primary >= 0) {
    const Series& primary = a.series[a.primary];
    std::vector<double> x, y;
    for (const auto& s : a.series) {
      if (s.initial != "rest" || !s.jump.found) continue;
      if (std::abs(s.density - primary.density) < 1e-9) {
        a.w_c_by_strain_rate.emplace_back(s.strain_rate, s.jump.w_c());
        x.push_back(s.strain_rate), y.push_back(s.jump.w_c());
      }
      if (std::abs(s.strain_rate - primary.strain_rate) < 1e-9)
        a.w_c_by_density.emplace_back(s.density, s.jump.w_c());
    }
    std::sort(a.w_c_by_strain_rate.begin(), a.w_c_by_strain_rate.end());
    std::sort(a.w_c_by_density.begin(), a.w_c_by_density.end());
    if (x.size() >= 2) a.w_c_vs_strain_rate = fit_linear(x, y);
  }
}

// w_c(ε̇) from the τ divergence, and the data collapses of τ, χ_τ and χ_J^max, at the primary's
// density.
void fit_divergence_widths_and_collapses(const SweepResults& results, Analysis& a) {
  if (a.primary >= 0) {
    const Series& primary = a.series[a.primary];
    std::vector<double> x, y, sigma;
    std::vector<CollapsePoint> tau_points, chi_tau_points, chi_J_points;
    for (const auto& s : a.series) {
      if (s.initial != "rest" || std::abs(s.density - primary.density) > 1e-9 ||
          s.w_c_source.empty())
        continue;
      const double wc = s.w_c;
      const double err = s.w_c_error > 0 ? s.w_c_error : 0.01;
      a.w_c_divergence_by_strain_rate.push_back({s.strain_rate, wc, s.w_c_error, s.w_c_source});
      x.push_back(s.strain_rate), y.push_back(wc), sigma.push_back(err);
      for (std::size_t p : s.divergence_points) {
        const auto& e = results.points[p];
        if (!(wc > e.parameters.w)) continue;
        tau_points.push_back({s.strain_rate, wc - e.parameters.w, e.tau.tau_mean});
        if (e.tau.chi_tau > 0)
          chi_tau_points.push_back({s.strain_rate, wc - e.parameters.w, e.tau.chi_tau});
      }
      for (std::size_t p : s.points) { // χ_J^max is defined at every width below w_c
        const auto& e = results.points[p];
        if (wc > e.parameters.w && e.chi_J_max > 0)
          chi_J_points.push_back({s.strain_rate, wc - e.parameters.w, e.chi_J_max});
      }
    }
    std::sort(a.w_c_divergence_by_strain_rate.begin(), a.w_c_divergence_by_strain_rate.end());
    if (x.size() >= 2) a.w_c_divergence_vs_strain_rate = fit_linear(x, y, sigma);
    if (!x.empty()) {
      // The paper's slope, −3.75: w_max is the weighted mean of w_c + 3.75 ε̇.
      double S = 0, Sy = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        S += 1 / (sigma[i] * sigma[i]), Sy += (y[i] + 3.75 * x[i]) / (sigma[i] * sigma[i]);
      a.w_max_paper_slope = Sy / S, a.w_max_paper_slope_error = std::sqrt(1 / S);
    }
    a.tau_collapse = fit_collapse(tau_points);
    const double nu = a.tau_collapse.ok ? a.tau_collapse.nu : PaperExponents::nu;
    a.chi_tau_collapse = fit_collapse(chi_tau_points, nu);
    a.chi_J_collapse = fit_collapse(chi_J_points, nu);
    // A sweep of one strain rate cannot fix a strain-rate exponent, whatever its points: say so
    // rather than count the points that a missing τ-divergence fit left out.
    std::set<long long> rates;
    for (const auto& s : a.series)
      if (s.initial == "rest" && std::abs(s.density - primary.density) <= 1e-9)
        rates.insert(std::llround(s.strain_rate * 1e9));
    if (rates.size() < 2) {
      const std::string why = "the strain-rate exponents need at least two strain rates; "
                              "this sweep has one (ε̇ = " +
                              format("%g", primary.strain_rate) + ")";
      for (CollapseFit* c : {&a.tau_collapse, &a.chi_tau_collapse, &a.chi_J_collapse})
        if (!c->ok) c->note = why;
    }
  }
}

} // namespace

Analysis analyze_results(const SweepResults& results) {
  Analysis a;
  group_into_series(results, a);
  for (auto& s : a.series)
    fit_series(results, s);
  choose_primary(a);
  fit_jump_widths(a);
  fit_divergence_widths_and_collapses(results, a);
  write_summary_lines(a);
  return a;
}

namespace {

// What the report's figures share: the sweep, its analysis, where the figures go and what was
// written or noted; one method per figure (or family of figures), each named after what it draws.
struct ReportPlots {
  const SweepResults& r;
  const Analysis& a;
  fs::path plots;
  std::vector<std::string>& written;
  std::vector<std::string>& notes;
  const Series* primary = nullptr; // the series the single-series figures show
  std::vector<std::size_t> shown;  // its points, at most six, spread over w

  void save(const Figure& f, const std::string& name) {
    try {
      save_png(f, (plots / name).string());
      written.push_back(name);
    } catch (const std::runtime_error& e) {
      notes.push_back(std::string(e.what()));
    }
  }

  // Fig. 2 (c): J/J̃(t) of the first run at several w, with its τ lines
  // "per width", or "at 6 of 11 widths" when the figure draws an even spread of them only.
  std::string widths_shown() const {
    if (shown.size() == primary->points.size()) return "per width";
    return "at " + std::to_string(shown.size()) + " of " + std::to_string(primary->points.size()) +
           " widths";
  }

  // A figure of the primary series against t.
  Figure over_time(const std::string& title, const std::string& y_label) const {
    Figure f;
    f.title = title + " " + widths_shown();
    f.subtitle = series_plot_name(*primary);
    f.x_label = "t  [(m/k)#u1/2#d]";
    f.y_label = y_label;
    return f;
  }

  void flux_vs_time() {
    Figure f = over_time("Flow rate, first run", "J / J̃");
    bool any_stopped = false;
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const auto& e = r.points[shown[k]];
      if (e.J_runs.empty()) continue;
      Curve c;
      c.x = e.t, c.y = e.J_runs[0], c.color = palette_color(k);
      c.label = "w = " + format("%g", e.parameters.w);
      if (!e.runs.empty() && std::isfinite(e.runs[0].t_stop))
        c.measured_until = e.runs[0].t_stop, any_stopped = true;
      f.curves.push_back(c);
      const auto& tr = e.runs[0].transition;
      if (!tr.found) continue;
      for (const Line* line : {&tr.gentle, &tr.steep}) {
        // Each line drawn over its fit window and on to τ, where the two cross.
        const double t0 = std::min(line->t_begin, tr.tau), t1 = std::max(line->t_end, tr.tau);
        Curve l;
        l.x = {t0, t1}, l.y = {line->at(t0), line->at(t1)};
        l.color = 1, l.line_style = 2;
        if (line == &tr.gentle && k == 0) l.label = "τ fit lines";
        f.curves.push_back(l);
      }
    }
    if (any_stopped) f.curves.push_back(stopped_jammed_key());
    f.y_min = -0.2, f.y_max = 1.3;
    save(f, "flux_vs_time.png");
  }

  // Figs. 5a, 6a: J_st/J̃ against w for every series, with the Stokes curve
  void stationary_flux() {
    Figure f;
    f.title = "Stationary flow rate";
    f.x_label = "w";
    f.y_label = "J#dst#u / J̃";
    double w_lo = 1e9, w_hi = -1e9, tube_a = 1.5;
    for (std::size_t k = 0; k < a.series.size(); ++k) {
      const Series& s = a.series[k];
      Curve c;
      for (std::size_t p : s.points) {
        c.x.push_back(r.points[p].parameters.w), c.y.push_back(r.points[p].J_st_mean);
        c.y_error.push_back(std::isfinite(r.points[p].J_st_sem) ? r.points[p].J_st_sem : 0.0);
        w_lo = std::min(w_lo, c.x.back()), w_hi = std::max(w_hi, c.x.back());
        tube_a = r.points[p].parameters.a;
      }
      c.points = true, c.symbol = s.initial == "rest" ? 1 : 2, c.color = palette_color(k);
      c.label = series_plot_name(s);
      f.curves.push_back(c);
    }
    Curve stokes;
    for (int i = 0; i <= 100; ++i) {
      const double w = w_lo - 0.1 + (w_hi - w_lo + 0.2) * i / 100.0;
      if (w <= 0 || w >= 2 * tube_a) continue;
      stokes.x.push_back(w), stokes.y.push_back(stokes_flux(w, tube_a));
    }
    stokes.color = 1, stokes.line_style = 2, stokes.label = "Stokes flow 3φ/(2 + φ#u2#d)";
    f.curves.push_back(stokes);
    f.y_min = -0.1, f.y_max = 1.35;
    save(f, "J_st_vs_w.png");
  }

  // Figs. 3 (a)–(d) and 7 (b): τ, χ_τ and χ_J^max against w_c − w per strain rate, and their
  // collapses against x = (w_c − w)/ε̇^ν with the exponents fitted and at the paper's values.
  void transition_scaling() {
    struct Quantity {
      const char* file;
      const char* label;  // axis label of Q
      const char* scaled; // axis label of Q ε̇^κ
      double paper_kappa; // ζ, 2ζ, −ξ
      double paper_slope; // the paper's power law of the scaling function: −α, −β, −γ
      const CollapseFit* fitted;
    };
    const Quantity quantities[] = {
        {"tau", "⟨τ⟩", "⟨τ⟩ ε̇#uζ#d", PaperExponents::zeta, -PaperExponents::alpha, &a.tau_collapse},
        {"chi_tau", "χ#dτ#u", "χ#dτ#u ε̇#u2ζ#d", 2 * PaperExponents::zeta, -PaperExponents::beta,
         &a.chi_tau_collapse},
        {"chi_J_max", "χ#dJ#u#umax#d", "χ#dJ#u#umax#d ε̇#u−ξ#d", -PaperExponents::xi,
         -PaperExponents::gamma, &a.chi_J_collapse},
    };
    auto value_of = [&](const EnsembleSummary& e, int q) {
      return q == 0 ? e.tau.tau_mean : q == 1 ? e.tau.chi_tau : e.chi_J_max;
    };
    for (int q = 0; q < 3; ++q) {
      const Quantity& Q = quantities[q];
      Figure raw;
      raw.log_x = raw.log_y = true;
      raw.x_label = "w#dc#u − w  (w#dc#u from the τ divergence of each strain rate)";
      raw.y_label = Q.label;
      raw.title = std::string(Q.label) + " against the distance from w#dc#u";
      Figure collapse[2];
      for (int variant = 0; variant < 2; ++variant) {
        const bool paper = variant == 0;
        const double nu = paper ? PaperExponents::nu : Q.fitted->nu;
        const double kappa = paper ? Q.paper_kappa : Q.fitted->kappa;
        Figure& f = collapse[variant];
        f.log_x = f.log_y = true;
        f.x_label = "x = (w#dc#u − w) / ε̇#uν#d";
        f.y_label = Q.scaled;
        f.title = std::string(paper ? "Paper's exponents: " : "Fitted exponents: ") +
                  "ν = " + format("%.2f", nu) + ", κ = " + format("%.2f", kappa);
      }
      int k = 0;
      double x_lo = 1e300, x_hi = 0, y_at_lo = 0;
      for (const auto& s : a.series) {
        if (s.initial != "rest" || s.w_c_source.empty()) continue;
        const double wc = s.w_c;
        Curve c, scaled[2];
        const auto& members = q == 2 ? s.points : s.divergence_points;
        for (std::size_t p : members) {
          const auto& e = r.points[p];
          const double value = value_of(e, q);
          if (!(wc > e.parameters.w) || !(value > 0)) continue;
          c.x.push_back(wc - e.parameters.w), c.y.push_back(value);
          for (int variant = 0; variant < 2; ++variant) {
            const double nu = variant == 0 ? PaperExponents::nu : quantities[q].fitted->nu;
            const double kappa = variant == 0 ? Q.paper_kappa : quantities[q].fitted->kappa;
            const double x = (wc - e.parameters.w) / std::pow(s.strain_rate, nu);
            scaled[variant].x.push_back(x),
                scaled[variant].y.push_back(value * std::pow(s.strain_rate, kappa));
            if (variant == 0 && x < x_lo) x_lo = x, y_at_lo = scaled[0].y.back();
            if (variant == 0) x_hi = std::max(x_hi, x);
          }
        }
        if (c.x.empty()) continue;
        c.points = true, c.line = false, c.color = palette_color(k), c.symbol = 1 + k % 4;
        c.label = "ε̇ = " + format("%g", s.strain_rate) + ", ρ̄ = " + format("%.3g", s.density);
        raw.curves.push_back(c);
        for (int variant = 0; variant < 2; ++variant) {
          scaled[variant].points = true, scaled[variant].line = false;
          scaled[variant].color = c.color, scaled[variant].symbol = c.symbol,
          scaled[variant].label = c.label;
          if (variant == 1 && !Q.fitted->ok) continue;
          collapse[variant].curves.push_back(scaled[variant]);
        }
        if (q == 0) { // the fitted power law of each strain rate
          Curve fit;
          const double lo = *std::min_element(c.x.begin(), c.x.end()),
                       hi = *std::max_element(c.x.begin(), c.x.end());
          for (int i = 0; i <= 20; ++i) {
            const double d = lo * std::pow(hi / lo, i / 20.0);
            const bool free = s.w_c_source == "free α";
            fit.x.push_back(d);
            fit.y.push_back(free ? s.divergence.amplitude * std::pow(d, -s.divergence.alpha)
                                 : s.divergence.amplitude_alpha1 / d);
          }
          fit.color = c.color, fit.line_style = 2;
          fit.label = s.w_c_source == "free α"
                          ? "A (w#dc#u − w)#u−α#d, α = " + format("%.2f", s.divergence.alpha)
                          : std::string("A / (w#dc#u − w)  (α = 1)");
          raw.curves.push_back(fit);
        }
        ++k;
      }
      if (raw.curves.empty()) {
        notes.push_back(
            std::string(Q.file) +
            "_vs_distance.png and the scaling plots: no rest series with a τ-divergence fit");
        continue;
      }
      save(raw, std::string(Q.file) + "_vs_distance.png");
      // A guide with the paper's power law of the scaling function, through the leftmost point.
      if (x_hi > x_lo && x_lo > 0) {
        Curve guide;
        for (int i = 0; i <= 10; ++i) {
          const double x = x_lo * std::pow(x_hi / x_lo, i / 10.0);
          guide.x.push_back(x), guide.y.push_back(y_at_lo * std::pow(x / x_lo, Q.paper_slope));
        }
        guide.color = 1, guide.line_style = 2,
        guide.label = "x#u" + format("%g", Q.paper_slope) + "#d (paper)";
        collapse[0].curves.push_back(guide);
      }
      save(collapse[0], std::string(Q.file) + "_scaling_paper.png");
      if (Q.fitted->ok && !collapse[1].curves.empty())
        save(collapse[1], std::string(Q.file) + "_scaling_fitted.png");
      else
        notes.push_back(std::string(Q.file) + "_scaling_fitted.png: " + Q.fitted->note);
    }
  }

  // Fig. 4 (b): w_c against ε̇ from the τ divergence, a fitted line and the paper's line
  void critical_width_vs_strain_rate() {
    Figure f;
    f.title = "Critical width against the strain rate (τ divergence)";
    f.x_label = "ε̇";
    f.y_label = "w#dc#u";
    Curve c;
    for (const auto& p : a.w_c_divergence_by_strain_rate)
      c.x.push_back(p.strain_rate), c.y.push_back(p.w_c), c.y_error.push_back(p.error);
    c.points = true, c.line = false, c.color = 2, c.label = "perigran, τ divergence";
    if (c.x.size() == 1) {
      // One point is no line: the figure would have a made-up ε̇ axis around it (−0.2 to 0.6)
      // and w_c ticks that repeat; the report's table has the number.
      notes.push_back("w_c_vs_strain_rate.png: not drawn, the sweep has w_c (τ divergence) at one "
                      "strain rate (ε̇ = " +
                      format("%g", c.x[0]) + "); it needs two or more");
      return;
    }
    if (!c.x.empty()) {
      f.curves.push_back(c);
      const double lo = 0, hi = std::max(0.4, *std::max_element(c.x.begin(), c.x.end()) * 1.1);
      f.x_min = lo, f.x_max = hi; // ε̇ > 0: from 0, where the line is extrapolated to
      if (a.w_c_divergence_vs_strain_rate.ok) {
        const auto& line = a.w_c_divergence_vs_strain_rate;
        Curve l;
        l.x = {lo, hi}, l.y = {line.intercept + line.slope * lo, line.intercept + line.slope * hi};
        l.color = 2, l.line_style = 2,
        l.label = "fit: " + format("%.2f", line.slope) + " ε̇ + " + format("%.3f", line.intercept);
        f.curves.push_back(l);
        Curve p;
        p.x = {lo, hi}, p.y = {a.w_max_paper_slope - 3.75 * lo, a.w_max_paper_slope - 3.75 * hi};
        p.color = 1, p.line_style = 3,
        p.label = "paper's slope: −3.75 ε̇ + " + format("%.3f", a.w_max_paper_slope);
        f.curves.push_back(p);
      }
      save(f, "w_c_vs_strain_rate.png");
    } else {
      notes.push_back("w_c_vs_strain_rate.png: no rest series with a τ-divergence fit");
    }
  }

  // Fig. 7 (a): χ_J(t) for several w
  void chi_J_vs_time() {
    Figure f =
        over_time("Second moment of the flow rate", "χ#dJ#u = (⟨J#u2#d⟩ − ⟨J⟩#u2#d) / J̃#u2#d");
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const auto& e = r.points[shown[k]];
      Curve c;
      c.x = e.t, c.y = e.chi_J, c.color = palette_color(k);
      c.label =
          "w = " + format("%g", e.parameters.w) + " (" + std::to_string(e.runs.size()) + " runs)";
      f.curves.push_back(c);
    }
    save(f, "chi_J_vs_time.png");
  }

  // Fig. 4 (c): hysteresis loop
  void hysteresis() {
    Figure f;
    f.title = "Hysteresis (" + format("strain rate %g", primary->strain_rate) +
              format(", density %.3g)", primary->density);
    f.x_label = "w";
    f.y_label = "J#dst#u / J̃";
    for (int k : {a.primary, a.primary_comoving}) {
      if (k < 0) continue;
      const Series& s = a.series[k];
      Curve c;
      for (std::size_t p : s.points) {
        c.x.push_back(r.points[p].parameters.w), c.y.push_back(r.points[p].J_st_mean);
        c.y_error.push_back(std::isfinite(r.points[p].J_st_sem) ? r.points[p].J_st_sem : 0.0);
      }
      c.points = true;
      c.symbol = s.initial == "rest" ? 1 : 2;
      c.color = s.initial == "rest" ? 2 : 3;
      c.label = s.initial == "rest" ? "from rest, J(0) = 0" : "comoving, J(0) = J̃";
      f.curves.push_back(c);
    }
    if (a.primary_comoving < 0)
      notes.push_back(
          "hysteresis.png: the sweep has no comoving series, so it shows the rest start only");
    f.y_min = -0.1, f.y_max = 1.3;
    if (!f.curves.empty()) save(f, "hysteresis.png");
  }
};

void plot_all(const SweepResults& r, const Analysis& a, const fs::path& plots,
              std::vector<std::string>& written, std::vector<std::string>& notes) {
  fs::create_directories(plots);
  ReportPlots p{r, a, plots, written, notes, nullptr, {}};
  p.primary = a.primary >= 0 ? &a.series[a.primary] : (a.series.empty() ? nullptr : &a.series[0]);
  if (!p.primary) return;
  p.shown = spread(p.primary->points, 6);
  p.flux_vs_time();
  p.stationary_flux();
  p.transition_scaling();
  p.critical_width_vs_strain_rate();
  p.chi_J_vs_time();
  p.hysteresis();
}

// One space–time diagram per point, of its first run in the wave frame (where a plug is a
// vertical band); points whose runs are elsewhere (a collected, sharded sweep) or lack /fields
// get a note instead.
void kymograph_per_point(const SweepResults& r, const std::string& dir, const fs::path& plots,
                         std::vector<std::string>& written, std::vector<std::string>& notes) {
  KymographOptions o;
  o.frame = KymographFrame::wave;
  std::size_t missing = 0;
  for (std::size_t p = 0; p < r.points.size(); ++p) {
    const fs::path run = fs::path(SweepPlan::run_directory(dir, p, 0)) / "run.h5";
    if (!fs::exists(run)) {
      ++missing;
      continue;
    }
    std::string title;
    for (std::size_t j = 0; j < r.grid_keys.size(); ++j)
      title += (j ? ", " : "") + r.grid_keys[j] + " = " + r.values[p][j];
    char name_buffer[40];
    std::snprintf(name_buffer, sizeof name_buffer, "kymograph_p%04zu.png", p);
    const std::string name = name_buffer;
    try {
      save_kymograph({load_kymograph(run.string(), o, title + " (run-000)")}, o,
                     (plots / name).string());
      written.push_back(name);
    } catch (const std::runtime_error& e) {
      notes.push_back(name + ": " + e.what());
    }
  }
  if (missing > 0)
    notes.push_back(std::to_string(missing) + " of " + std::to_string(r.points.size()) +
                    " points have no run-000/run.h5 here (collected from elsewhere): no kymograph");
}

// The runs a guard stopped and that were left out (guard_stops = "exclude"), point by point.
void write_excluded_runs(std::ostream& md, const SweepResults& r) {
  std::size_t total = 0, runs = 0;
  for (const auto& e : r.points)
    total += e.excluded.size(), runs += e.excluded.size() + e.runs.size();
  if (total == 0) return;
  md << "\n## Runs stopped by a guard\n\n"
     << total << " of " << runs
     << " runs were stopped by a guard (a sphere beyond the wall, or an overlap beyond "
        "guards.max_overlap) and are left out of every number above (guard_stops = "
        "\"exclude\"): where a point lost runs, its statistics favour the runs the wall held.\n\n"
     << "| point | seed | guard |\n|---|---|---|\n";
  for (std::size_t p = 0; p < r.points.size(); ++p) {
    std::string values;
    for (std::size_t j = 0; j < r.grid_keys.size(); ++j)
      values += (j ? ", " : "") + r.grid_keys[j] + " = " + r.values[p][j];
    for (const auto& x : r.points[p].excluded)
      md << "| " << values << " | " << x.seed << " | " << x.reason << " |\n";
  }
}

} // namespace

// One ensemble: no widths to compare, so no w_c; its own flux with the spread over runs, χ_J(t),
// and every run's τ (or why it has none) and J_st.
std::string write_ensemble_report(const std::string& dir, const EnsembleSummary& e,
                                  const std::string& source) {
  const fs::path plots = fs::path(dir) / "plots";
  fs::create_directories(plots);
  std::vector<std::string> written, notes;
  auto save = [&](const Figure& f, const std::string& name) {
    try {
      save_png(f, (plots / name).string());
      written.push_back(name);
    } catch (const std::runtime_error& err) {
      notes.push_back(std::string(err.what()));
    }
  };
  const auto& par = e.parameters;
  const std::string what = "w = " + format("%g", par.w) + ", strain rate " +
                           format("%g", par.strain_rate) + ", density " +
                           format("%.3g", par.density) + ", " + par.initial;
  {
    Figure f;
    f.title = "Flow rate over " + std::to_string(e.runs.size()) + " runs";
    f.subtitle = what;
    f.x_label = "t  [(m/k)#u1/2#d]";
    f.y_label = "J / J̃";
    Curve mean, lo, hi;
    for (std::size_t i = 0; i < e.t.size(); ++i) {
      const double spread = std::sqrt(std::max(0.0, e.chi_J[i]));
      mean.x.push_back(e.t[i]), mean.y.push_back(e.J_mean[i]);
      lo.x.push_back(e.t[i]), lo.y.push_back(e.J_mean[i] - spread);
      hi.x.push_back(e.t[i]), hi.y.push_back(e.J_mean[i] + spread);
    }
    mean.color = 2, mean.label = "⟨J⟩ / J̃";
    lo.color = hi.color = 8, lo.label = "± one standard deviation over runs";
    // From the first jammed stop on, some runs enter at their hold level instead of a measurement.
    double first_stop = HUGE_VAL;
    for (const auto& run : e.runs)
      if (std::isfinite(run.t_stop)) first_stop = std::min(first_stop, run.t_stop);
    mean.measured_until = lo.measured_until = hi.measured_until = first_stop;
    f.curves = {lo, hi, mean};
    if (std::isfinite(first_stop)) f.curves.push_back(stopped_jammed_key());
    f.y_min = -0.2, f.y_max = 1.3;
    save(f, "flux_vs_time.png");
  }
  {
    Figure f;
    f.title = "Second moment of the flow rate";
    f.subtitle = what;
    f.x_label = "t  [(m/k)#u1/2#d]";
    f.y_label = "χ#dJ#u = (⟨J#u2#d⟩ − ⟨J⟩#u2#d) / J̃#u2#d";
    Curve c;
    c.x = e.t, c.y = e.chi_J, c.color = 2;
    f.curves = {c};
    save(f, "chi_J_vs_time.png");
  }
  int counts[5] = {0, 0, 0, 0, 0};
  for (const auto& run : e.runs)
    ++counts[std::clamp(static_cast<int>(run.transition.status), 0, 4)];
  std::ostringstream md;
  md << "# perigran analysis of an ensemble\n\nSource: `" << source << "` (" << e.runs.size()
     << " runs of one scene: " << what
     << "). An ensemble has one width: w_c needs a sweep (`perigran sweep`).\n\n## Summary\n\n";
  const double tau_error = e.tau.transitions > 1
                               ? std::sqrt(e.tau.chi_tau / (e.tau.transitions - 1))
                               : std::numeric_limits<double>::quiet_NaN();
  md << "    <tau> = "
     << (e.tau.transitions ? with_error(e.tau.tau_mean, tau_error) : std::string("—")) << "  (over "
     << e.tau.transitions << " of " << e.runs.size()
     << " runs; chi_tau = " << cell("%.4g", e.tau.chi_tau) << ")\n"
     << "    runs: " << counts[1] << " with a transition, " << counts[2]
     << " jammed during the start-up, " << counts[0] << " without a transition, " << counts[3]
     << " unsettled\n"
     << "    J_st/J~ = " << with_error(e.J_st_mean, std::isfinite(e.J_st_sem) ? e.J_st_sem : 0.0)
     << "\n"
     << "    chi_J max = " << cell("%.4g", e.chi_J_max) << " at t = " << cell("%.4g", e.t_chi_J_max)
     << "\n";
  if (!e.excluded.empty()) {
    md << "    excluded: " << e.excluded.size()
       << " runs stopped by a guard, not in any number above:\n";
    for (const auto& x : e.excluded)
      md << "      seed " << x.seed << ": " << x.reason << "\n";
  }
  md << "\n## Runs\n\n| seed | status | τ | τ bound | J_st/J̃ | stopped at "
        "|\n|---|---|---|---|---|---|\n";
  for (const auto& run : e.runs)
    md << "| " << run.seed << " | " << to_string(run.transition.status) << " | "
       << cell("%.4g", run.transition.tau) << " | " << cell("%.4g", run.transition.tau_bound)
       << " | " << cell("%.4f", run.J_st) << " | " << cell("%.4g", run.t_stop) << " |\n";
  md << "\n—: not measured (τ: the run had no transition; τ bound: it did not jam in the start-up; "
        "stopped at: it ran to its end).\n";
  md << "\n## Plots\n\n";
  for (const auto& p : written)
    md << "- [plots/" << p << "](plots/" << p << ")\n";
  for (const auto& n : notes)
    md << "- " << n << "\n";
  md << "\nτ, its status and J_st as in docs/analysis.md.\n";
  const std::string path = (fs::path(dir) / "report.md").string();
  std::ofstream(path) << md.str();
  return path;
}

std::string write_report(const std::string& given) {
  // The folder, or its sweep.h5 or ensemble.h5 itself (as perigran info takes them).
  const std::string name = fs::path(given).filename().string();
  const std::string dir =
      fs::is_regular_file(given) && (name == "sweep.h5" || name == "ensemble.h5")
          ? fs::path(given).parent_path().string()
          : given;
  const fs::path sweep = fs::path(dir) / "sweep.h5", ensemble = fs::path(dir) / "ensemble.h5";
  SweepResults r;
  std::string source;
  // A file that cannot be read is bad input (exit 2), as it is to perigran info.
  auto read = [](const fs::path& path, auto reader) {
    try {
      return reader(path.string());
    } catch (const SweepError&) {
      throw;
    } catch (const std::exception& e) {
      throw SweepError(std::string(e.what()).rfind(path.string(), 0) == 0
                           ? std::string(e.what())
                           : path.string() + ": " + e.what());
    }
  };
  if (fs::exists(sweep) && (name != "ensemble.h5" || !fs::exists(ensemble))) {
    r = read(sweep, [](const std::string& p) { return read_sweep_file(p); });
    source = sweep.string();
  } else if (fs::exists(ensemble)) {
    return write_ensemble_report(
        dir, read(ensemble, [](const std::string& p) { return read_ensemble_file(p); }),
        ensemble.string());
  } else {
    std::error_code ec;
    if (!fs::exists(dir, ec)) throw SweepError(dir + ": no such file or folder");
    throw SweepError(
        dir +
        ": holds neither sweep.h5 nor ensemble.h5 (run perigran sweep, collect or ensemble first)");
  }
  const Analysis a = analyze_results(r);
  std::vector<std::string> plots, notes;
  plot_all(r, a, fs::path(dir) / "plots", plots, notes);
  kymograph_per_point(r, dir, fs::path(dir) / "plots", plots, notes);

  std::ostringstream md;
  md << "# perigran analysis\n\nSource: `" << source << "` (" << r.points.size()
     << " points).\n\n## Summary\n\n";
  for (const auto& line : a.summary_lines)
    md << "    " << line << "\n";
  md << "\n## w_c per series (rest starts)\n\n"
     << "| series | w_c (τ divergence, free α) | α | w_c (α = 1) | widths in the fit | w_c (J_st "
        "jump) | "
        "run length |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& s : a.series) {
    if (s.initial != "rest") continue;
    const DivergenceFit& d = s.divergence;
    const bool free_ok = d.ok && !d.w_c_at_bound;
    const std::string free_w_c = free_ok ? with_error(d.w_c, d.w_c_error)
                                 : d.ok  ? "at its bound (" + format("%.3f", d.w_c) + "): not fixed"
                                         : "—";
    md << "| " << series_name(s) << " | " << free_w_c << " | "
       << (free_ok ? with_error(d.alpha, d.alpha_error)
           : d.ok  ? "→ " + format("%.2f", d.alpha)
                   : "—")
       << " | " << (d.ok_alpha1 ? with_error(d.w_c_alpha1, d.w_c_alpha1_error) : "—") << " | "
       << d.points << " | " << (s.jump.found ? with_error(s.jump.w_c(), s.jump.uncertainty()) : "—")
       << " | " << format("%g", s.t_max) << " |\n";
  }
  for (const auto& s : a.series) {
    for (const auto& why : s.excluded)
      md << "\n- left out of the τ fit of " << series_name(s) << ": " << why;
    for (const auto& why : s.included_with_startup)
      md << "\n- in the τ fit of " << series_name(s) << ": " << why;
  }
  md << "\n";
  md << "\n### Each w_c against the runs\n\nA τ-divergence w_c is an answer only where the "
        "widths agree with it: one below it where most runs outlive 3 × the fit's ⟨τ⟩ (the runs "
        "stop jamming sooner than the fitted law says), or one above it (beyond 2 errors) where "
        "most runs jam, is flagged. Beside each fit, the bracket the runs give without one: the "
        "largest width where every run jammed and the smallest where none did by its horizon.\n\n"
     << "| series | w_c (τ divergence) | the runs' bracket | finding | flagged widths |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& s : a.series) {
    if (s.initial != "rest") continue;
    std::string flagged;
    for (const auto& c : s.contradictions)
      flagged += (flagged.empty() ? "" : "; ") + c.text;
    for (const auto& c : s.contradictions_alpha1)
      flagged += (flagged.empty() ? "α = 1 fit: " : "; α = 1 fit: ") + c.text;
    md << "| " << series_name(s) << " | "
       << (s.w_c_source.empty() ? std::string("—") : with_error(s.w_c, s.w_c_error)) << " | "
       << bracket_text(s.run_bracket) << " | " << (s.finding.empty() ? "—" : s.finding) << " | "
       << (flagged.empty() ? "none" : flagged) << " |\n";
  }
  if (!a.w_c_divergence_by_strain_rate.empty()) {
    md << "\nw_c against the strain rate (rest start, τ divergence), beside the paper's w_c ≃ "
          "−3.75 ε̇ + w_max "
          "(w_max fitted with that slope):\n\n| ε̇ | w_c | from the fit with | paper's line "
          "|\n|---|---|---|---|\n";
    for (const auto& p : a.w_c_divergence_by_strain_rate)
      md << "| " << format("%g", p.strain_rate) << " | " << with_error(p.w_c, p.error) << " | "
         << p.source << " | " << format("%.3f", a.w_max_paper_slope - 3.75 * p.strain_rate)
         << " |\n";
    md << "\nThe errors are statistical (bootstrap over runs); the choice of fit (free α or α = 1) "
          "moves w_c by "
          "more than that where both exist (the table above).\n";
  }
  if (!a.w_c_by_strain_rate.empty()) {
    md << "\nw_c against the strain rate (rest start, jump of J_st/J̃):\n\n| ε̇ | w_c |\n|---|---|\n";
    for (const auto& [x, y] : a.w_c_by_strain_rate)
      md << "| " << format("%g", x) << " | " << format("%.3f", y) << " |\n";
  }
  if (a.w_c_by_density.size() > 1) {
    md << "\nw_c against the density (rest start, jump of J_st/J̃):\n\n| ρ̄ | w_c |\n|---|---|\n";
    for (const auto& [x, y] : a.w_c_by_density)
      md << "| " << format("%.3g", x) << " | " << format("%.3f", y) << " |\n";
  }
  md << "\n## Points\n\n"
     << "| series | w | runs | excluded (guard) | transitions | start-up jams | stopped jammed | "
        "⟨τ⟩ | χ_τ | "
        "J_st/J̃ | ± (s.e.) | Stokes 3φ/(2+φ²) | χ_J^max | t at χ_J^max |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : a.series)
    for (std::size_t p : s.points) {
      const auto& e = r.points[p];
      int startup = 0, stopped = 0;
      for (const auto& run : e.runs) {
        startup += run.transition.status == TransitionStatus::startup;
        stopped += std::isfinite(run.t_stop);
      }
      md << "| " << series_name(s) << " | " << format("%g", e.parameters.w) << " | "
         << e.runs.size() << " | " << e.excluded.size() << " | " << e.tau.transitions << " | "
         << startup << " | " << stopped << " | " << cell("%.4g", e.tau.tau_mean) << " | "
         << cell("%.4g", e.tau.chi_tau) << " | " << cell("%.4f", e.J_st_mean) << " | "
         << cell("%.4f", e.J_st_sem) << " | "
         << cell("%.4f", stokes_flux(e.parameters.w, e.parameters.a)) << " | "
         << cell("%.4g", e.chi_J_max) << " | " << cell("%.4g", e.t_chi_J_max) << " |\n";
    }
  md << "\n—: not measured (⟨τ⟩, χ_τ: no run at that width had a transition, χ_τ also with one; "
        "±: one run).\n";
  write_excluded_runs(md, r);
  md << "\n## Plots\n\n";
  for (const auto& p : plots)
    md << "- [plots/" << p << "](plots/" << p << ")\n";
  for (const auto& n : notes)
    md << "- " << n << "\n";
  md << "\n## How these numbers are made\n\n"
     << "- J/J̃ is the flux along the wave direction over J̃ = N c / L (docs/paper-notes.md).\n"
     << "- J_st/J̃ of a run: mean of J/J̃ over the last quarter of the run; the table gives the mean "
        "over runs "
        "and its standard error.\n"
     << "- τ of a run (flux_statistics.h): one continuous piecewise-linear curve, start-up | "
        "gentle | steep | "
        "after, with free breakpoints, is fitted to J/J̃ (bins of T/4) up to a little past the time "
        "J/J̃ has come "
        "90 % of its way to its stationary level; the gentle and steep segments are the paper's "
        "two lines and "
        "cross at τ; the start-up segment keeps the spin-up from rest out of both (it must lower "
        "the BIC to be "
        "used). A run whose gentle stretch is shorter than 2T, or climbs at half the steep rate or "
        "more, jammed "
        "during the start-up: its τ is only bounded (τ < t80) and never averaged. No transition "
        "when J/J̃ ends on "
        "the side of run.jammed_level it started on; unsettled when it still moves in the last "
        "quarter. ⟨τ⟩ and "
        "χ_τ = ⟨τ²⟩ − ⟨τ⟩² are over the runs with a transition.\n"
     << "- χ_J(t) = (⟨J²⟩ − ⟨J⟩²)/J̃² over the runs (1/M); χ_J^max is the peak after a moving "
        "average over one "
        "wave period. A run stopped jammed (run.stop_when) counts after its stop with its mean J/J̃ "
        "over the hold.\n"
     << "- w_c (tau divergence): ⟨τ⟩ ≈ A (w_c − w)^−α fitted over the widths where every run had a "
        "transition "
        "(w_c scanned, α and A by weighted least squares in log–log); with α = 1, 1/⟨τ⟩ is a "
        "straight line in w "
        "that reaches 0 at w_c. Errors: standard deviations over a bootstrap of the runs at every "
        "width (200 "
        "resamples, fixed seed).\n"
     << "- w_c (J_st jump): bracketed by the neighbouring widths with the largest change of J_st/J̃ "
        "(at least 0.25, from J_st/J̃ >= 0.8 on the narrow side to below it on the wide side), "
        "reported as midpoint ± half the spacing; it depends on the run length. w_c' the same for "
        "comoving starts.\n"
     << "- Collapses: (ν, κ) on a grid minimise the rms of log10(Q ε̇^κ) about one quadratic in "
        "log10((w_c − w)/ε̇^ν) over all strain rates; ν from τ, then κ alone for χ_τ and χ_J^max.\n";
  const std::string path = (fs::path(dir) / "report.md").string();
  std::ofstream(path) << md.str();
  return path;
}

} // namespace perigran::analysis
