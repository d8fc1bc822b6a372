// perigran info PATH: a human summary of what a run, an ensemble or a sweep wrote: PATH is a
// run.h5, ensemble.h5 or sweep.h5, or a folder holding one of them.

#include <filesystem>
#include <iostream>

#include "analysis/file_info.h"
#include "analysis/file_kind.h"
#include "analysis/plots.h"
#include "cli/commands.h"
#include "sim/io/run_follower.h"

namespace perigran::cli {

namespace {
namespace fs = std::filesystem;
using analysis::file_kind;
using analysis::FileKind;
} // namespace

void add_info_command(CLI::App& app, int& exit_status) {
  struct Args {
    std::string path, plot;
    bool follow = false;
    double idle = 120;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "info", "Summarise a run, an ensemble or a sweep (its .h5 file or its folder)");
  cmd->add_option("path", a->path, "run.h5, ensemble.h5, sweep.h5, or the folder holding one")
      ->required();
  cmd->add_flag("--follow", a->follow,
                "for a run being written: a line per flush (step, t, J/J~, steps/s, ETA) until "
                "it ends");
  cmd->add_option("--idle", a->idle,
                  "with --follow: give up after this many seconds without a flush")
      ->capture_default_str();
  cmd->add_option("--plot", a->plot, "for a run: also draw J/J~(t) into this PNG");
  cmd->callback([a, &exit_status] {
    if (!a->follow) {
      if (!a->plot.empty()) { // a figure that cannot be written: refused before anything prints
        try {
          analysis::check_png_path(a->plot);
        } catch (const analysis::PlotPathError& e) {
          std::cerr << "perigran info: --plot " << e.what() << "\n";
          exit_status = 2;
          return;
        }
      }
      exit_status = analysis::describe_file(a->path, std::cout, std::cerr);
      if (exit_status == 0 && !a->plot.empty()) {
        std::string path = a->path;
        std::error_code ec;
        if (fs::is_directory(path, ec)) path = (fs::path(path) / "run.h5").string();
        bool is_run = false;
        try {
          is_run = fs::exists(path, ec) && file_kind(path) == FileKind::run;
        } catch (const std::exception&) {
        }
        if (!is_run) {
          std::cerr << "perigran info: --plot draws runs (run.h5) only; analyze draws ensembles "
                       "and sweeps\n";
          exit_status = 2;
          return;
        }
        exit_status = analysis::plot_run_flux(path, a->plot, std::cout, std::cerr);
      }
      return;
    }
    std::string path = a->path;
    std::error_code ec;
    if (fs::is_directory(path, ec)) path = (fs::path(path) / "run.h5").string();
    if (!fs::exists(path, ec)) {
      std::cerr << "perigran info: --follow " << path
                << ": no such run file (start perigran run first)\n";
      exit_status = 2;
      return;
    }
    try {
      if (file_kind(path) != FileKind::run) {
        std::cerr << "perigran info: --follow " << path << ": follows runs (run.h5) only\n";
        exit_status = 2;
        return;
      }
      exit_status = follow_run(path, a->idle, std::cout, std::cerr);
    } catch (const std::exception& e) {
      std::cerr << "perigran info: " << e.what() << "\n";
      exit_status = 2;
    }
  });
}

} // namespace perigran::cli
