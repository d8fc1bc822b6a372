#include "accuracy/accuracy_report.h"

#include "analysis/plots.h"

#ifdef PERIGRAN_HAVE_PLPLOT
#include <plplot.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

namespace perigran::accuracy {

const char* const kCsvHeader =
    "integrator,wall,dt,restitution,energy_drift,jst_deviation,penetrations,seconds_per_time_unit,"
    "dt_factor,restitution_exact,restitution_mean_error,restitution_worst_error,energy_change,"
    "energy_time,energy_collisions,energy_escapes,jst_over_jtilde,jst_standard_error,jst_deviation_"
    "error,flow_time,flow_runs,"
    "escapes,notes";

namespace {

// %.*g, or "nan"/"inf" spelled the same everywhere (printf's spelling is implementation-defined).
std::string number(double value, int digits = 6) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text)
    out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string row_notes(const AccuracyRow& row) {
  std::string notes;
  auto add = [&](const char* what, const std::string& note) {
    if (note.empty()) return;
    if (!notes.empty()) notes += "; ";
    notes += std::string(what) + ": " + note;
  };
  add("restitution", row.restitution.note);
  add("energy", row.energy.note);
  add("flow", row.flow.note);
  return notes;
}

// " ± 1.2e-03", or nothing when there is no error estimate (one run, or the reference itself).
std::string with_error(double error) {
  if (!(error > 0) || !std::isfinite(error)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, " ± %.1e", error);
  return buffer;
}

// e = exp(−πη/√(2 − η²)) of the scene the study ran on, read back from a row that has it.
double exact_restitution(const StudyResult& study) {
  for (const AccuracyRow& r : study.rows)
    if (std::isfinite(r.restitution.mean_e)) return r.restitution.mean_e - r.restitution.mean_error;
  return kNaN;
}

} // namespace

std::string dt_label(double factor) {
  if (factor == 1) return "dt";
  if (factor < 1) return "dt/" + number(1 / factor, 3);
  return number(factor, 3) + "dt";
}

