#include "analysis/phase_line.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/report.h"
#include "analysis/study_folder.h"
#include "analysis/sweep_plan.h"
#include "sim/scene/scene.h"

namespace perigran::analysis {

namespace fs = std::filesystem;

namespace {

std::string format(const char* pattern, double v) {
  return report_number(pattern, v);
}
std::string g(double v) {
  return format("%.6g", v);
}
std::string pm(double v, double e) {
  return format("%.4f", v) + " ± " + format("%.4f", e);
}

// The symbol of the varied key, for the figures and the report.
std::string symbol(const std::string& key) {
  if (key == "control.strain_rate") return "ε̇";
  if (key == "control.density") return "ρ̄";
  if (key == "tube.length") return "L";
  if (key == "contact.eta") return "η";
  return key;
}

std::string joined(const std::vector<std::string>& v, const std::string& empty) {
  std::string s;
  for (const auto& x : v)
    s += (s.empty() ? "" : " ") + x;
  return s.empty() ? empty : s;
}

std::vector<std::pair<std::string, std::string>> settings(const PhaseLineOptions& o,
                                                          const std::string& scene_text) {
  std::string values;
  for (double v : o.values)
    values += (values.empty() ? "" : ",") + g(v);
  return {{"format", "perigran-phase-line 1"},
          {"scene", o.scene_path},
          {"scene text (FNV-1a)", fnv1a_hex(scene_text)},
          {"--vary", o.key + "=" + values},
          {"--set", joined(o.overrides, "(none)")},
          {"precision", g(o.precision)},
          {"runs per width", std::to_string(o.runs_per_width)},
          {"max runs", std::to_string(o.max_runs)}};
}

// The joint collapses over the searches' widths: τ where every run had a transition (find-wc's
// widths in its fit), t80 where every run reached the jammed level, χ_J^max at every width.
void fit_search_collapses(PhaseLineResult& r) {
  std::vector<CollapseRate> tau_rates, t80_rates;
  double two_a = 0;
  for (const auto& p : r.points) {
    CollapseRate tau{p.value, {}}, t80{p.value, {}};
    two_a = std::max(two_a, 2 * p.search.a);
    for (const auto& width : p.search.widths) {
      EnsembleWidths w = collapse_widths(width.summary, width.w, width.in_fit);
      tau.widths.push_back(std::move(w.tau)), t80.widths.push_back(std::move(w.t80));
    }
    tau_rates.push_back(std::move(tau)), t80_rates.push_back(std::move(t80));
  }
  r.collapses = fit_strain_rate_collapses(tau_rates, t80_rates, two_a, [&](double rate) {
    std::vector<WidthRuns> outcomes;
    for (const auto& p : r.points)
      if (p.value == rate)
        for (const auto& width : p.search.widths)
          outcomes.push_back(width.outcome);
    return outcomes;
  });
  r.has_collapses = true;
}

} // namespace

void parse_vary(const std::string& text, PhaseLineOptions& o) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw SweepError("--vary " + text +
                     ": expected KEY=v1,v2,... (for example "
                     "control.strain_rate=0.365,0.183)");
  o.key = text.substr(0, eq);
  bool known = false;
  std::string keys;
  for (const char* k : kPhaseLineKeys) {
    known = known || o.key == k;
    keys += (keys.empty() ? "" : ", ") + std::string(k);
  }
  if (!known)
    throw SweepError("--vary " + text + ": the key " + o.key + " is not one phase-line varies; " +
                     "expected one of " + keys);
  o.values.clear();
  std::stringstream list(text.substr(eq + 1));
  std::string item;
  while (std::getline(list, item, ',')) {
    std::size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !std::isfinite(v))
      throw SweepError("--vary " + text + ": the value \"" + item + "\" is not a number; " +
                       "expected numbers separated by commas");
    for (double before : o.values)
      if (g(before) == g(v))
        throw SweepError("--vary " + text + ": the value " + g(v) +
                         " is given twice; expected distinct values");
    o.values.push_back(v);
  }
  if (o.values.size() < 2)
    throw SweepError("--vary " + text + ": " + std::to_string(o.values.size()) +
                     " value(s); expected at least two (a line needs two points)");
}

