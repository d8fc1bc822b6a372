#include "analysis/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "analysis/plots.h"

namespace perigran::analysis {

namespace fs = std::filesystem;

namespace {

std::string format(const char* pattern, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, v);
  return buffer;
}

// "2.25 ± 0.05": the value to the uncertainty's second decimal at least.
std::string with_error(double value, double error) {
  int decimals = 2;
  if (error > 0 && std::isfinite(error)) decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(error))) + 1, 2, 5);
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.*f ± %.*f", decimals, value, decimals, error);
  return buffer;
}

double tau_standard_error(const EnsembleSummary& s) {
  // χ_τ is the variance over the M' runs (1/M'); the standard error of ⟨τ⟩ is sqrt(χ_τ/(M' − 1)).
  if (s.tau.transitions > 1) return std::sqrt(s.tau.chi_tau / (s.tau.transitions - 1));
  return 0.1 * s.tau.tau_mean; // one run: a nominal 10 %
}

std::string series_name(const Series& s) {
  return "ε̇ = " + format("%g", s.strain_rate) + ", ρ̄ = " + format("%.3g", s.density) + ", " + s.initial;
}
std::string series_plot_name(const Series& s) {
  return "strain rate " + format("%g", s.strain_rate) + ", density " + format("%.3g", s.density) + ", " + s.initial;
}

// Up to `count` indices spread evenly over a series' points.
std::vector<std::size_t> spread(const std::vector<std::size_t>& points, std::size_t count) {
  if (points.size() <= count) return points;
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < count; ++k) out.push_back(points[k * (points.size() - 1) / (count - 1)]);
  return out;
}

} // namespace

