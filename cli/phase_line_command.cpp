// perigran phase-line SCENE --vary KEY=v1,v2,... --out DIR [--precision P] [--runs-per-width M]
//                     [--jobs J] [--max-runs N] [--set section.key=value ...]
// w_c along one parameter, one find-wc search a value, and the line through them:
// analysis/phase_line.h does the work; this file parses, calls and prints. Running it again with
// the same --out resumes every search.
#include <iostream>

#include "analysis/phase_line.h"
#include "cli/commands.h"

namespace perigran::cli {

void add_phase_line_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<analysis::PhaseLineOptions>();
  auto vary = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand(
      "phase-line", "w_c (tau divergence) along one parameter, one find-wc search a value, and "
                    "the straight line through them");
  cmd->add_option("scene", o->scene_path, "Scene file (TOML)")->required();
  cmd->add_option("--vary", *vary,
                  "KEY=v1,v2,...: control.strain_rate, control.density, tube.length or "
                  "contact.eta")
      ->required();
  cmd->add_option("--out", o->out_dir, "Output directory (the same command there resumes)")
      ->required();
  cmd->add_option("--precision", o->precision, "The error on each w_c asked for")
      ->capture_default_str();
  cmd->add_option("--runs-per-width", o->runs_per_width, "Seeds per width (and per increment)")
      ->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "Runs at a time (default 1)");
  cmd->add_option("--max-runs", o->max_runs, "The budget of each value's search, in runs")
      ->capture_default_str();
  cmd->add_option("--set", o->overrides, "Override a scene key: section.key=value (repeatable)");
  cmd->callback([o, vary, &exit_status] {
    o->say = [](const std::string& line) { std::cerr << "perigran: " << line << "\n"; };
    exit_status = report_errors([&] {
      analysis::parse_vary(*vary, *o);
      const analysis::PhaseLineResult r = analysis::run_phase_line(*o);
      echo_report_summary(r.report_path);
      for (const auto& note : r.plot_notes)
        std::cerr << "perigran: " << note << "\n";
      std::cerr << "perigran: " << r.report_path << "\n";
      bool all = true;
      for (const auto& p : r.points)
        all = all && p.has_w_c;
      if (!all)
        std::cerr << "perigran: not every value has a w_c to the precision asked (the report says "
                     "why for each)\n";
      return all ? 0 : 1;
    });
  });
}

} // namespace perigran::cli
