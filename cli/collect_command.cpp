// perigran collect DIR: merges the finished shards of a sweep in DIR into DIR/sweep.h5, after
// checking that they belong to the same sweep, split it the same way and are all there.
#include <iostream>

#include "analysis/sweep_store.h"
#include "cli/commands.h"

namespace perigran::cli {

void add_collect_command(CLI::App& app, int& exit_status) {
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("collect", "Merge the shards of a sweep into DIR/sweep.h5");
  cmd->add_option("dir", *dir, "Sweep directory (the --out of the shards)")->required();
  cmd->callback([dir, &exit_status] {
    exit_status = report_errors([&] {
      const std::string written = analysis::collect_sweep(*dir); // before printing: it may throw
      std::cerr << "perigran: " << written << "\n";
      return 0;
    });
  });
}

} // namespace perigran::cli
