// perigran find-wc SCENE --out DIR [--precision P] [--runs-per-width M] [--jobs J]
//                  [--max-runs N] [--set section.key=value ...]
// w_c of the scene without a grid of widths: analysis/find_wc.h does the search; this file parses,
// calls and prints. Running it again with the same --out resumes the search.
#include <fstream>
#include <iostream>

#include "analysis/find_wc.h"
#include "analysis/sweep_plan.h"
#include "cli/commands.h"

namespace perigran::cli {

void add_find_wc_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<analysis::FindWcOptions>();
  auto* cmd = app.add_subcommand(
      "find-wc", "Find w_c (tau divergence) of a scene to a precision, without a grid of widths");
  cmd->add_option("scene", o->scene_path, "Scene file (TOML)")->required();
  cmd->add_option("--out", o->out_dir, "Output directory (the same search there resumes)")
      ->required();
  cmd->add_option("--precision", o->precision, "The error on w_c asked for")->capture_default_str();
  cmd->add_option("--runs-per-width", o->runs_per_width, "Seeds per width (and per increment)")
      ->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "Runs at a time (default 1)");
  cmd->add_option("--max-runs", o->max_runs, "The budget, in runs")->capture_default_str();
  cmd->add_option("--set", o->overrides, "Override a scene key: section.key=value (repeatable)");
  cmd->callback([o, &exit_status] {
    o->say = [](const std::string& line) { std::cerr << "perigran: " << line << "\n"; };
    exit_status = report_errors([&] {
      const analysis::FindWcResult r = analysis::find_critical_width(*o);
      echo_report_summary(r.report_path);
      for (const auto& note : r.plot_notes)
        std::cerr << "perigran: " << note << "\n";
      std::cerr << "perigran: " << r.report_path << "\n";
      if (!r.answered)
        std::cerr << "perigran: no w_c to the precision asked: " << r.why_not << "\n";
      return r.answered ? 0 : 1;
    });
  });
}

} // namespace perigran::cli