Analysis analyze_results(const SweepResults& results) {
  Analysis a;
  std::map<std::tuple<long long, long long, std::string>, std::size_t> index;
  for (std::size_t p = 0; p < results.points.size(); ++p) {
    const auto& par = results.points[p].parameters;
    const auto key = std::make_tuple(std::llround(par.strain_rate * 1e9), std::llround(par.density * 1e9), par.initial);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, a.series.size()).first;
      Series s;
      s.strain_rate = par.strain_rate, s.density = par.density, s.initial = par.initial;
      a.series.push_back(s);
    }
    a.series[it->second].points.push_back(p);
  }
  for (auto& s : a.series) {
    std::sort(s.points.begin(), s.points.end(), [&](std::size_t x, std::size_t y) {
      return results.points[x].parameters.w < results.points[y].parameters.w;
    });
    std::vector<double> w, J;
    for (std::size_t p : s.points) w.push_back(results.points[p].parameters.w), J.push_back(results.points[p].J_st_mean);
    s.jump = jump_critical_width(w, J);
  }
  // Primary: rest start, most widths, then nearest ε̇ = 0.183 and ρ̄ = 0.296 (the paper's).
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    const Series& s = a.series[k];
    if (s.initial != "rest") continue;
    if (a.primary < 0) {
      a.primary = static_cast<int>(k);
      continue;
    }
    const Series& best = a.series[a.primary];
    auto distance = [](const Series& x) { return std::abs(x.strain_rate - 0.183) + std::abs(x.density - 0.296); };
    if (s.points.size() > best.points.size() || (s.points.size() == best.points.size() && distance(s) < distance(best)))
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
    // ⟨τ⟩ fit: widths on the jammed side where every run had a transition.
    std::vector<double> w, tau, error;
    for (std::size_t p : primary.points) {
      const auto& e = results.points[p];
      if (e.tau.transitions != static_cast<int>(e.runs.size()) || e.runs.empty()) continue;
      if (primary.jump.found && e.parameters.w > primary.jump.w_below) continue;
      a.tau_fit_points.push_back(p);
      w.push_back(e.parameters.w), tau.push_back(e.tau.tau_mean), error.push_back(tau_standard_error(e));
    }
    a.tau_fit = fit_tau_power_law(w, tau, error);
  }
  // w_c against ε̇ (rest starts at the primary's density) and against ρ̄ (at the primary's ε̇).
  if (a.primary >= 0) {
    const Series& primary = a.series[a.primary];
    std::vector<double> x, y;
    for (const auto& s : a.series) {
      if (s.initial != "rest" || !s.jump.found) continue;
      if (std::abs(s.density - primary.density) < 1e-9) {
        a.w_c_by_strain_rate.emplace_back(s.strain_rate, s.jump.w_c());
        x.push_back(s.strain_rate), y.push_back(s.jump.w_c());
      }
      if (std::abs(s.strain_rate - primary.strain_rate) < 1e-9) a.w_c_by_density.emplace_back(s.density, s.jump.w_c());
    }
    std::sort(a.w_c_by_strain_rate.begin(), a.w_c_by_strain_rate.end());
    std::sort(a.w_c_by_density.begin(), a.w_c_by_density.end());
    if (x.size() >= 2) a.w_c_vs_strain_rate = fit_linear(x, y);
  }

  // Summary lines.
  if (a.primary < 0) {
    a.summary_lines.push_back("w_c: not estimated (the sweep has no series started from rest)");
  } else {
    const Series& s = a.series[a.primary];
    if (s.jump.found)
      a.summary_lines.push_back("w_c = " + with_error(s.jump.w_c(), s.jump.uncertainty()) + "  (jump of J_st/J̃ between w = " +
                                format("%g", s.jump.w_below) + " and " + format("%g", s.jump.w_above) + ", " +
                                series_name(s) + ")");
    else
      a.summary_lines.push_back("w_c: no jump of J_st/J̃ >= 0.25 between neighbouring widths of " + series_name(s));
    if (a.primary_comoving >= 0) {
      const Series& c = a.series[a.primary_comoving];
      if (c.jump.found) {
        a.summary_lines.push_back("w_c' = " + with_error(c.jump.w_c(), c.jump.uncertainty()) +
                                  "  (jump of J_st/J̃ between w = " + format("%g", c.jump.w_below) + " and " +
                                  format("%g", c.jump.w_above) + ", " + series_name(c) + ")");
        if (s.jump.found) {
          const double difference = c.jump.w_c() - s.jump.w_c();
          const double error = std::hypot(c.jump.uncertainty(), s.jump.uncertainty());
          a.summary_lines.push_back("w_c' − w_c = " + with_error(difference, error) +
                                    (difference > error ? "  (hysteresis: w_c' > w_c)"
                                                        : "  (no hysteresis resolved at this spacing of w)"));
        }
      } else {
        a.summary_lines.push_back("w_c': no jump of J_st/J̃ >= 0.25 between neighbouring widths of " + series_name(c));
      }
    }
    if (a.tau_fit.ok) {
      a.summary_lines.push_back("alpha = " + with_error(a.tau_fit.alpha, a.tau_fit.alpha_error) +
                                "  (⟨τ⟩ ≈ A (w_c − w)^−α over " + std::to_string(a.tau_fit.points) +
                                " widths, fitted w_c = " + with_error(a.tau_fit.w_c, a.tau_fit.w_c_error) + ")" +
                                (a.tau_fit.w_c_at_bound ? "; " + a.tau_fit.note : ""));
    } else {
      a.summary_lines.push_back("alpha: not fitted (" + a.tau_fit.note + ")");
    }
    if (a.w_c_vs_strain_rate.ok)
      a.summary_lines.push_back("w_c(ε̇) = (" + with_error(a.w_c_vs_strain_rate.slope, a.w_c_vs_strain_rate.slope_error) +
                                ") ε̇ + (" +
                                with_error(a.w_c_vs_strain_rate.intercept, a.w_c_vs_strain_rate.intercept_error) +
                                ")  over " + std::to_string(a.w_c_vs_strain_rate.points) + " strain rates");
  }
  return a;
}