std::string phase_line_value_dir(const std::string& key, double value) {
  return key + "=" + g(value);
}

PhaseLineFit fit_phase_line(std::vector<PhaseLinePoint>& points, const std::string& key) {
  PhaseLineFit f;
  std::vector<double> x, y, sigma;
  for (const auto& p : points)
    if (p.has_w_c) x.push_back(p.value), y.push_back(p.w_c), sigma.push_back(p.w_c_error);
  f.points = static_cast<int>(x.size());
  const std::string s = symbol(key);
  if (x.size() < 2) {
    f.verdict = "no line: " + std::to_string(x.size()) +
                " value(s) with a w_c (τ divergence); a line needs two";
    return f;
  }
  const LinearFit line = fit_linear(x, y, sigma);
  if (!line.ok) {
    f.verdict = "no line: the values with a w_c do not determine one";
    return f;
  }
  f.ok = true;
  f.w_0 = line.intercept, f.slope = line.slope;
  f.w_0_error = line.intercept_error, f.slope_error = line.slope_error;
  f.chi2 = line.chi2;
  f.dof = f.points - 2;
  f.errors_scaled = f.dof > 0 && f.chi2 / f.dof > 1;
  f.p_value = chi2_survival(f.chi2, f.dof);
  // The line's own error at x: sqrt((Sxx − 2 x Sx + x² S)/Δ), scaled as fit_linear scales.
  double S = 0, Sx = 0, Sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = 1 / (sigma[i] * sigma[i]);
    S += w, Sx += w * x[i], Sxx += w * x[i] * x[i];
  }
  const double scale = f.errors_scaled ? std::sqrt(f.chi2 / f.dof) : 1;
  auto line_error = [&](double v) {
    return scale * std::sqrt(std::max(0.0, (Sxx - 2 * v * Sx + v * v * S) / (S * Sxx - Sx * Sx)));
  };
  std::vector<std::string> off, outside;
  for (auto& p : points) {
    const double at = f.w_0 + f.slope * p.value;
    if (p.has_w_c) {
      p.pull = (p.w_c - at) / p.w_c_error;
      if (std::fabs(p.pull) > 2)
        off.push_back(s + " = " + g(p.value) + " (" + format("%+.1f", p.pull) + " errors)");
      continue;
    }
    const RunBracket& b = p.search.bracket;
    if (!b.has_lower && !b.has_upper) continue; // no bracket: nothing to hold the line to
    const double margin = 2 * line_error(p.value);
    p.line_in_bracket = (!b.has_lower || at + margin >= b.w_all_jammed) &&
                        (!b.has_upper || at - margin <= b.w_none_jammed);
    if (!p.line_in_bracket)
      outside.push_back(s + " = " + g(p.value) + " (the line gives " + format("%.4f", at) + " ± " +
                        format("%.4f", margin / 2) + ", the runs bracket w_c in [" +
                        (b.has_lower ? g(b.w_all_jammed) : std::string("—")) + ", " +
                        (b.has_upper ? g(b.w_none_jammed) : std::string("—")) + "])");
  }
  auto list = [](const std::vector<std::string>& v) {
    std::string t;
    for (std::size_t i = 0; i < v.size(); ++i)
      t += (i == 0 ? "" : i + 1 == v.size() ? " and " : ", ") + v[i];
    return t;
  };
  if (f.dof == 0) {
    f.verdict = "two values with a w_c: the line goes through both, nothing tests it";
  } else {
    f.is_line = f.p_value >= 0.01 && outside.empty();
    f.verdict = f.p_value >= 0.01
                    ? "a line within the errors (χ²/dof = " + format("%.2f", f.chi2 / f.dof) +
                          ", p = " + format("%.2g", f.p_value) + ")"
                    : "not a line within the errors (χ²/dof = " + format("%.2f", f.chi2 / f.dof) +
                          ", p = " + format("%.2g", f.p_value) + ")" +
                          (off.empty() ? "" : ": off it by more than 2 errors at " + list(off));
  }
  if (!outside.empty()) f.verdict += "; the line misses the runs' bracket at " + list(outside);
  return f;
}

