// perigran sweep SWEEP.toml --out DIR [--jobs J] [--shard i/n] [--set section.key=value ...]
// (analysis/sweep_runner.h runs it: shards, resuming, MPI.)
#include "analysis/sweep_runner.h"
#include "cli/commands.h"

namespace perigran::cli {

void add_sweep_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<analysis::SweepOptions>();
  auto* cmd = app.add_subcommand(
      "sweep", "Run a sweep of ensembles (resumable, shardable, MPI); write DIR/sweep.h5");
  cmd->add_option("sweep", args->sweep_path, "Sweep file (TOML)")->required();
  cmd->add_option("--out", args->out_dir, "Output directory (the same sweep there resumes)")
      ->required();
  cmd->add_flag("--force", args->force,
                "Replace another study in --out, or write beside foreign files");
  cmd->add_option("--jobs", args->jobs,
                  "Runs at a time on this machine (default 1; one per rank under MPI)");
  cmd->add_option("--shard", args->shard,
                  "Run only part i of n (0 <= i < n), e.g. 0/4; then perigran collect DIR");
  cmd->add_option("--set", args->overrides,
                  "Override a scene key for every run: section.key=value (repeatable)");
  cmd->callback([args, &exit_status] { exit_status = analysis::run_sweep(*args); });
}

} // namespace perigran::cli
