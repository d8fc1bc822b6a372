// The perigran subcommands. Each adds itself to the app; its callback stores the process exit
// status (0 success, 1 failure of the run or comparison, 2 bad input) in exit_status.
#pragma once
#include <CLI/CLI.hpp>

#include <functional>

namespace perigran::cli {

// Runs a command's work and turns what it throws into an exit status, one mapping for every
// command (sim/session/exit_status.h): bad input (a SceneError, a SweepError) 2, an output that
// could not be written (OutputError) 4, anything else 1; the message goes to stderr as
// "perigran: <what>". Returns body's own status when it returns.
int report_errors(const std::function<int()>& body);

// Prints the "## Summary" section of a report.md (its indented lines) to stdout, and its flag:
// lines (a w_c the runs contradict) to stderr too, where a script's log sees them.
void echo_report_summary(const std::string& report_path);

void add_run_command(CLI::App& app, int& exit_status);
void add_info_command(CLI::App& app, int& exit_status);
void add_bench_command(CLI::App& app, int& exit_status);
// What accuracy costs (accuracy/).
void add_accuracy_command(CLI::App& app, int& exit_status);
// Ensembles, sweeps and their analysis (analysis/).
void add_ensemble_command(CLI::App& app, int& exit_status);
void add_sweep_command(CLI::App& app, int& exit_status);
void add_collect_command(CLI::App& app, int& exit_status);
void add_analyze_command(CLI::App& app, int& exit_status);
// w_c of a scene without a grid: the adaptive search of analysis/find_wc.h.
void add_find_wc_command(CLI::App& app, int& exit_status);
// w_c along one parameter, a find-wc search a value, and its line (analysis/phase_line.h).
void add_phase_line_command(CLI::App& app, int& exit_status);
// Space-time diagrams of run.h5's /fields.
void add_kymograph_command(CLI::App& app, int& exit_status);
// DIR/view.py, a ParaView script for a run's frames.
void add_paraview_command(CLI::App& app, int& exit_status);
// The paper's scene as a LAMMPS input (an independent code from the same initial state).
void add_export_lammps_command(CLI::App& app, int& exit_status);
#ifdef PERIGRAN_HAVE_RENDER
// Headless pictures of saved frames, and image comparison (render/).
void add_render_command(CLI::App& app, int& exit_status);
void add_compare_command(CLI::App& app, int& exit_status);
#endif
} // namespace perigran::cli
