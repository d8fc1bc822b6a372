// perigran analyze, the numbers: the sweep's points grouped into series, their τ-divergence and
// J_st-jump fits and the checks of each fit against the runs, w_c against ε̇ and ρ̄, the
// collapses, and the summary's lines (report.h).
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

#include "analysis/report_text.h"

namespace perigran::analysis {

using namespace report_text;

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

bool contradicted_below(const Series& s) {
  for (const auto& c : s.contradictions)
    if (c.below) return true;
  return false;
}

// "1.2 ± 0.3 (paper 1.5: 1.0 errors apart)".
std::string against_paper(double value, double error, double paper) {
  std::string text = with_error(value, error) + " (paper " + format("%g", paper);
  if (error > 0) text += ": " + format("%.1f", std::abs(value - paper) / error) + " errors apart";
  return text + ")";
}

std::string rate_list(const std::vector<double>& rates) {
  std::string out;
  for (double r : rates)
    out += (out.empty() ? "" : ", ") + format("%g", r);
  return out;
}

} // namespace

std::string collapse_w_c_cell(const JointCollapse& c, double strain_rate) {
  const int i = c.index_of(strain_rate);
  if (!c.ok || i < 0) return "—";
  if (c.w_c_at_bound[i]) return "at its bound (" + format("%.3f", c.w_c[i]) + ")";
  if (!c.determined()) return "(" + format("%.3f", c.w_c[i]) + ", not determined)";
  return with_error(c.w_c[i], c.w_c_error[i]);
}

std::vector<std::string> collapse_summary_lines(const StrainRateCollapses& a) {
  std::vector<std::string> lines;
  auto w_c_list = [](const JointCollapse& c) {
    std::string out;
    for (std::size_t i = 0; i < c.w_c.size(); ++i)
      out += std::string(i ? "; " : "") + "ε̇ = " + format("%g", c.strain_rate[i]) + ": " +
             (c.w_c_at_bound[i] ? "at its bound (" + format("%.3f", c.w_c[i]) + ")"
                                : with_error(c.w_c[i], c.w_c_error[i]));
    return out;
  };
  auto tau_line = [&](const char* what, const JointCollapse& c) {
    if (!c.ok) {
      lines.push_back(std::string(what) + ": not fitted (" + c.note + ")");
      return;
    }
    std::string line = std::string(what) + " over ε̇ = " + rate_list(c.strain_rate) + ": ";
    if (!c.determined()) {
      line += "not determined (" + c.note + "); the best fit has ";
      if (!c.nu_fixed) line += "ν = " + format("%.2f", c.nu) + ", ";
      line += "ζ = " + format("%.2f", c.f.prefactor) + ", α = " + format("%.2f", c.f.power) +
              ", χ²/dof = " + format("%.3g", c.chi2 / c.dof) + "; w_c: " + w_c_list(c);
      lines.push_back(line);
      return;
    }
    if (!c.nu_fixed)
      line += "ν = " +
              (c.nu_at_bound ? "at its bound (" + format("%.2f", c.nu) + ")"
                             : against_paper(c.nu, c.nu_error, PaperExponents::nu)) +
              ", ";
    line += "ζ = " + against_paper(c.f.prefactor, c.f.prefactor_error, PaperExponents::zeta) +
            ", α = " + against_paper(c.f.power, c.f.power_error, PaperExponents::alpha) +
            "; χ²/dof = " + format("%.3g", c.chi2 / c.dof) + "; w_c: " + w_c_list(c) +
            (c.note.empty() ? "" : "; " + c.note);
    lines.push_back(line);
  };
  tau_line("joint collapse of τ (the paper's Eq. t scaling, ν free)", a.joint);
  tau_line("joint collapse of τ, ν held at 3/2", a.joint_paper_nu);
  // χ_τ and χ_J^max on the τ fit that is determined, ν free first.
  const JointCollapse& c =
      a.joint.determined() || !a.joint_paper_nu.determined() ? a.joint : a.joint_paper_nu;
  const char* which = &c == &a.joint ? "ν free" : "ν = 3/2";
  if (c.ok && !c.determined()) {
    lines.push_back("collapses of χ_τ and χ_J^max: not determined (they use the τ collapse's w_c "
                    "and ν, which the data do not fix)");
  } else if (c.ok) {
    lines.push_back(
        std::string("collapse of χ_τ ε̇^2ζ = g(x) (ζ is τ's, ") + which + "): " +
        (c.g.ok ? "β = " + against_paper(c.g.power, c.g.power_error, PaperExponents::beta) +
                      ", rms " + format("%.3f", c.g.residual) + " decades"
                : "not fitted (" + c.g.note + ")"));
    lines.push_back(
        std::string("collapse of χ_J^max ε̇^−ξ = h(x) (") + which + "): " +
        (c.h.ok ? "ξ = " + against_paper(c.h.prefactor, c.h.prefactor_error, PaperExponents::xi) +
                      ", γ = " + against_paper(c.h.power, c.h.power_error, PaperExponents::gamma) +
                      ", rms " + format("%.3f", c.h.residual) + " decades"
                : "not fitted (" + c.h.note + ")"));
  }
  if (a.joint_t80.ok && !a.joint_t80.determined())
    lines.push_back("joint collapse of t80 (the time to the jammed level) over ε̇ = " +
                    rate_list(a.joint_t80.strain_rate) + ": not determined (" + a.joint_t80.note +
                    "); the best fit's w_c: " + w_c_list(a.joint_t80));
  else if (a.joint_t80.ok)
    lines.push_back("joint collapse of t80 (the time to the jammed level, ν free) over ε̇ = " +
                    rate_list(a.joint_t80.strain_rate) + ": w_c: " + w_c_list(a.joint_t80) +
                    "; ν = " + with_error(a.joint_t80.nu, a.joint_t80.nu_error) +
                    ", exponent of ε̇ " +
                    with_error(a.joint_t80.f.prefactor, a.joint_t80.f.prefactor_error) +
                    ", power " + with_error(a.joint_t80.f.power, a.joint_t80.f.power_error));
  else
    lines.push_back("joint collapse of t80: not fitted (" + a.joint_t80.note + ")");
  for (std::size_t i = 0; i < a.joint_contradictions.size(); ++i)
    for (const auto& x : a.joint_contradictions[i])
      lines.push_back(
          "flag: ε̇ = " + format("%g", a.joint.strain_rate[i]) + ": the joint collapse's w_c " +
          with_error(a.joint.w_c[i], a.joint.w_c_error[i]) + " contradicts the runs: " + x.text);
  for (std::size_t i = 0; i < a.joint_t80_contradictions.size(); ++i)
    for (const auto& x : a.joint_t80_contradictions[i])
      lines.push_back("flag: ε̇ = " + format("%g", a.joint_t80.strain_rate[i]) +
                      ": the t80 collapse's w_c " +
                      with_error(a.joint_t80.w_c[i], a.joint_t80.w_c_error[i]) +
                      " contradicts the runs: " + x.text);
  return lines;
}