PhaseLineResult run_phase_line(const PhaseLineOptions& given) {
  const auto wall_start = std::chrono::steady_clock::now();
  PhaseLineOptions o = given;
  bool known = false;
  for (const char* k : kPhaseLineKeys)
    known = known || o.key == k;
  if (!known)
    throw SweepError("--vary: the key " + o.key + " is not one phase-line varies; expected " +
                     "control.strain_rate, control.density, tube.length or contact.eta");
  if (o.values.size() < 2) throw SweepError("--vary " + o.key + ": expected at least two values");
  for (const auto& s : o.overrides)
    if (s.rfind(o.key + "=", 0) == 0)
      throw SweepError("--set " + s + ": sets the key --vary varies (" + o.key +
                       "); expected it in --vary only");
  check_search_options(o.precision, o.runs_per_width, o.jobs, o.max_runs, o.out_dir);
  const std::string scene_text = read_search_scene(o.scene_path);
  // Every value must make a scene before any run starts (the message names key, value, range).
  for (double v : o.values) {
    std::vector<std::string> sets = o.overrides;
    sets.push_back(o.key + "=" + g(v));
    try {
      (void)load_scene_file(o.scene_path, sets);
    } catch (const std::exception& e) {
      throw SweepError("--vary " + o.key + "=" + g(v) + ": " + e.what());
    }
  }
  adopt_settings_folder(o.out_dir, "phase-line.txt", settings(o, scene_text), "phase-line");

  PhaseLineResult r;
  r.key = o.key;
  for (double v : o.values) {
    PhaseLinePoint p;
    p.value = v;
    p.dir = (fs::path(o.out_dir) / phase_line_value_dir(o.key, v)).string();
    FindWcOptions f;
    f.scene_path = o.scene_path;
    f.overrides = o.overrides;
    f.overrides.push_back(o.key + "=" + g(v));
    f.precision = o.precision, f.runs_per_width = o.runs_per_width, f.jobs = o.jobs;
    f.max_runs = o.max_runs, f.out_dir = p.dir, f.executable = o.executable;
    const std::string prefix = o.key + "=" + g(v) + ": ";
    if (o.say) {
      f.say = [&o, prefix](const std::string& line) { o.say(prefix + line); };
      o.say(prefix + "find-wc into " + p.dir);
    }
    p.search = find_critical_width(f);
    p.has_w_c = p.search.answered;
    if (p.has_w_c) p.w_c = p.search.w_c, p.w_c_error = p.search.w_c_error;
    r.runs_total += p.search.runs_total, r.runs_run += p.search.runs_run;
    r.runs_reused += p.search.runs_reused;
    r.cpu_seconds += p.search.cpu_seconds, r.cpu_seconds_all += p.search.cpu_seconds_all;
    r.points.push_back(std::move(p));
  }
  r.line = fit_phase_line(r.points, o.key);
  if (o.key == "control.strain_rate") {
    // The paper's line, w_c ≃ −3.75 ε̇ + w_max: w_max = weighted mean of w_c + 3.75 ε̇.
    double sw = 0, swx = 0;
    for (const auto& p : r.points)
      if (p.has_w_c) {
        const double weight = 1 / (p.w_c_error * p.w_c_error);
        sw += weight, swx += weight * (p.w_c + 3.75 * p.value);
      }
    if (sw > 0) {
      r.paper_slope = true;
      r.w_max = swx / sw, r.w_max_error = 1 / std::sqrt(sw);
      for (const auto& p : r.points)
        if (p.has_w_c)
          r.paper_chi2 += std::pow((p.w_c - (r.w_max - 3.75 * p.value)) / p.w_c_error, 2);
    }
  }
  if (o.key == "control.strain_rate") fit_search_collapses(r);
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  draw_search_figures(
      o.out_dir, [&](const std::string& dir) { phase_line_figures(r, dir, r.plots); },
      r.plot_notes);
  r.report_path = (fs::path(o.out_dir) / "report.md").string();
  std::ofstream report(r.report_path);
  report << phase_line_report(r, o);
  if (!report) throw SweepError(r.report_path + ": cannot be written");
  return r;
}

