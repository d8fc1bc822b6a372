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

#include "analysis/plots.h"
#include "analysis/report_plots.h"
#include "analysis/report_text.h"

namespace perigran::analysis {

namespace fs = std::filesystem;
using namespace report_text;

namespace {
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

// Figs. 3 and 7 (b) the paper's way: w_c per strain rate from each collapse beside the strain
// rate's own fit and its runs' bracket, and the exponents with their errors against the paper's.
void write_joint_collapse(std::ostream& md, const Analysis& a) {
  if (a.primary < 0) return;
  md << "\n## The joint collapse (Figs. 3 and 7 (b), the paper's way)\n\n"
     << "w_c(ε̇), ν and ζ fitted together on τ ≃ ε̇^−ζ f((w_c − w)/ε̇^ν) over the strain rates, "
        "as the paper determined w_c; beside them each strain rate's own fit (above) and the "
        "bracket its runs give. The t80 collapse is the same fit on the time each run first "
        "reaches the jammed level, which exists where the two-line τ does not (start-up jams).\n\n"
     << "| ε̇ | own τ fit | joint, ν free | joint, ν = 3/2 | t80 collapse | the runs' bracket | "
        "flagged widths (ν free) |\n|---|---|---|---|---|---|---|\n";
  const Series& primary = a.series[a.primary];
  for (const Series* s : rest_series_by_falling_rate(a, primary.density)) {
    std::string flagged;
    const int i = a.collapses.joint.index_of(s->strain_rate);
    if (i >= 0 && static_cast<std::size_t>(i) < a.collapses.joint_contradictions.size())
      for (const auto& c : a.collapses.joint_contradictions[i])
        flagged += (flagged.empty() ? "" : "; ") + c.text;
    const bool left_out = std::find(a.collapse_left_out.begin(), a.collapse_left_out.end(),
                                    s->strain_rate) != a.collapse_left_out.end();
    md << "| " << format("%g", s->strain_rate) << (left_out ? " (not in the collapses)" : "")
       << " | "
       << (s->w_c_source.empty() ? std::string("—")
                                 : with_error(s->w_c, s->w_c_error) + " (" + s->w_c_source + ")")
       << " | " << collapse_w_c_cell(a.collapses.joint, s->strain_rate) << " | "
       << collapse_w_c_cell(a.collapses.joint_paper_nu, s->strain_rate) << " | "
       << collapse_w_c_cell(a.collapses.joint_t80, s->strain_rate) << " | "
       << bracket_text(s->run_bracket) << " | "
       << (i < 0             ? "—"
           : flagged.empty() ? "none"
                             : flagged)
       << " |\n";
  }
  auto exponent = [](const JointCollapse& c, bool ok, double value, double error) {
    if (!c.ok || !ok) return std::string("—");
    return error > 0 ? with_error(value, error) : format("%.3g", value);
  };
  const JointCollapse* fits[] = {&a.collapses.joint, &a.collapses.joint_paper_nu};
  md << "\n| exponent | ν free | ν = 3/2 | paper |\n|---|---|---|---|\n";
  md << "| ν | "
     << (a.collapses.joint.ok ? (a.collapses.joint.nu_at_bound
                                     ? "at its bound (" + format("%.2f", a.collapses.joint.nu) + ")"
                                     : with_error(a.collapses.joint.nu, a.collapses.joint.nu_error))
                              : "—")
     << " | 3/2 (held) | 3/2 |\n";
  // Each exponent is the strain-rate exponent (prefactor) or the power of one scaling function.
  struct Row {
    const char* name;
    double paper;
    ScalingFunctionFit JointCollapse::*function;
    bool prefactor;
  };
  const Row rows[] = {
      {"ζ (τ ≃ ε̇^−ζ f)", PaperExponents::zeta, &JointCollapse::f, true},
      {"α (f ∼ x^−α)", PaperExponents::alpha, &JointCollapse::f, false},
      {"β (χ_τ ε̇^2ζ = g ∼ x^−β)", PaperExponents::beta, &JointCollapse::g, false},
      {"ξ (χ_J^max ∼ ε̇^ξ h)", PaperExponents::xi, &JointCollapse::h, true},
      {"γ (h ∼ x^−γ)", PaperExponents::gamma, &JointCollapse::h, false},
  };
  for (const Row& row : rows) {
    md << "| " << row.name;
    for (const JointCollapse* c : fits) {
      const ScalingFunctionFit& F = c->*row.function;
      const double value = row.prefactor ? F.prefactor : F.power;
      const double error = row.prefactor ? F.prefactor_error : F.power_error;
      md << " | " << exponent(*c, F.ok, value, error);
      if (c->ok && !c->determined())
        md << " (not determined)";
      else if (c->ok && F.ok && error > 0)
        md << " (" << format("%.1f", std::abs(value - row.paper) / error) << " σ)";
    }
    md << " | " << format("%g", row.paper) << (row.paper == PaperExponents::beta ? " (≈)" : "")
       << " |\n";
  }
  md << "| decay b of f | "
     << exponent(a.collapses.joint, a.collapses.joint.f.ok, a.collapses.joint.f.decay, 0) << " | "
     << exponent(a.collapses.joint_paper_nu, a.collapses.joint_paper_nu.f.ok,
                 a.collapses.joint_paper_nu.f.decay, 0)
     << " | \"might undergo exponential decay for x ≫ 1\" |\n";
  for (const JointCollapse* c : fits)
    if (!c->determined())
      md << "\n- " << (c == &a.collapses.joint ? "ν free" : "ν = 3/2")
         << ": not determined: " << c->note;
  if (a.collapses.joint_t80.ok && !a.collapses.joint_t80.determined())
    md << "\n- t80 collapse: not determined: " << a.collapses.joint_t80.note;
  md << "\n- χ²/dof of the τ fit: "
     << (a.collapses.joint.ok ? format("%.3g", a.collapses.joint.chi2 / a.collapses.joint.dof)
                              : "—")
     << " (ν free), "
     << (a.collapses.joint_paper_nu.ok
             ? format("%.3g", a.collapses.joint_paper_nu.chi2 / a.collapses.joint_paper_nu.dof)
             : "—")
     << " (ν = 3/2); points " << a.collapses.joint.points << "; x from "
     << format("%.3g", a.collapses.joint.x_min) << " to " << format("%.3g", a.collapses.joint.x_max)
     << " (ν free); bootstrap resamples " << a.collapses.joint.bootstrap << ".\n"
     << "- (n σ): how many of its errors the value lies from the paper's.\n";
  if (!a.collapses.joint.left_out.empty()) {
    md << "- no width where every run had a transition, so no τ in the collapse: ε̇ =";
    for (double r : a.collapses.joint.left_out)
      md << " " << format("%g", r);
    md << "\n";
  }
  if (!a.collapse_left_out.empty()) {
    md << "- not asked for (--collapse-rates): ε̇ =";
    for (double r : a.collapse_left_out)
      md << " " << format("%g", r);
    md << "\n";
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

std::string write_report(const std::string& given, const AnalysisOptions& options) {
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
  const Analysis a = analyze_results(r, options);
  std::vector<std::string> plots, notes;
  plot_all(r, a, fs::path(dir) / "plots", plots, notes);
  kymograph_per_point(r, dir, fs::path(dir) / "plots", plots, notes);

  std::ostringstream md;
  md << "# perigran analysis\n\nSource: `" << source << "` (" << r.points.size()
     << " points).\n\n## Summary\n\n";
  for (const auto& line : a.summary_lines)
    md << "    " << line << "\n";
  md << "\n## w_c per series (rest starts)\n\n"
     << "| series | w_c (τ divergence, free α) | α | w_c (α = 1) | χ²/dof (free α; α = 1) | "
        "widths in the fit | w_c (J_st jump) | run length |\n"
     << "|---|---|---|---|---|---|---|---|\n";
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
       << (d.ok && d.points > 3 ? format("%.3g", d.chi2 / (d.points - 3)) : "—") << "; "
       << (d.ok_alpha1 && d.points > 2 ? format("%.3g", d.chi2_alpha1 / (d.points - 2)) : "—")
       << " | " << d.points << " | "
       << (s.jump.found ? with_error(s.jump.w_c(), s.jump.uncertainty()) : "—") << " | "
       << format("%g", s.t_max) << " |\n";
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
  write_joint_collapse(md, a);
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
     << "- Joint collapse (Figs. 3, 7 (b); analysis/scaling_collapse.h): τ ≃ ε̇^−ζ f(x), x = "
        "(w_c(ε̇) − w)/ε̇^ν, with f ∝ x^−α e^−bx, fitted over the strain rates at once with every "
        "w_c(ε̇), ν, ζ, α and b free (and again with ν = 3/2); χ_τ ε̇^2ζ = g(x) with τ's ζ, and "
        "χ_J^max ε̇^−ξ = h(x), on that fit's w_c's and ν. Errors: a bootstrap over runs (100 "
        "resamples, fixed seed), the whole fit repeated. Without the decay b the data fix only "
        "αν − ζ, not ν and ζ apart: ν's error says how far the points reach the decay.\n";
  const std::string path = (fs::path(dir) / "report.md").string();
  std::ofstream(path) << md.str();
  return path;
}

} // namespace perigran::analysis
