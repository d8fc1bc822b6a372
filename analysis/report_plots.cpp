#include "analysis/report_plots.h"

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
#include "analysis/report_text.h"
#include "analysis/sweep_plan.h"

namespace perigran::analysis {

namespace fs = std::filesystem;
using namespace report_text;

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

} // namespace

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

} // namespace perigran::analysis
