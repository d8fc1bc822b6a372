// perigran analyze DIR: DIR/report.md and DIR/plots/*.png from DIR/sweep.h5 (or ensemble.h5);
// on one run's folder (or its run.h5), that run's tau and J_st on stdout, and no files.
#include <fstream>
#include <iostream>

#include "analysis/plots.h"
#include "analysis/report.h"
#include "analysis/run_analysis.h"
#include "cli/commands.h"

namespace perigran::cli {

void add_analyze_command(CLI::App& app, int& exit_status) {
  auto dir = std::make_shared<std::string>();
  auto options = std::make_shared<analysis::AnalysisOptions>();
  auto* cmd = app.add_subcommand(
      "analyze", "Estimate w_c, w_c', alpha; write DIR/report.md and DIR/plots/*.png");
  cmd->add_option("dir", *dir,
                  "Directory holding sweep.h5 or ensemble.h5 (or that file); or one run's folder "
                  "(or its run.h5): its tau and J_st")
      ->required();
  cmd->add_option("--collapse-rates", options->collapse_strain_rates,
                  "Strain rates the joint collapses use, comma-separated (default: every rest "
                  "series at the primary's density; the paper's Fig. 3: 0.365,0.183,0.0913,0.0456)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->callback([dir, options, &exit_status] {
    if (const auto run = analysis::single_run_file(*dir)) {
      try {
        std::cout << analysis::describe_single_run(*run);
        exit_status = 0;
      } catch (const std::exception& e) {
        std::cerr << "perigran analyze: " << e.what() << "\n";
        exit_status = 2; // a file that is not a readable run's: bad input
      }
      return;
    }
    exit_status = report_errors([&] {
      const std::string report = analysis::write_report(*dir, *options);
      echo_report_summary(report);
      std::cerr << "perigran: " << report << "\n";
      if (!analysis::plots_available())
        std::cerr << "perigran: " << analysis::kPlotsMissing
                  << ": the report has its tables but no figures\n";
      return 0;
    });
  });
}

} // namespace perigran::cli