namespace {

void plot_all(const SweepResults& r, const Analysis& a, const fs::path& plots, std::vector<std::string>& written,
              std::vector<std::string>& notes) {
  fs::create_directories(plots);
  auto save = [&](const Figure& f, const std::string& name) {
    try {
      save_png(f, (plots / name).string());
      written.push_back(name);
    } catch (const std::runtime_error& e) {
      notes.push_back(std::string(e.what()));
    }
  };
  const Series* primary = a.primary >= 0 ? &a.series[a.primary] : (a.series.empty() ? nullptr : &a.series[0]);
  if (!primary) return;
  const auto shown = spread(primary->points, 6);

  { // Fig. 3c: J/J̃(t) of the first run at several w, with its τ lines
    Figure f;
    f.title = "Flow rate, first run per width (" + series_plot_name(*primary) + ")";
    f.x_label = "t  [(m/k)#u1/2#d]";
    f.y_label = "J / J̃";
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const auto& e = r.points[shown[k]];
      if (e.J_runs.empty()) continue;
      Curve c;
      c.x = e.t, c.y = e.J_runs[0], c.color = palette_color(k);
      c.label = "w = " + format("%g", e.parameters.w);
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
    f.y_min = -0.2, f.y_max = 1.3;
    f.legend_top_left = true;
    save(f, "flux_vs_time.png");
  }
  { // Figs. 5a, 6a: J_st/J̃ against w for every series, with the Stokes curve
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
  { // Fig. 4a: ⟨τ⟩ against w_c − w, log–log
    Figure f;
    f.log_x = f.log_y = true;
    f.x_label = "w#dc#u − w";
    f.y_label = "⟨τ⟩";
    double wc = 0;
    std::string source;
    if (a.tau_fit.ok) wc = a.tau_fit.w_c, source = "fitted w_c = " + format("%.3f", wc);
    else if (primary->jump.found) wc = primary->jump.w_c(), source = "w_c from the jump = " + format("%.3f", wc);
    f.title = "Transition time (" + series_plot_name(*primary) + (source.empty() ? "" : "; " + source) + ")";
    Curve c;
    for (std::size_t p : primary->points) {
      const auto& e = r.points[p];
      if (e.tau.transitions == 0 || !(wc > e.parameters.w)) continue;
      c.x.push_back(wc - e.parameters.w), c.y.push_back(e.tau.tau_mean);
    }
    c.points = true, c.line = false, c.color = 2, c.label = "⟨τ⟩ (runs with a transition)";
    if (!c.x.empty()) f.curves.push_back(c);
    if (a.tau_fit.ok && !c.x.empty()) {
      Curve fit;
      const double lo = *std::min_element(c.x.begin(), c.x.end()), hi = *std::max_element(c.x.begin(), c.x.end());
      for (int i = 0; i <= 20; ++i) {
        const double d = lo * std::pow(hi / lo, i / 20.0);
        fit.x.push_back(d), fit.y.push_back(a.tau_fit.amplitude * std::pow(d, -a.tau_fit.alpha));
      }
      fit.color = 1, fit.line_style = 2, fit.label = "A (w#dc#u − w)#u−α#d, α = " + format("%.2f", a.tau_fit.alpha);
      f.curves.push_back(fit);
    }
    if (f.curves.empty()) notes.push_back("tau_vs_distance.png: no width below w_c with a transition");
    else save(f, "tau_vs_distance.png");
  }
  { // Fig. 8a: χ_J(t) for several w
    Figure f;
    f.title = "Second moment of the flow rate (" + series_plot_name(*primary) + ")";
    f.x_label = "t  [(m/k)#u1/2#d]";
    f.y_label = "χ#dJ#u = (⟨J#u2#d⟩ − ⟨J⟩#u2#d) / J̃#u2#d";
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const auto& e = r.points[shown[k]];
      Curve c;
      c.x = e.t, c.y = e.chi_J, c.color = palette_color(k);
      c.label = "w = " + format("%g", e.parameters.w) + " (" + std::to_string(e.runs.size()) + " runs)";
      f.curves.push_back(c);
    }
    save(f, "chi_J_vs_time.png");
  }
  { // Fig. 5c: hysteresis loop
    Figure f;
    f.title = "Hysteresis (" + format("strain rate %g", primary->strain_rate) + format(", density %.3g)", primary->density);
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
    if (a.primary_comoving < 0) notes.push_back("hysteresis.png: the sweep has no comoving series, so it shows the rest start only");
    f.y_min = -0.1, f.y_max = 1.3;
    if (!f.curves.empty()) save(f, "hysteresis.png");
  }
}

} // namespace