void write_csv(const std::filesystem::path& file, const StudyResult& study) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << kCsvHeader << "\n";
  for (const AccuracyRow& r : study.rows) {
    const double e_exact = r.restitution.mean_e - r.restitution.mean_error;
    out << to_string(r.integrator) << ',' << r.wall << ',' << number(r.dt, 17) << ','
        << number(r.restitution.mean_e, 10) << ',' << number(r.energy.drift_per_time) << ','
        << number(r.jst_deviation) << ',' << r.flow.penetrations << ','
        << number(r.flow.seconds_per_time_unit) << ',' << number(r.dt_factor) << ','
        << number(std::isfinite(e_exact) ? e_exact : kNaN, 10) << ','
        << number(r.restitution.mean_error) << ',' << number(r.restitution.worst_error) << ','
        << number(r.energy.relative_change) << ',' << number(r.energy.simulated_time) << ','
        << r.energy.collisions << ',' << r.energy.escapes << ','
        << number(r.flow.jst_over_jtilde, 8) << ',' << number(r.flow.jst_standard_error) << ','
        << number(r.jst_deviation_error) << ',' << number(r.flow.simulated_time) << ','
        << r.flow.runs << ',' << r.flow.escapes << ',' << csv_quoted(row_notes(r)) << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void write_markdown(const std::filesystem::path& file, const StudyResult& study,
                    const std::string& command) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  const StudyPlan& p = study.plan;
  out << "# perigran accuracy (" << p.name << ")\n\n"
      << "`" << command << "`, " << number(study.total_seconds, 3) << " s in all. dt = " << kPaperDt
      << " (the paper's step).\n\n"
      << "- **e**: restitution of a head-on pair collision, mean over " << p.restitution_phases
      << " contact phases (exact: e = exp(−πη/√(2 − η²)) = " << number(exact_restitution(study), 6)
      << "); **Δe** its mean error, **|Δe|max** the worst phase.\n"
      << "- **drift**: slope of (E(t) − E(0))/E(0) per unit time for " << p.energy_spheres
      << " elastic (η = 0) spheres in the paper's tube with the wall held still, over "
      << number(p.energy_time)
      << " time units; **ΔE/E** the change over the run; **collisions** the contacts that began.\n"
      << "- **J_st/J̃**: mean J/J̃ over the last half of a " << number(p.flow_time)
      << "-time-unit run of the paper's scene from rest, averaged over " << p.flow_seeds
      << " placements (± the standard error over them); **ΔJ_st** its deviation from the reference "
         "(velocity Verlet at the smallest step, same wall), ± the combined standard error.\n"
      << "- **pen.**: samples (every " << p.penetration_check_every
      << " steps) × spheres whose centre is beyond the wall spheres' centres (more than d/2 beyond "
         "the "
         "wall's inner surface); **esc.**: spheres a further diameter out.\n"
      << "- **s/T**: wall-clock seconds of stepping per unit of simulated time (one core, no "
         "outputs); "
         "load average "
      << number(study.load_at_start, 2) << " at the start, " << number(study.load_at_end, 2)
      << " at the end, on " << study.cores << " cores.\n\n";
  out << "| integrator | wall | dt | e | Δe | \\|Δe\\|max | drift (1/time) | ΔE/E | collisions | "
         "J_st/J̃ | ΔJ_st | pen. | "
         "esc. | s/T |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const AccuracyRow& r : study.rows) {
    out << "| " << to_string(r.integrator) << " | " << r.wall << " | " << dt_label(r.dt_factor)
        << " = " << number(r.dt, 4) << " | " << number(r.restitution.mean_e, 6) << " | "
        << number(r.restitution.mean_error, 3) << " | " << number(r.restitution.worst_error, 3)
        << " | " << number(r.energy.drift_per_time, 3) << " | "
        << number(r.energy.relative_change, 3) << " | " << r.energy.collisions << " | "
        << number(r.flow.jst_over_jtilde, 5) << with_error(r.flow.jst_standard_error) << " | "
        << number(r.jst_deviation, 2) << with_error(r.jst_deviation_error) << " | "
        << r.flow.penetrations << " | " << r.flow.escapes << " | "
        << number(r.flow.seconds_per_time_unit, 3) << " |\n";
  }
  std::vector<std::string> notes = study.notes;
  for (const AccuracyRow& r : study.rows) {
    const std::string n = row_notes(r);
    if (!n.empty())
      notes.push_back(std::string(to_string(r.integrator)) + ", " + r.wall + ", " +
                      dt_label(r.dt_factor) + ": " + n);
  }
  if (!notes.empty()) {
    out << "\nNotes:\n";
    for (const auto& n : notes)
      out << "- " << n << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

#ifdef PERIGRAN_HAVE_PLPLOT
namespace {

// Labels a log10 x axis from lo to hi (log10 of seconds) at 1, 2, 5 × 10^k, printed in ms.
void label_log_axis_in_ms(double lo, double hi) {
  for (int decade = static_cast<int>(std::floor(lo)) - 1; decade <= static_cast<int>(std::ceil(hi));
       ++decade) {
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      const double value = mantissa * std::pow(10.0, decade), position = std::log10(value);
      if (position < lo || position > hi) continue;
      char text[32];
      std::snprintf(text, sizeof text, "%g", value * 1e3);
      plmtex("b", 1.6, (position - lo) / (hi - lo), 0.5, text);
    }
  }
}

struct Panel {
  const char* y_label;
  const char* title;
  double (*value)(const AccuracyRow&);
};
const Integrator kIntegrators[] = {Integrator::ExplicitEuler, Integrator::SemiImplicitEuler,
                                   Integrator::VelocityVerlet};
const int kColours[] = {2, 3, 4}; // cmap0 entries set in open_stream: red, blue, green

// The figure: three panels side by side, as wide as the page (analysis::kFullWidthMm printed),
// text at analysis::kTextPoints there; positions in pixels from the top-left corner.
constexpr int kWidth = 1800, kHeight = 900;
constexpr double kPanelLeft = 150, kPanelRight = 565, kPanelTop = 62, kPanelBottom = 650;
double text_height_mm = 0; // PLplot's character height for that size, set in open_stream

void text_size(double scale) {
  plschr(text_height_mm, scale);
}

// A PLplot stream of our own (no state shared with other plots in the process), kWidth × kHeight.
PLINT open_stream(const std::filesystem::path& file) {
  PLINT previous_stream = 0, stream = 0;
  plgstrm(&previous_stream);
  plmkstrm(&stream);
  plsdev("pngcairo");
  plsfnam(file.c_str());
  plspage(0, 0, kWidth, kHeight, 0, 0);
  plscol0(0, 255, 255, 255);
  plscol0(1, 0, 0, 0);
  plscol0(2, 200, 40, 40);
  plscol0(3, 30, 80, 200);
  plscol0(4, 20, 150, 60);
  plscol0(5, 120, 120, 120);
  plinit();
  pladv(0);
  text_height_mm =
      analysis::character_height_mm(kWidth, analysis::kFullWidthMm, analysis::kTextPoints);
  text_size(1.0);
  return previous_stream;
}

// The log10 data window of one panel over every row (cost on x, the panel's error on y).
struct Window {
  double x_min = HUGE_VAL, x_max = -HUGE_VAL, y_min = HUGE_VAL, y_max = -HUGE_VAL, x_pad = 0,
         y_pad = 0;
};
Window panel_window(const StudyResult& study, const Panel& panel) {
  Window w;
  for (const AccuracyRow& r : study.rows) {
    const double x = r.flow.seconds_per_time_unit, y = panel.value(r);
    if (!(x > 0 && y > 0 && std::isfinite(x) && std::isfinite(y))) continue;
    w.x_min = std::min(w.x_min, std::log10(x)), w.x_max = std::max(w.x_max, std::log10(x));
    w.y_min = std::min(w.y_min, std::log10(y)), w.y_max = std::max(w.y_max, std::log10(y));
  }
  if (w.x_min > w.x_max) w.x_min = -3, w.x_max = 0;
  if (w.y_min > w.y_max) w.y_min = -6, w.y_max = 0;
  w.x_pad = std::max(0.15, 0.08 * (w.x_max - w.x_min)),
  w.y_pad = std::max(0.3, 0.08 * (w.y_max - w.y_min));
  return w;
}

// The statistical resolution of ΔJ_st, per wall model: twice the median combined standard error.
// Below its line a deviation is noise of the chaotic flow, not an integrator's error.
void draw_noise_levels(const StudyResult& study, const std::vector<std::string>& walls,
                       const Window& win) {
  std::vector<std::pair<double, std::size_t>> levels; // log10 of the level, wall
  for (std::size_t w = 0; w < walls.size(); ++w) {
    std::vector<double> errors;
    for (const AccuracyRow& r : study.rows)
      if (r.wall == walls[w] && r.jst_deviation_error > 0 && std::isfinite(r.jst_deviation_error))
        errors.push_back(r.jst_deviation_error);
    if (errors.empty()) continue;
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    levels.emplace_back(std::log10(2 * errors[errors.size() / 2]), w);
  }
  std::sort(levels.begin(), levels.end());
  const double height = win.y_max - win.y_min + 2 * win.y_pad;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const auto [level, w] = levels[k];
    const double xs[2] = {win.x_min - win.x_pad, win.x_max + win.x_pad}, ys[2] = {level, level};
    plcol0(5);
    pllsty(w == 0 ? 1 : 2);
    plline(2, xs, ys);
    // Labelled at the right end, clear of the y axis's numbers: the highest line's label above
    // it, the lower ones' below theirs, so that two close levels do not print over each other.
    const std::string label = "2σ noise, " + walls[w];
    const bool above = k + 1 == levels.size();
    plptex(win.x_max + 0.9 * win.x_pad, level + (above ? 0.035 : -0.045) * height, 0, 0, 1.0,
           label.c_str());
    pllsty(1);
  }
}

