// `perigran phase-line`: w_c along one parameter of a scene, one find-wc search a value
// (find_wc.h), and the straight line w_c = w_0 + s · value through the values that have a w_c.
// The paper's Fig. 4 (b) (w_c ≃ −3.75 ε̇ + w_max, "at least for ε̇ < 0.4") and Fig. 5 (c)
// (w_c ≃ 2.2 at ε̇ = 0.183, "almost independent of the density") are such lines.
//
// The folder: DIR/phase-line.txt holds the settings (scene and its text's hash, the key and its
// values, --set, precision, runs per width, budget); DIR/<key>=<value>/ is the find-wc search of
// that value (its own find-wc.txt), so the same command resumes every search where it stopped.
// A value without a τ-divergence answer (find-wc's exit 1: no fit, an error above the precision,
// or a fit the runs contradict) enters the line only as the runs' own bracket, never as a point.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "analysis/critical_width.h"
#include "analysis/find_wc.h"
#include "analysis/plots.h"
#include "analysis/scaling_collapse.h"

namespace perigran::analysis {

// The parameters a phase line may vary: scene keys that move w_c and take one number.
inline constexpr const char* kPhaseLineKeys[] = {"control.strain_rate", "control.density",
                                                 "tube.length", "contact.eta"};

struct PhaseLineOptions {
  std::string scene_path;             // as given; made absolute
  std::string key;                    // one of kPhaseLineKeys
  std::vector<double> values;         // in the order given
  std::vector<std::string> overrides; // --set, for every search (not the varied key)
  double precision = 0.01;            // find-wc's, for every value
  int runs_per_width = 8;
  int jobs = 1;
  int max_runs = 1500; // find-wc's budget, per value
  std::string out_dir;
  std::string executable; // perigran, for the `perigran run` children
  std::function<void(const std::string&)> say;
};

// "--vary KEY=v1,v2,…" into options.key and options.values. Throws SweepError naming the text
// and what was expected: a key phase-line does not vary, a value that is not a number, a value
// given twice, fewer than two values.
void parse_vary(const std::string& text, PhaseLineOptions& options);

// The folder name of one value's search: "<key>=<value>" with the value as %.6g prints it.
std::string phase_line_value_dir(const std::string& key, double value);

// One value's search and what the line takes from it.
struct PhaseLinePoint {
  double value = 0;
  std::string dir; // DIR/<key>=<value>
  FindWcResult search;
  bool has_w_c = false; // find-wc answered: w_c ± error, a point of the line
  double w_c = 0, w_c_error = 0;
  double pull = 0; // (w_c − line) / error, for points with has_w_c and a fitted line
  // Bracket only (has_w_c false): the line at this value inside the runs' bracket?
  bool line_in_bracket = false;
};

struct PhaseLineFit {
  bool ok = false; // >= 2 values with a w_c
  int points = 0, dof = 0;
  double w_0 = 0, w_0_error = 0, slope = 0, slope_error = 0; // weighted least squares, 1/σ²
  double chi2 = 0, p_value = 1; // χ² and P(χ²_dof >= it); p = 1 with dof 0
  bool errors_scaled = false;   // χ²/dof > 1: the errors are scaled by sqrt(χ²/dof)
  bool is_line =
      false;           // dof >= 1, p >= 0.01, every bracket holds the line (within 2 of its errors)
  std::string verdict; // in words: a line, or where it is not
};

struct PhaseLineResult {
  std::string key;
  std::vector<PhaseLinePoint> points; // in the order of the values given
  PhaseLineFit line;
  // With key control.strain_rate: the paper's slope −3.75 with w_max fitted to the points.
  bool paper_slope = false;
  double w_max = 0, w_max_error = 0, paper_chi2 = 0;
  // With key control.strain_rate: Figs. 3 and 7 (b) the paper's way, the joint collapse over the
  // searches' widths (scaling_collapse.h), every w_c checked against that search's runs.
  bool has_collapses = false;
  StrainRateCollapses collapses;
  int runs_total = 0, runs_run = 0, runs_reused = 0;
  double cpu_seconds = 0, cpu_seconds_all = 0, wall_seconds = 0; // summed over the searches
  std::vector<std::string> notes;
  std::string report_path;
  std::vector<std::string> plots, plot_notes;
};

// The straight line through the points that have a w_c (weighted least squares, weights 1/σ²;
// errors from fit_linear, scaled by sqrt(χ²/dof) where that exceeds 1), its χ²/dof and p-value,
// each point's pull, and whether each bracket-only value's bracket holds the line.
PhaseLineFit fit_phase_line(std::vector<PhaseLinePoint>& points, const std::string& key);

// Runs every value's search into options.out_dir/<key>=<value>, fits the line, writes
// DIR/report.md and DIR/plots/. Throws SweepError (bad input: exit status 2) naming the input,
// its value and what was expected: a value the scene refuses, a --set of the varied key, a folder
// that holds another phase line (naming the setting that differs) or files phase-line did not
// write. A search's own failure (runs that failed, an interruption) propagates.
PhaseLineResult run_phase_line(const PhaseLineOptions& options);

// w_c against the value (points with error bars, brackets as bars without a point, the line) and
// every value's ⟨τ⟩ against w. Returns the layouts and appends the paths written.
std::vector<Layout> phase_line_figures(const PhaseLineResult& result, const std::string& plots_dir,
                                       std::vector<std::string>& written);

std::string phase_line_report(const PhaseLineResult& result, const PhaseLineOptions& options);

} // namespace perigran::analysis