std::string write_report(const std::string& dir) {
  const fs::path sweep = fs::path(dir) / "sweep.h5", ensemble = fs::path(dir) / "ensemble.h5";
  SweepResults r;
  std::string source;
  if (fs::exists(sweep)) {
    r = read_sweep_file(sweep.string());
    source = sweep.string();
  } else if (fs::exists(ensemble)) {
    r.points.push_back(read_ensemble_file(ensemble.string()));
    r.values.push_back({});
    source = ensemble.string();
  } else {
    throw SweepError(dir + ": holds neither sweep.h5 nor ensemble.h5 (run perigran sweep, collect or ensemble first)");
  }
  const Analysis a = analyze_results(r);
  std::vector<std::string> plots, notes;
  plot_all(r, a, fs::path(dir) / "plots", plots, notes);

  std::ostringstream md;
  md << "# perigran analysis\n\nSource: `" << source << "` (" << r.points.size() << " points).\n\n## Summary\n\n";
  for (const auto& line : a.summary_lines) md << "    " << line << "\n";
  if (!a.w_c_by_strain_rate.empty()) {
    md << "\nw_c against the strain rate (rest start, jump of J_st/J̃):\n\n| ε̇ | w_c |\n|---|---|\n";
    for (const auto& [x, y] : a.w_c_by_strain_rate) md << "| " << format("%g", x) << " | " << format("%.3f", y) << " |\n";
  }
  if (a.w_c_by_density.size() > 1) {
    md << "\nw_c against the density (rest start, jump of J_st/J̃):\n\n| ρ̄ | w_c |\n|---|---|\n";
    for (const auto& [x, y] : a.w_c_by_density) md << "| " << format("%.3g", x) << " | " << format("%.3f", y) << " |\n";
  }
  md << "\n## Points\n\n"
     << "| series | w | runs | transitions | ⟨τ⟩ | χ_τ | J_st/J̃ | ± (s.e.) | Stokes 3φ/(2+φ²) | χ_J^max | t at χ_J^max |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : a.series)
    for (std::size_t p : s.points) {
      const auto& e = r.points[p];
      md << "| " << series_name(s) << " | " << format("%g", e.parameters.w) << " | " << e.runs.size() << " | "
         << e.tau.transitions << " | " << format("%.4g", e.tau.tau_mean) << " | " << format("%.4g", e.tau.chi_tau)
         << " | " << format("%.4f", e.J_st_mean) << " | " << format("%.4f", e.J_st_sem) << " | "
         << format("%.4f", stokes_flux(e.parameters.w, e.parameters.a)) << " | " << format("%.4g", e.chi_J_max)
         << " | " << format("%.4g", e.t_chi_J_max) << " |\n";
    }
  md << "\n## Plots\n\n";
  for (const auto& p : plots) md << "- [plots/" << p << "](plots/" << p << ")\n";
  for (const auto& n : notes) md << "- " << n << "\n";
  md << "\n## How these numbers are made\n\n"
     << "- J/J̃ is the flux along the wave direction over J̃ = N c / L (docs/paper-notes.md).\n"
     << "- J_st/J̃ of a run: mean of J/J̃ over the last quarter of the run; the table gives the mean over runs "
        "and its standard error.\n"
     << "- τ of a run: the crossing of a line fitted to J/J̃ over [T, t20 − T/2] (before the transition) and one "
        "fitted over [t20, t80] (the transition), where t20, t80 are when J/J̃ smoothed over one wave period T "
        "has covered 20 % and 80 % of the jump from its level over [T, 3T] to its stationary level; no "
        "transition when the jump is below 0.4 or the flow settles only in the last quarter. ⟨τ⟩ and "
        "χ_τ = ⟨τ²⟩ − ⟨τ⟩² are over the runs with a transition.\n"
     << "- χ_J(t) = (⟨J²⟩ − ⟨J⟩²)/J̃² over the runs (1/M); χ_J^max is the peak after a moving average over one "
        "wave period.\n"
     << "- w_c: bracketed by the neighbouring widths with the largest change of J_st/J̃ (at least 0.25), "
        "reported as midpoint ± half the spacing. w_c' the same for comoving starts.\n"
     << "- α: least-squares fit of log⟨τ⟩ = log A − α log(w_c − w) with w_c free (scanned), over the widths below "
        "the jump where every run had a transition.\n";
  const std::string path = (fs::path(dir) / "report.md").string();
  std::ofstream(path) << md.str();
  return path;
}

} // namespace perigran::analysis