// One curve per integrator and wall model: error against cost over the step sizes.
void draw_curves(const StudyResult& study, const std::vector<std::string>& walls,
                 const Panel& panel) {
  for (int g = 0; g < 3; ++g) {
    for (std::size_t w = 0; w < walls.size(); ++w) {
      std::vector<double> xs, ys;
      for (const AccuracyRow& r : study.rows) {
        if (r.integrator != kIntegrators[g] || r.wall != walls[w]) continue;
        const double x = r.flow.seconds_per_time_unit, y = panel.value(r);
        if (!(x > 0 && y > 0 && std::isfinite(x) && std::isfinite(y))) continue;
        xs.push_back(std::log10(x)), ys.push_back(std::log10(y));
      }
      if (xs.empty()) continue;
      plcol0(kColours[g]);
      pllsty(w == 0 ? 1 : 2); // lattice solid, smooth dashed
      plwidth(2);
      plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
      plstring(static_cast<PLINT>(xs.size()), xs.data(), ys.data(), w == 0 ? "#(840)" : "#(841)");
      plwidth(1);
    }
  }
}

// One legend for the figure, below the panels: integrators by colour (columns), walls by line
// style (rows).
void draw_legend(const std::vector<std::string>& walls) {
  std::vector<std::string> texts;
  std::vector<PLINT> opts, text_colours, line_colours, line_styles, symbol_colours, symbol_numbers;
  std::vector<PLFLT> line_widths, symbol_scales;
  std::vector<const char*> symbols;
  for (int g = 0; g < 3; ++g) {
    for (std::size_t w = 0; w < walls.size(); ++w) {
      static const char* const names[] = {"explicit Euler", "semi-implicit Euler",
                                          "velocity Verlet"};
      texts.push_back(
          std::string(names[g]) + ", " +
          (walls[w] == kHertzCase ? std::string("lattice wall, Hertz") : walls[w] + " wall"));
      opts.push_back(PL_LEGEND_LINE | PL_LEGEND_SYMBOL);
      text_colours.push_back(1);
      line_colours.push_back(kColours[g]);
      line_styles.push_back(w == 0 ? 1 : 2);
      line_widths.push_back(2);
      symbol_colours.push_back(kColours[g]);
      symbol_scales.push_back(0.8);
      symbol_numbers.push_back(1);
      symbols.push_back(w == 0 ? "#(840)" : "#(841)");
    }
  }
  std::vector<const char*> text_pointers;
  for (const auto& t : texts)
    text_pointers.push_back(t.c_str());
  // At the bottom of the page, centred.
  plvpor(0, 1, 0, 1);
  plwind(0, 1, 0, 1);
  PLFLT legend_width = 0, legend_height = 0;
  pllsty(1);
  pllegend(&legend_width, &legend_height, PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_BOTTOM | PL_POSITION_INSIDE, 0.0, 12.0 / kHeight, 0.03, 0, 1, 1,
           static_cast<PLINT>(walls.size()), 3, static_cast<PLINT>(texts.size()), opts.data(), 0.8,
           1.0, 1.8, 0.0, text_colours.data(), text_pointers.data(), nullptr, nullptr, nullptr,
           nullptr, line_colours.data(), line_styles.data(), line_widths.data(),
           symbol_colours.data(), symbol_scales.data(), symbol_numbers.data(), symbols.data());
}

} // namespace

