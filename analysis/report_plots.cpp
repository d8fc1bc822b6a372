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
  // collapses against x = (w_c − w)/ε̇^ν, all on the w_c(ε̇) of the joint collapse of τ
  // (scaling_collapse.h). *_scaling_fitted.png: the fitted exponents (ν free) with the fitted
  // scaling function; *_scaling_paper.png: the paper's exponents, on the w_c's of the fit with ν
  // held at 3/2, with the paper's power law of the scaling function as a guide.
  void transition_scaling() {
    struct Quantity {
      const char* file;
      const char* label;  // axis label of Q
      const char* scaled; // axis label of Q ε̇^κ
      double paper_kappa; // ζ, 2ζ, −ξ
      double paper_slope; // the paper's power law of the scaling function: −α, −β, −γ
      const char* power;  // α, β, γ
    };
    const Quantity quantities[] = {
        {"tau", "⟨τ⟩", "⟨τ⟩ ε̇#uζ#d", PaperExponents::zeta, -PaperExponents::alpha, "α"},
        {"chi_tau", "χ#dτ#u", "χ#dτ#u ε̇#u2ζ#d", 2 * PaperExponents::zeta, -PaperExponents::beta,
         "β"},
        {"chi_J_max", "χ#dJ#u#umax#d", "χ#dJ#u#umax#d ε̇#u−ξ#d", -PaperExponents::xi,
         -PaperExponents::gamma, "γ"},
    };
    auto value_of = [&](const EnsembleSummary& e, int q) {
      return q == 0 ? e.tau.tau_mean : q == 1 ? e.tau.chi_tau : e.chi_J_max;
    };
    auto function_of = [](const JointCollapse& c, int q) -> const ScalingFunctionFit& {
      return q == 0 ? c.f : q == 1 ? c.g : c.h;
    };
    // κ of the scaled axis: ζ, 2ζ, −ξ.
    auto kappa_of = [&](const JointCollapse& c, int q) {
      const ScalingFunctionFit& F = function_of(c, q);
      return q == 2 ? -F.prefactor : F.prefactor;
    };
    const double density = a.primary >= 0 ? a.series[a.primary].density : 0;
    const std::vector<const Series*> by_rate = rest_series_by_falling_rate(a, density);
    const JointCollapse* raw_fit = a.collapses.joint.ok            ? &a.collapses.joint
                                   : a.collapses.joint_paper_nu.ok ? &a.collapses.joint_paper_nu
                                                                   : nullptr;
    // Without a joint collapse (one strain rate, say) the raw figures use each strain rate's own
    // τ fit, and say so.
    auto w_c_for = [&](const Series& s, double& w_c) {
      if (raw_fit) {
        const int i = raw_fit->index_of(s.strain_rate);
        if (i >= 0) w_c = raw_fit->w_c[i];
        return i >= 0;
      }
      w_c = s.w_c;
      return !s.w_c_source.empty();
    };
    const bool any_collapse = a.collapses.joint.ok || a.collapses.joint_paper_nu.ok;
    if (!any_collapse)
      notes.push_back("the scaling plots (*_scaling_paper.png, *_scaling_fitted.png): not drawn: " +
                      (a.collapses.joint.note.empty() ? std::string("no rest series")
                                                      : a.collapses.joint.note));
    for (int q = 0; q < 3; ++q) {
      const Quantity& Q = quantities[q];
      const bool raw_has_fit = raw_fit && function_of(*raw_fit, q).ok;
      Figure raw;
      raw.log_x = raw.log_y = true;
      raw.x_label = raw_fit ? "w#dc#u − w  (the joint collapse's w#dc#u)"
                            : "w#dc#u − w  (each strain rate's own τ fit)";
      raw.y_label = Q.label;
      raw.title = std::string(Q.label) + " near the critical width";
      raw.subtitle = !raw_fit ? std::string("no joint collapse of τ")
                              : std::string(raw_fit->nu_fixed ? "ν held at 3/2" : "ν fitted") +
                                    (raw_has_fit ? "; dashed: the collapse's curve" : "");
      Figure collapse[2];
      for (int variant = 0; variant < 2; ++variant) {
        const JointCollapse& J = variant == 0 ? a.collapses.joint_paper_nu : a.collapses.joint;
        Figure& f = collapse[variant];
        f.log_x = f.log_y = true;
        f.x_label = "x = (w#dc#u − w) / ε̇#uν#d";
        f.y_label = Q.scaled;
        const double kappa = variant == 0 ? Q.paper_kappa : kappa_of(J, q);
        f.title = std::string(variant == 0 ? "Paper's exponents: " : "Fitted: ") +
                  "ν = " + format("%.2f", J.nu) + ", κ = " + format("%.2f", kappa);
        f.subtitle = variant == 0     ? "w#dc#u from the collapse with ν = 3/2"
                     : J.determined() ? "w#dc#u, ν and κ from the joint collapse"
                                      : "the best fit, which the data do not determine";
      }
      double x_lo[2] = {1e300, 1e300}, x_hi[2] = {0, 0}, y_at_lo = 0;
      int k = 0;
      for (const Series* member : by_rate) {
        const Series& s = *member;
        double raw_w_c = 0;
        if (!w_c_for(s, raw_w_c)) continue;
        Curve c, scaled[2];
        const auto& members = q == 2 ? s.points : s.divergence_points;
        for (std::size_t p : members) {
          const auto& e = r.points[p];
          const double value = value_of(e, q);
          if (!(value > 0)) continue;
          const double d = raw_w_c - e.parameters.w;
          if (d > 0) c.x.push_back(d), c.y.push_back(value);
          for (int variant = 0; variant < 2; ++variant) {
            const JointCollapse& J = variant == 0 ? a.collapses.joint_paper_nu : a.collapses.joint;
            const int i = J.index_of(s.strain_rate);
            if (!J.ok || i < 0 || !(J.w_c[i] > e.parameters.w)) continue;
            const double kappa = variant == 0 ? Q.paper_kappa : kappa_of(J, q);
            const double x = (J.w_c[i] - e.parameters.w) / std::pow(s.strain_rate, J.nu);
            scaled[variant].x.push_back(x);
            scaled[variant].y.push_back(value * std::pow(s.strain_rate, kappa));
            if (x < x_lo[variant]) {
              x_lo[variant] = x;
              if (variant == 0) y_at_lo = scaled[0].y.back();
            }
            x_hi[variant] = std::max(x_hi[variant], x);
          }
        }
        if (c.x.empty()) continue;
        // The paper's symbols: circles, squares, triangles, then diamonds, by falling ε̇.
        c.points = true, c.line = false, c.color = palette_color(k), c.symbol = 1 + k % 4;
        c.label = "ε̇ = " + format("%g", s.strain_rate);
        raw.curves.push_back(c);
        for (int variant = 0; variant < 2; ++variant) {
          scaled[variant].points = true, scaled[variant].line = false;
          scaled[variant].color = c.color, scaled[variant].symbol = c.symbol,
          scaled[variant].label = c.label;
          if (!scaled[variant].x.empty()) collapse[variant].curves.push_back(scaled[variant]);
        }
        if (!raw_fit && q == 0) { // no collapse: the strain rate's own power law
          Curve fit;
          const double lo = *std::min_element(c.x.begin(), c.x.end()),
                       hi = *std::max_element(c.x.begin(), c.x.end());
          const bool free = s.w_c_source == "free α";
          for (int j = 0; j <= 20 && hi > lo; ++j) {
            const double d = lo * std::pow(hi / lo, j / 20.0);
            fit.x.push_back(d);
            fit.y.push_back(free ? s.divergence.amplitude * std::pow(d, -s.divergence.alpha)
                                 : s.divergence.amplitude_alpha1 / d);
          }
          fit.color = c.color, fit.line_style = 2;
          fit.label = free ? "A (w#dc#u − w)#u−α#d, α = " + format("%.2f", s.divergence.alpha)
                           : std::string("A / (w#dc#u − w)  (α = 1)");
          if (fit.x.size() > 1) raw.curves.push_back(fit);
        }
        if (raw_has_fit) { // the collapse's curve at this strain rate: Q = F(x) ε̇^−κ
          Curve fit;
          const double lo = *std::min_element(c.x.begin(), c.x.end()),
                       hi = *std::max_element(c.x.begin(), c.x.end());
          const ScalingFunctionFit& F = function_of(*raw_fit, q);
          for (int j = 0; j <= 30 && hi > lo; ++j) {
            const double d = lo * std::pow(hi / lo, j / 30.0);
            const double x = d / std::pow(s.strain_rate, raw_fit->nu);
            fit.x.push_back(d);
            fit.y.push_back(std::pow(10.0, F.log10_value(x)) *
                            std::pow(s.strain_rate, -kappa_of(*raw_fit, q)));
          }
          fit.color = c.color, fit.line_style = 2;
          if (fit.x.size() > 1) raw.curves.push_back(fit);
        }
        ++k;
      }
      if (raw.curves.empty()) {
        notes.push_back(std::string(Q.file) + "_vs_distance.png: no point below its w_c");
        continue;
      }
      save(raw, std::string(Q.file) + "_vs_distance.png");
      // The paper's variant: its power law of the scaling function through the leftmost point.
      if (a.collapses.joint_paper_nu.ok && x_hi[0] > x_lo[0] && x_lo[0] > 0) {
        Curve guide;
        for (int i = 0; i <= 10; ++i) {
          const double x = x_lo[0] * std::pow(x_hi[0] / x_lo[0], i / 10.0);
          guide.x.push_back(x), guide.y.push_back(y_at_lo * std::pow(x / x_lo[0], Q.paper_slope));
        }
        guide.color = 1, guide.line_style = 2,
        guide.label = "slope " + format("%g", Q.paper_slope) + " (paper's " + Q.power + ")";
        collapse[0].curves.push_back(guide);
      }
      // The fitted variant: the fitted scaling function itself.
      const ScalingFunctionFit& F = function_of(a.collapses.joint, q);
      if (a.collapses.joint.ok && F.ok && x_hi[1] > x_lo[1] && x_lo[1] > 0) {
        Curve curve;
        for (int i = 0; i <= 40; ++i) {
          const double x = x_lo[1] * std::pow(x_hi[1] / x_lo[1], i / 40.0);
          curve.x.push_back(x), curve.y.push_back(std::pow(10.0, F.log10_value(x)));
        }
        curve.color = 1, curve.line_style = 2;
        curve.label = std::string("fitted: ") + Q.power + " = " + format("%.2f", F.power) +
                      ", decay b = " + format("%.2g", F.decay);
        collapse[1].curves.push_back(curve);
      }
      if (a.collapses.joint_paper_nu.ok && !collapse[0].curves.empty())
        save(collapse[0], std::string(Q.file) + "_scaling_paper.png");
      else if (any_collapse)
        notes.push_back(std::string(Q.file) +
                        "_scaling_paper.png: " + a.collapses.joint_paper_nu.note);
      if (a.collapses.joint.ok && F.ok && !collapse[1].curves.empty())
        save(collapse[1], std::string(Q.file) + "_scaling_fitted.png");
      else if (any_collapse)
        notes.push_back(std::string(Q.file) + "_scaling_fitted.png: " +
                        (a.collapses.joint.ok ? F.note : a.collapses.joint.note));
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
