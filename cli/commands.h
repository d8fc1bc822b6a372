// The perigran subcommands. Each adds itself to the app; its callback stores the process exit
// status (0 success, 1 failure of the run or comparison, 2 bad input) in exit_status.
#pragma once
#include <CLI/CLI.hpp>

namespace perigran::cli {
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