std::vector<Layout> phase_line_figures(const PhaseLineResult& r, const std::string& plots_dir,
                                       std::vector<std::string>& written) {
  std::vector<Layout> layouts;
  const std::string s = symbol(r.key);
  auto save = [&](const Figure& f, const std::string& name) {
    if (f.curves.empty()) return;
    const std::string path = (fs::path(plots_dir) / name).string();
    layouts.push_back(save_png(f, path));
    written.push_back(path);
  };
  double v_lo = HUGE_VAL, v_hi = -HUGE_VAL;
  for (const auto& p : r.points)
    v_lo = std::min(v_lo, p.value), v_hi = std::max(v_hi, p.value);
  const double cap = 0.015 * std::max(v_hi - v_lo, 1e-9);
  {
    Figure f;
    f.title = "Critical width against " + s;
    f.subtitle = "find-wc per value; a bar without a point: no w#dc#u, the runs' bracket";
    f.x_label = s, f.y_label = "w#dc#u";
    Curve answered;
    answered.points = true, answered.line = false, answered.color = 2,
    answered.label = "w#dc#u ± error";
    for (const auto& p : r.points)
      if (p.has_w_c) {
        answered.x.push_back(p.value), answered.y.push_back(p.w_c);
        answered.y_error.push_back(p.w_c_error);
      }
    if (!answered.x.empty()) f.curves.push_back(answered);
    // A bracket: a vertical bar with a cap at each end it has; an open end is dashed to the
    // axis' edge region (a short stub), never a point.
    bool labelled = false;
    for (const auto& p : r.points) {
      if (p.has_w_c) continue;
      const RunBracket& b = p.search.bracket;
      if (!b.has_lower && !b.has_upper) continue;
      const double stub = 0.05;
      const double lo = b.has_lower ? b.w_all_jammed : b.w_none_jammed - stub;
      const double hi = b.has_upper ? b.w_none_jammed : b.w_all_jammed + stub;
      Curve bar;
      bar.color = 3, bar.x = {p.value, p.value}, bar.y = {lo, hi};
      if (!(b.has_lower && b.has_upper)) bar.line_style = 2;
      if (!labelled) bar.label = "no w#dc#u: the runs' bracket", labelled = true;
      f.curves.push_back(bar);
      for (bool lower : {true, false}) {
        if (lower ? !b.has_lower : !b.has_upper) continue;
        Curve end;
        end.color = 3, end.x = {p.value - cap, p.value + cap};
        end.y = std::vector<double>(2, lower ? lo : hi);
        f.curves.push_back(end);
      }
    }
    if (r.line.ok) {
      Curve line;
      line.color = 1, line.line_style = 2;
      line.x = {v_lo, v_hi};
      line.y = {r.line.w_0 + r.line.slope * v_lo, r.line.w_0 + r.line.slope * v_hi};
      line.label = "fit: w#dc#u = " + format("%.3f", r.line.w_0) + " " +
                   (r.line.slope < 0 ? "− " : "+ ") + format("%.3f", std::fabs(r.line.slope)) +
                   " " + s;
      if (r.line.dof > 0) line.label += ", χ²/dof = " + format("%.2g", r.line.chi2 / r.line.dof);
      f.curves.push_back(line);
    }
    if (r.paper_slope) {
      Curve paper;
      paper.color = 5, paper.line_style = 3;
      paper.x = {v_lo, v_hi};
      paper.y = {r.w_max - 3.75 * v_lo, r.w_max - 3.75 * v_hi};
      paper.label = "paper's slope −3.75";
      f.curves.push_back(paper);
    }
    if (r.points.size() == 1 || !(v_hi > v_lo)) {
      f.x_min = v_lo - 1, f.x_max = v_hi + 1;
    } else {
      f.x_min = v_lo - 0.08 * (v_hi - v_lo), f.x_max = v_hi + 0.08 * (v_hi - v_lo);
    }
    save(f, "w_c_vs_" + r.key.substr(r.key.find('.') + 1) + ".png");
  }
  {
    Figure f;
    f.title = "Transition time against the width, per " + s;
    f.subtitle = "circles, joined: the widths of the τ fit; squares: τ measured, not in the fit";
    f.x_label = "w", f.y_label = "⟨τ⟩";
    f.log_y = true;
    std::size_t k = 0;
    for (const auto& p : r.points) {
      Curve in, out;
      in.color = out.color = palette_color(k++);
      in.points = out.points = true, in.line = true, out.line = false, out.symbol = 2;
      in.label = s + " = " + g(p.value);
      for (const auto& x : p.search.widths) {
        if (!std::isfinite(x.tau_mean) || !(x.tau_mean > 0)) continue;
        Curve& c = x.in_fit ? in : out;
        c.x.push_back(x.w), c.y.push_back(x.tau_mean);
        c.y_error.push_back(std::isfinite(x.tau_error) ? std::min(x.tau_error, 0.9 * x.tau_mean)
                                                       : 0);
      }
      if (!in.x.empty()) f.curves.push_back(in);
      if (!out.x.empty()) {
        if (in.x.empty()) out.label = in.label + " (none in a fit)";
        f.curves.push_back(out);
      }
    }
    save(f, "tau_vs_w.png");
  }
  // Fig. 3 (b): the collapse of the widths in the τ fits, with ν held at 3/2 and with ν free.
  for (const JointCollapse* c : {&r.collapses.joint_paper_nu, &r.collapses.joint}) {
    if (!r.has_collapses || !c->ok) continue;
    Figure f;
    f.title = std::string(c->nu_fixed ? "Collapse with ν = 3/2: " : "Collapse, ν fitted: ") +
              "ν = " + format("%.2f", c->nu) + ", ζ = " + format("%.2f", c->f.prefactor);
    f.subtitle = c->determined() ? "w#dc#u(ε̇), ν, ζ: the joint fit; dashed: f"
                                 : "the best fit, which the data do not determine";
    f.x_label = "x = (w#dc#u − w) / ε̇#uν#d", f.y_label = "⟨τ⟩ ε̇#uζ#d";
    f.log_x = f.log_y = true;
    double x_lo = HUGE_VAL, x_hi = 0;
    std::size_t k = 0;
    for (const auto& p : r.points) {
      const int i = c->index_of(p.value);
      const int color = palette_color(k), symbol = 1 + static_cast<int>(k % 4);
      ++k;
      if (i < 0) continue;
      Curve points;
      points.points = true, points.line = false, points.color = color, points.symbol = symbol;
      points.label = s + " = " + g(p.value);
      for (const auto& x : p.search.widths) {
        if (!x.in_fit || !(x.tau_mean > 0) || !(c->w_c[i] > x.w)) continue;
        const double u = (c->w_c[i] - x.w) / std::pow(p.value, c->nu);
        points.x.push_back(u), points.y.push_back(x.tau_mean * std::pow(p.value, c->f.prefactor));
        x_lo = std::min(x_lo, u), x_hi = std::max(x_hi, u);
      }
      if (!points.x.empty()) f.curves.push_back(points);
    }
    if (x_hi > x_lo) {
      Curve curve;
      for (int j = 0; j <= 40; ++j) {
        const double u = x_lo * std::pow(x_hi / x_lo, j / 40.0);
        curve.x.push_back(u), curve.y.push_back(std::pow(10.0, c->f.log10_value(u)));
      }
      curve.color = 1, curve.line_style = 2;
      curve.label = "fitted f: α = " + format("%.2f", c->f.power) +
                    ", decay b = " + format("%.2g", c->f.decay);
      f.curves.push_back(curve);
    }
    save(f, c->nu_fixed ? "tau_collapse_paper_nu.png" : "tau_collapse_fitted.png");
  }
  return layouts;
}

