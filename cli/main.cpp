// perigran: DEM of granular matter in a peristaltic tube. One executable, one file per subcommand.
#include "build_info.h"
#include "cli/commands.h"
#include "sim/hdf5/h5_error.h"
#include "sim/scene/nearest_name.h"
#include "sim/version.h"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <malloc.h>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  // Memory that the run frees is kept for its next allocations instead of going back to the
  // kernel: glibc otherwise maps blocks of 128 kB and more afresh and trims the heap's top, so
  // HDF5's chunk and metadata buffers, the frame writer's and the event buffers would be faulted
  // in again and again (about half the page faults of `perigran bench`), and on a virtual machine
  // a page touched for the first time costs hundreds of times one touched before
  // (docs/speed-history.md has the figures). The resident memory stays at its peak. A
  // GLIBC_TUNABLES in the environment is the user's word on the allocator: then none of this.
  if (!std::getenv("GLIBC_TUNABLES")) {
    mallopt(M_MMAP_THRESHOLD, 32 << 20); // glibc's largest: blocks up to 32 MB from the heap
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
  }
  perigran::h5::no_cleanup_at_exit();
  CLI::App app{"perigran: discrete-element simulation of granular peristaltic transport"};
  app.set_version_flag("--version", std::string(perigran::kVersion) + " (commit " +
                                        PERIGRAN_GIT_COMMIT + ", " + PERIGRAN_BUILD_TYPE +
                                        " build)");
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
  perigran::cli::add_find_wc_command(app, exit_status);
  perigran::cli::add_phase_line_command(app, exit_status);
  perigran::cli::add_kymograph_command(app, exit_status);
  perigran::cli::add_paraview_command(app, exit_status);
  perigran::cli::add_export_lammps_command(app, exit_status);
#ifdef PERIGRAN_HAVE_RENDER
  perigran::cli::add_render_command(app, exit_status);
  perigran::cli::add_compare_command(app, exit_status);
#endif
  // Each --set takes one section.key=value: otherwise CLI11 lets a repeated vector option swallow
  // the positional arguments after it (`run --set run.steps=100 scene.toml` lost the scene).
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; }))
    if (CLI::Option* set = command->get_option_no_throw("--set")) set->allow_extra_args(false);
  // An unknown first word is most likely a mistyped command: name it and suggest the nearest.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), word) == names.end()) {
      const std::string nearest = perigran::nearest_name(word, names);
      std::cerr << "perigran: unknown command '" << word << "'";
      if (!nearest.empty()) std::cerr << "; did you mean '" << nearest << "'?";
      std::cerr << "\n  commands:";
      for (const auto& name : names)
        std::cerr << " " << name;
      std::cerr << "\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Usage errors are bad input: exit status 2 (CLI11 prints the message).
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return exit_status;
}