namespace {

// "; χ²/dof = …" of a fit, or nothing.
std::string quality(double chi2, int dof) {
  const std::string q = fit_quality_text(chi2, dof);
  return q.empty() ? q : "; " + q;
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
      a.summary_lines.push_back("free α: w_c = " + with_error(d.w_c, d.w_c_error) +
                                ", alpha = " + with_error(d.alpha, d.alpha_error) +
                                "  (paper: α = 1)" + quality(d.chi2, d.points - 3));
    else if (d.ok)
      a.summary_lines.push_back(
          "free α: not determined: the best w_c lies at the end of its range (" +
          format("%.3f", d.w_c) + ", α → " + format("%.2f", d.alpha) +
          "): ⟨τ⟩ grows faster than a power law with a nearby w_c");
    if (d.ok_alpha1)
      a.summary_lines.push_back(
          "w_c (tau divergence, alpha = 1) = " + with_error(d.w_c_alpha1, d.w_c_alpha1_error) +
          "  (1/⟨τ⟩ linear in w, the paper's α)" + quality(d.chi2_alpha1, d.points - 2));
    if (!s.w_c_source.empty())
      a.summary_lines.push_back("w_c used for w_c(ε̇): the " + s.w_c_source +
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
    // A sweep of one strain rate cannot fix a strain-rate exponent, whatever its points: one line
    // says so, rather than each collapse counting its points.
    std::set<long long> rates;
    for (const auto& x : a.series)
      if (x.initial == "rest" && std::abs(x.density - s.density) <= 1e-9)
        rates.insert(std::llround(x.strain_rate * 1e9));
    if (rates.size() < 2)
      a.summary_lines.push_back(
          "joint collapses (Figs. 3, 7 (b)): not fitted: the strain-rate "
          "exponents need at least two strain rates; this sweep has one (ε̇ = " +
          format("%g", s.strain_rate) + ")");
    else
      for (const auto& line : collapse_summary_lines(a.collapses))
        a.summary_lines.push_back(line);
    if (!a.collapse_left_out.empty())
      a.summary_lines.push_back("left out of the collapses (not in --collapse-rates): ε̇ = " +
                                rate_list(a.collapse_left_out));
    if (!a.collapse_rates_missing.empty())
      a.summary_lines.push_back(
          "flag: --collapse-rates asks for ε̇ = " + rate_list(a.collapse_rates_missing) +
          ", which no rest series at ρ̄ = " + format("%.3g", a.series[a.primary].density) + " has");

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

// w_c(ε̇) from each strain rate's own τ divergence, at the primary's density.
void fit_divergence_widths(Analysis& a) {
  if (a.primary >= 0) {
    const Series& primary = a.series[a.primary];
    std::vector<double> x, y, sigma;
    for (const auto& s : a.series) {
      if (s.initial != "rest" || std::abs(s.density - primary.density) > 1e-9 ||
          s.w_c_source.empty())
        continue;
      const double wc = s.w_c;
      const double err = s.w_c_error > 0 ? s.w_c_error : 0.01;
      a.w_c_divergence_by_strain_rate.push_back({s.strain_rate, wc, s.w_c_error, s.w_c_source});
      x.push_back(s.strain_rate), y.push_back(wc), sigma.push_back(err);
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
  }
}

// A strain rate as given on the command line (%g) and as the sweep holds it.
bool same_rate(double given, double held) {
  return std::abs(given - held) <= 1e-6 * std::max(1.0, std::abs(given));
}

bool asked_for(const AnalysisOptions& options, double strain_rate) {
  if (options.collapse_strain_rates.empty()) return true;
  for (double r : options.collapse_strain_rates)
    if (same_rate(r, strain_rate)) return true;
  return false;
}

// The joint collapses (scaling_collapse.h) over the rest series at the primary's density.
void fit_joint_collapses(const SweepResults& results, const AnalysisOptions& options, Analysis& a) {
  if (a.primary < 0) return;
  const Series& primary = a.series[a.primary];
  std::vector<CollapseRate> tau_rates, t80_rates;
  std::vector<const Series*> members;
  double two_a = 0;
  for (const auto& s : a.series) {
    if (s.initial != "rest" || std::abs(s.density - primary.density) > 1e-9) continue;
    if (!asked_for(options, s.strain_rate)) {
      a.collapse_left_out.push_back(s.strain_rate);
      continue;
    }
    members.push_back(&s);
    CollapseRate tau{s.strain_rate, {}}, t80{s.strain_rate, {}};
    for (std::size_t p : s.points) {
      const auto& e = results.points[p];
      two_a = 2 * e.parameters.a;
      const bool in_fit = std::find(s.divergence_points.begin(), s.divergence_points.end(), p) !=
                          s.divergence_points.end();
      EnsembleWidths w = collapse_widths(e, e.parameters.w, in_fit);
      tau.widths.push_back(std::move(w.tau)), t80.widths.push_back(std::move(w.t80));
    }
    tau_rates.push_back(std::move(tau)), t80_rates.push_back(std::move(t80));
  }
  for (double r : options.collapse_strain_rates) {
    bool found = false;
    for (const Series* m : members)
      found |= same_rate(r, m->strain_rate);
    if (!found) a.collapse_rates_missing.push_back(r);
  }
  if (members.empty()) return;
  a.collapses = fit_strain_rate_collapses(tau_rates, t80_rates, two_a, [&](double rate) {
    for (const Series* m : members)
      if (std::abs(m->strain_rate - rate) < 1e-12) return m->outcomes;
    return std::vector<WidthRuns>{};
  });
}

} // namespace

Analysis analyze_results(const SweepResults& results, const AnalysisOptions& options) {
  Analysis a;
  group_into_series(results, a);
  for (auto& s : a.series)
    fit_series(results, s);
  choose_primary(a);
  fit_jump_widths(a);
  fit_divergence_widths(a);
  fit_joint_collapses(results, options, a);
  write_summary_lines(a);
  return a;
}

} // namespace perigran::analysis
