// `perigran find-wc`: w_c of one scene without a grid of widths given. The method and its
// assumptions are in docs/find-wc.md; in short, with runs from rest that stop once jammed
// (run.stop_when = "jammed"):
//   1. bracket: probes of 2 runs at a first horizon (400 wave periods), 4 at a time inside
//      [lo, hi) (lo = 0.5 × 2a at first, hi = 2a, the straight tube), until the largest width
//      where both runs jammed and the smallest where neither did are 4 × the precision apart;
//   2. window: widths below that upper end, 2.5 × the precision apart, with M runs each, down to
//      the first width whose runs jam during their start-up (τ is not measurable there);
//   3. refine, until w_c (τ divergence, the rule of `perigran analyze`) has an error at most the
//      precision and no width contradicts it: a width whose outcome is mixed (some runs jammed by
//      the horizon, some not) gets its horizon doubled (the horizon grows only there, and at the
//      upper end when the fit puts w_c above it and predicts ⟨τ⟩ there beyond a third of the
//      horizon); a width the fit contradicts (critical_width.h) gets a new width between it and
//      the fitted widths; otherwise M more seeds go to the width whose runs, resampled alone,
//      move w_c most.
// Every run lives in DIR/w<w>/h<steps>/run-KKK (run_pool.h's `done` marks a finished run), so
// running the same search again into DIR replays its decisions on the runs already there.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/critical_width.h"
#include "analysis/ensemble.h"
#include "analysis/plots.h"

namespace perigran::analysis {

struct FindWcOptions {
  std::string scene_path;             // as given; made absolute
  std::vector<std::string> overrides; // --set, for every run
  double precision = 0.01;            // the error on w_c asked for
  int runs_per_width = 8;             // M: seeds per width in the window, and per increment
  int jobs = 1;                       // runs at a time
  int max_runs = 1500;                // the budget, in runs (each horizon of a width counts)
  std::string out_dir;
  std::string executable; // perigran, for the `perigran run` children
  // Progress lines and notes, as they happen (the command prints them on stderr).
  std::function<void(const std::string&)> say;
};

// One width at the horizon the search ended with there.
struct FindWcWidth {
  double w = 0;
  std::int64_t steps = 0;
  WidthRuns outcome; // jammed / runs by the horizon (t)
  int found = 0, startup = 0;
  double tau_mean = 0, tau_error = 0; // over the runs with τ found (NaN: none)
  bool in_fit = false;
  EnsembleSummary summary;
};

struct FindWcResult {
  bool answered = false; // w_c (τ divergence) known to the precision and not contradicted
  std::string why_not;   // when not answered: why, and what bound there is
  double w_c = 0, w_c_error = 0;
  std::string w_c_source; // "free α", "α = 1" or empty (no fit)
  DivergenceFit fit;
  RunBracket bracket; // the runs' own, at the longest horizon
  std::vector<FitContradiction> contradictions;
  std::string finding;
  std::vector<FindWcWidth> widths; // by w
  int runs_total = 0, runs_run = 0, runs_reused = 0;
  double cpu_seconds = 0, cpu_seconds_all = 0; // this invocation (children and self); all of them
  double wall_seconds = 0;
  double period = 0, a = 0, strain_rate = 0;
  std::vector<std::string> decisions; // what each step did and why
  std::vector<std::string> notes;     // defaults and fallbacks a user would not expect
  std::string report_path;
  std::vector<std::string> plots, plot_notes;
};

// Runs the search into options.out_dir, writes DIR/report.md and DIR/plots/. Throws SweepError
// (bad input: exit status 2) naming the input, its value and what was expected: a scene that does
// not load, a precision or a count out of range, a folder that holds another search (naming the
// setting that differs) or files find-wc did not write.
FindWcResult find_critical_width(const FindWcOptions& options);

// The figures of a search: ⟨τ⟩ and 1/⟨τ⟩ against w with the fit, and ⟨J⟩/J̃(t) of its widths.
// Returns the layouts (for tests of where text and legends went) and appends the paths written.
std::vector<Layout> find_wc_figures(const FindWcResult& result, const std::string& plots_dir,
                                    std::vector<std::string>& written);

// The checks find-wc and phase-line share: a SweepError naming --precision (in (0, 0.5]),
// --runs-per-width (>= 2), --jobs (>= 1), --max-runs (>= 10) or an empty --out.
void check_search_options(double precision, int runs_per_width, int jobs, int max_runs,
                          const std::string& out_dir);
// The scene's text; scene_path is made absolute. A SweepError when it cannot be read.
std::string read_search_scene(std::string& scene_path);

// A number as printf's `pattern` ("%.4f") writes it, for reports.
std::string report_number(const char* pattern, double v);

// What find-wc and phase-line share at the end of a search: DIR/plots/ drawn by `draw` (given
// that folder) when this build has PLplot, else a note why not, in plot_notes; and the tail of a
// report.md, "## Notes" (if any) and "## Plots".
void draw_search_figures(const std::string& out_dir,
                         const std::function<void(const std::string& plots_dir)>& draw,
                         std::vector<std::string>& plot_notes);
std::string search_report_tail(const std::vector<std::string>& notes,
                               const std::vector<std::string>& plots,
                               const std::vector<std::string>& plot_notes);

// report.md of a search.
std::string find_wc_report(const FindWcResult& result, const FindWcOptions& options);

} // namespace perigran::analysis
