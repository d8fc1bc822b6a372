// perigran: DEM of granular matter in a peristaltic tube. One executable, one file per subcommand.
#include "commands.h"
#include "sim/version.h"

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"perigran: discrete-element simulation of granular peristaltic transport"};
  app.set_version_flag("--version", std::string(perigran::kVersion));
  app.require_subcommand(1);
  int exit_status = 0;
  perigran::cli::add_run_command(app, exit_status);
  perigran::cli::add_info_command(app, exit_status);
  perigran::cli::add_bench_command(app, exit_status);
  perigran::cli::add_accuracy_command(app, exit_status);
  perigran::cli::add_ensemble_command(app, exit_status);
  perigran::cli::add_sweep_command(app, exit_status);
  perigran::cli::add_collect_command(app, exit_status);
  perigran::cli::add_analyze_command(app, exit_status);
  perigran::cli::add_export_lammps_command(app, exit_status);
#ifdef PERIGRAN_HAVE_RENDER
  perigran::cli::add_render_command(app, exit_status);
  perigran::cli::add_compare_command(app, exit_status);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Usage errors are bad input: exit status 2 (CLI11 prints the message).
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return exit_status;
}
