// An ensemble: M runs of one scene differing only in the seed, summarized on their common time
// grid. Layout of the summary (ensemble.h5, and each point group of sweep.h5):
//   datasets   t, J_mean (⟨J⟩/J̃), chi_J ((⟨J²⟩ − ⟨J⟩²)/J̃²), J_runs (M × len(t), J/J̃ of each run)
//              per run: seed, tau (NaN where no transition), transition (0/1), status
//              (TransitionStatus: 0 none, 1 found, 2 startup, 3 unsettled, 4 no_crossing),
//              tau_bound (startup: τ < tau_bound), t_startup_end, t_plateau_end, t_reach (t80),
//              J_plateau (the plateau level), J_st (J_st/J̃), t_stop (NaN: ran to the end),
//              fit_gentle / fit_steep (M × 4: slope, intercept, t_begin, t_end of the τ lines)
//   attributes chi_J_max, t_chi_J_max, tau_mean, chi_tau, transitions, runs, J_st_mean,
//              J_st_sem (standard error over runs), and the point's parameters w, strain_rate,
//              density, N, initial, J_tilde, period, a
//   excluded   only when runs were left out (guard_stops = "exclude"): excluded_seeds and
//              excluded_reasons (the guard's message), one entry per excluded run
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "analysis/flux_statistics.h"

namespace perigran::analysis {

struct RunSummary {
  std::int64_t seed = 0;
  Transition transition; // tau is NaN when !transition.found
  double J_st = 0;       // J_st/J̃, stationary mean (last quarter of the run)
  // run.stop_when = "jammed": the time the run stopped (NaN: it ran to the end). From there to the
  // end of the common grid its J/J̃ is taken as its mean over the hold window (it was jammed).
  double t_stop = std::numeric_limits<double>::quiet_NaN();
};

struct EnsembleParameters {
  double w = 0, strain_rate = 0, density = 0, J_tilde = 0, period = 0, a = 0; // a: mean tube radius
  std::int64_t N = 0;
  std::string initial;
};

// A run that a guard stopped and that was left out of the statistics.
struct ExcludedRun {
  std::int64_t seed = 0;
  std::string reason;
};

struct EnsembleSummary {
  EnsembleParameters parameters;
  std::vector<double> t, J_mean, chi_J;
  std::vector<std::vector<double>> J_runs;
  std::vector<RunSummary> runs;
  std::vector<ExcludedRun> excluded; // not in runs, t, J_runs or any statistic
  double chi_J_max = 0, t_chi_J_max = 0;
  TauStatistics tau;
  double J_st_mean = 0, J_st_sem = 0;
  std::vector<std::string> notes; // what a user should know (printed by the commands on stderr)
};

// The moving-average window χ_J's peak is taken over (ensemble_moments): one wave period of the
// ensemble's time grid.
std::size_t chi_J_peak_window(const EnsembleSummary& s);

// Reads the run.h5 files (in this order) and summarizes them. The common time grid is the longest
// run's: a run that stopped because it was jammed (run.stop_when, its "stop" event in /events/log)
// is extended with its mean J/J̃ over its last run.stop_hold_periods periods. If a run is shorter
// for another reason (a guard, an interruption), every run is cut to the shortest such run, and
// `notes` says so. Throws std::runtime_error naming
// the file when a run's scene differs from the first's in anything but the seed, or its time
// grid does.
EnsembleSummary summarize_runs(const std::vector<std::string>& run_files);
// The same for run folders (DIR/run.h5 each), leaving out the runs a guard stopped that were
// marked excluded (run_pool.h) and listing them in `excluded`, with a note. Throws
// std::runtime_error when every run was excluded.
EnsembleSummary summarize_run_folders(const std::vector<std::string>& run_dirs);

void write_ensemble(hid_t group, const EnsembleSummary& summary);
EnsembleSummary read_ensemble(hid_t group);
void write_ensemble_file(const std::string& path, const EnsembleSummary& summary);
EnsembleSummary read_ensemble_file(const std::string& path);
// True when an open file's root is an ensemble.h5's (it holds /J_runs).
bool is_ensemble_file(hid_t file);

} // namespace perigran::analysis