void write_plot(const std::filesystem::path& file, const StudyResult& study) {
  const Panel panels[] = {
      {"worst |e − e#dexact#u| over phases", "Restitution error",
       [](const AccuracyRow& r) { return r.restitution.worst_error; }},
      {"|energy drift| (per unit time)", "Elastic energy drift (η = 0)",
       [](const AccuracyRow& r) { return std::fabs(r.energy.drift_per_time); }},
      {"|J#dst#u/J̃ − reference|", "Flow-rate deviation",
       [](const AccuracyRow& r) { return std::fabs(r.jst_deviation); }},
  };
  std::vector<std::string> walls;
  for (const AccuracyRow& r : study.rows)
    if (std::find(walls.begin(), walls.end(), r.wall) == walls.end()) walls.push_back(r.wall);
  const PLINT previous_stream = open_stream(file);
  for (int k = 0; k < 3; ++k) {
    const Window win = panel_window(study, panels[k]);
    const double slot = k * kWidth / 3.0;
    plvpor((slot + kPanelLeft) / kWidth, (slot + kPanelRight) / kWidth, 1 - kPanelBottom / kHeight,
           1 - kPanelTop / kHeight);
    plwind(win.x_min - win.x_pad, win.x_max + win.x_pad, win.y_min - win.y_pad,
           win.y_max + win.y_pad);
    plcol0(1);
    pllsty(1);
    // x: log axis without PLplot's decade-only labels (the costs span about one decade);
    // labels at 1, 2, 5 × 10^k in milliseconds instead.
    plbox("bcglst", 0, 0, "bcglnstv", 0, 0);
    label_log_axis_in_ms(win.x_min - win.x_pad, win.x_max + win.x_pad);
    // The y label beyond numbers of up to five characters (10^-5), the title a little larger.
    plmtex("l", 6.2, 0.5, 0.5, panels[k].y_label);
    plmtex("b", 3.3, 0.5, 0.5, "wall-clock ms per time unit");
    text_size(analysis::kTitlePoints / analysis::kTextPoints);
    plmtex("t", 1.0, 0.5, 0.5, panels[k].title);
    text_size(1.0);
    if (k == 2) draw_noise_levels(study, walls, win);
    draw_curves(study, walls, panels[k]);
  }
  draw_legend(walls);
  // Which point is which step, said once instead of labels over the data: a smaller step costs
  // more, so along every curve the steps go from the largest (left) to the smallest (right).
  std::vector<double> factors;
  for (const AccuracyRow& r : study.rows)
    if (std::find(factors.begin(), factors.end(), r.dt_factor) == factors.end())
      factors.push_back(r.dt_factor);
  std::sort(factors.rbegin(), factors.rend());
  std::string steps;
  for (double f : factors)
    steps += (steps.empty() ? "" : ", ") + dt_label(f);
  const std::string note = "Along each curve, left to right: the time step " + steps +
                           " (dt = " + number(kPaperDt, 4) + ", the paper's)";
  plvpor(0, 1, 0, 1);
  plwind(0, 1, 0, 1);
  plcol0(1);
  // Under the x labels (about 3.3 character heights below the panels), over the legend.
  plptex(0.5, 1 - (kPanelBottom + 100) / kHeight, 0, 0, 0.5, note.c_str());
  plend1();
  plsstrm(previous_stream);
  if (!std::filesystem::exists(file)) throw std::runtime_error("PLplot wrote no " + file.string());
}
#else
void write_plot(const std::filesystem::path& file, const StudyResult&) {
  throw std::runtime_error(std::string(analysis::kPlotsMissing) + ": " + file.string() +
                           " was not drawn");
}
#endif

} // namespace perigran::accuracy