std::string phase_line_report(const PhaseLineResult& r, const PhaseLineOptions& o) {
  std::ostringstream md;
  const std::string s = symbol(r.key);
  auto bracket_text = [](const RunBracket& b) {
    if (b.has_lower && b.has_upper)
      return "between w = " + g(b.w_all_jammed) + " (every run jammed) and " + g(b.w_none_jammed) +
             " (no run jammed by t = " + g(b.horizon) + ")";
    return "not closed (lower " + (b.has_lower ? g(b.w_all_jammed) : std::string("—")) +
           ", upper " + (b.has_upper ? g(b.w_none_jammed) : std::string("—")) + ")";
  };
  md << "# perigran phase-line\n\nScene `" << o.scene_path << "`";
  for (const auto& x : o.overrides)
    md << " `--set " << x << "`";
  md << "; w_c against " << r.key << " (" << s << ") at " << r.points.size()
     << " values; find-wc per value with precision " << g(o.precision) << ", " << o.runs_per_width
     << " runs per width.\n\n## Summary\n\n";
  int answered = 0;
  for (const auto& p : r.points)
    answered += p.has_w_c;
  md << "    w_c(" << r.key << "): " << answered << " of " << r.points.size()
     << " values with a w_c (tau divergence); the others bracketed by their runs only\n";
  for (const auto& p : r.points) {
    md << "    " << r.key << " = " << g(p.value) << ": ";
    if (p.has_w_c)
      md << "w_c = " << pm(p.w_c, p.w_c_error) << " (" << p.search.w_c_source << " fit over "
         << p.search.fit.points << " widths); runs' bracket " << bracket_text(p.search.bracket)
         << "\n";
    else
      md << "no w_c (tau divergence): " << p.search.why_not << "; runs' bracket "
         << bracket_text(p.search.bracket) << "\n";
  }
  if (r.line.ok)
    md << "    line: w_c = (" << pm(r.line.w_0, r.line.w_0_error) << ") + ("
       << pm(r.line.slope, r.line.slope_error) << ") " << s << " over " << r.line.points
       << " values"
       << (r.line.dof > 0
               ? ", chi2/dof = " + format("%.2f", r.line.chi2) + "/" + std::to_string(r.line.dof)
               : "")
       << (r.line.errors_scaled ? " (errors scaled by sqrt(chi2/dof))" : "") << "\n";
  md << "    line: " << r.line.verdict << "\n";
  if (r.paper_slope)
    md << "    the paper's slope −3.75 (w_c ≃ −3.75 ε̇ + w_max): w_max = "
       << pm(r.w_max, r.w_max_error) << ", chi2 = " << format("%.1f", r.paper_chi2) << " over "
       << r.line.points << " values\n";
  for (const auto& p : r.points)
    for (const auto& c : p.search.contradictions)
      md << "    flag: " << r.key << " = " << g(p.value)
         << ": the τ-divergence w_c contradicts the runs: " << c.text << "\n";
  if (r.has_collapses)
    for (const auto& line : collapse_summary_lines(r.collapses))
      md << "    " << line << "\n";
  md << "    spent: " << r.runs_total << " runs (" << r.runs_run << " run now, " << r.runs_reused
     << " reused); CPU time " << format("%.1f", r.cpu_seconds) << " s this time ("
     << format("%.1f", r.cpu_seconds_all) << " s over every invocation), wall "
     << format("%.1f", r.wall_seconds) << " s\n";

  md << "\n## Per value\n\n| " << s
     << " | w_c (τ divergence) | fit | widths in the fit | the runs' bracket | horizon t | pull "
        "| widths | runs | CPU s | search |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : r.points) {
    const RunBracket& b = p.search.bracket;
    md << "| " << g(p.value) << " | "
       << (p.has_w_c ? pm(p.w_c, p.w_c_error) : std::string("— (bracket only)")) << " | "
       << (p.search.w_c_source.empty() ? "—" : p.search.w_c_source) << " | " << p.search.fit.points
       << " | [" << (b.has_lower ? g(b.w_all_jammed) : "—") << ", "
       << (b.has_upper ? g(b.w_none_jammed) : "—") << "] | " << (b.has_upper ? g(b.horizon) : "—")
       << " | "
       << (p.has_w_c && r.line.ok ? format("%+.2f", p.pull)
           : r.line.ok && (b.has_lower || b.has_upper)
               ? (p.line_in_bracket ? "in bracket" : "outside bracket")
               : "—")
       << " | " << p.search.widths.size() << " | " << p.search.runs_total << " | "
       << format("%.0f", p.search.cpu_seconds_all) << " | `" << fs::path(p.dir).filename().string()
       << "/report.md` |\n";
  }
  md << "\nPull: (w_c − line) / error. A value without a w_c enters the line only through its "
        "bracket: \"in bracket\" when the line, within 2 of its own errors, passes between its "
        "ends.\n";
  bool any_why = false;
  for (const auto& p : r.points)
    if (!p.has_w_c) {
      if (!any_why) md << "\n## Why some values have no w_c\n\n", any_why = true;
      md << "- " << s << " = " << g(p.value) << ": " << p.search.why_not;
      if (!p.search.finding.empty()) md << "; transition: " << p.search.finding;
      if (!p.search.w_c_source.empty())
        md << " (its fit, not an answer: " << pm(p.search.w_c, p.search.w_c_error) << ", "
           << p.search.w_c_source << ")";
      md << "\n";
    }
  if (r.has_collapses) {
    const StrainRateCollapses& c = r.collapses;
    md << "\n## The joint collapse (Figs. 3 and 7 (b), the paper's way)\n\n"
          "w_c(ε̇), ν and ζ from one collapse τ ≃ ε̇^−ζ f((w_c − w)/ε̇^ν) over the searches' "
          "widths (docs/analysis.md, \"The joint collapse\"), beside each search's own w_c.\n\n"
          "| ε̇ | find-wc | joint, ν free | joint, ν = 3/2 | t80 collapse "
          "|\n|---|---|---|---|---|\n";
    for (const auto& p : r.points)
      md << "| " << g(p.value) << " | "
         << (p.has_w_c ? pm(p.w_c, p.w_c_error) : std::string("— (bracket only)")) << " | "
         << collapse_w_c_cell(c.joint, p.value) << " | "
         << collapse_w_c_cell(c.joint_paper_nu, p.value) << " | "
         << collapse_w_c_cell(c.joint_t80, p.value) << " |\n";
  }
  md << "\n## The line\n\nWeighted least squares (weights 1/σ², σ = each w_c's bootstrap error) "
        "over the values with a w_c; the errors of w_0 and s are the standard ones, scaled by "
        "sqrt(χ²/dof) where that exceeds 1. It is called a line when dof ≥ 1, "
        "P(χ²_dof ≥ χ²) ≥ 0.01 and the line (within 2 of its own errors) passes through every "
        "bracket-only value's bracket. "
        "The errors of the w_c are statistical only: the choice between a free α and α = 1 "
        "moves a w_c by more (each search's report gives both).\n\n"
     << "    " << r.line.verdict << "\n";
  md << search_report_tail(r.notes, r.plots, r.plot_notes)
     << "\nThe method: docs/find-wc.md (find-wc, and phase-line's section).\n";
  return md.str();
}

} // namespace perigran::analysis
