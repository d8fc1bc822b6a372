// perigran kymograph DIR: the space–time diagram of a run's /fields (analysis/kymograph.h); on an
// ensemble folder, one tile per run (small multiples on one colour scale).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "analysis/kymograph.h"
#include "analysis/plots.h"
#include "cli/commands.h"

namespace perigran::cli {

namespace {

namespace fs = std::filesystem;

struct KymographArgs {
  std::string dir, field = "count", frame = "lab", out;
  double from = -HUGE_VAL, to = HUGE_VAL;
  bool events = false;
  double bin_width = 1.0;
  std::int64_t bins = 0;
  int smooth = 1;
};

// A run folder (run.h5), or an ensemble or sweep point folder of run-NNN/ folders.
std::vector<fs::path> run_files(const fs::path& dir) {
  if (fs::exists(dir / "run.h5")) return {dir / "run.h5"};
  std::vector<fs::path> runs;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_directory() && entry.path().filename().string().rfind("run-", 0) == 0 &&
        fs::exists(entry.path() / "run.h5"))
      runs.push_back(entry.path() / "run.h5");
  std::sort(runs.begin(), runs.end());
  return runs;
}

std::string folder_name(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

int draw(const KymographArgs& a) {
  analysis::KymographOptions o;
  if (a.field == "count")
    o.field = analysis::KymographField::count;
  else if (a.field == "vz")
    o.field = analysis::KymographField::vz;
  else {
    std::cerr << "perigran kymograph: --field " << a.field << ": expected count or vz\n";
    return 2;
  }
  if (a.frame == "lab")
    o.frame = analysis::KymographFrame::lab;
  else if (a.frame == "wave")
    o.frame = analysis::KymographFrame::wave;
  else {
    std::cerr << "perigran kymograph: --frame " << a.frame << ": expected lab or wave\n";
    return 2;
  }
  if (!(a.from < a.to)) {
    std::cerr << "perigran kymograph: --from " << a.from << " --to " << a.to
              << ": expected from < to\n";
    return 2;
  }
  if (!(a.bin_width > 0) || !std::isfinite(a.bin_width)) {
    std::cerr << "perigran kymograph: --bin-width " << a.bin_width
              << ": expected a positive length in sphere diameters (e.g. 0.5)\n";
    return 2;
  }
  if (a.bins < 0) {
    std::cerr << "perigran kymograph: --bins " << a.bins
              << ": expected a positive count (0: from --bin-width)\n";
    return 2;
  }
  if (a.smooth < 1) {
    std::cerr << "perigran kymograph: --smooth " << a.smooth
              << ": expected a width of 1 (none) or more bins\n";
    return 2;
  }
  o.t_from = a.from, o.t_to = a.to, o.events = a.events;
  o.bin_width = a.bin_width, o.bins = a.bins, o.smooth = a.smooth;
  const fs::path dir(a.dir);
  if (!fs::is_directory(dir)) {
    std::cerr << "perigran kymograph: " << a.dir << ": no such folder\n";
    return 2;
  }
  const std::vector<fs::path> runs = run_files(dir);
  if (runs.empty()) {
    std::cerr << "perigran kymograph: " << a.dir
              << ": holds neither run.h5 nor run-NNN/run.h5 folders (a run, an ensemble or a "
                 "sweep point)\n";
    return 2;
  }
  if (a.events && runs.size() > 1)
    std::cerr << "perigran kymograph: note: --events draws the crossings of single runs only; the "
              << runs.size() << " tiles show the diagrams\n";
  if (a.events && runs.size() > 1) o.events = false;
  const std::string out = a.out.empty() ? (dir / "kymograph.png").string() : a.out;
  // --out names a PNG file; a folder, or a file in a folder that is not there, is refused before
  // anything is drawn (PLplot would stop the process).
  {
    std::error_code ec;
    const fs::path parent = fs::path(out).parent_path();
    if (fs::is_directory(out, ec)) {
      std::cerr << "perigran kymograph: --out " << out
                << ": is a folder; expected a PNG file to write (e.g. "
                << (fs::path(out) / "kymograph.png").string() << ")\n";
      return 2;
    }
    if (fs::path(out).extension() != ".png") {
      std::cerr << "perigran kymograph: --out " << out << ": expected a file name ending in .png\n";
      return 2;
    }
    if (!parent.empty() && !fs::is_directory(parent, ec)) {
      std::cerr << "perigran kymograph: --out " << out << ": the folder " << parent.string()
                << " does not exist\n";
      return 2;
    }
  }
  std::vector<analysis::KymographPanel> panels;
  try {
    for (const auto& run : runs)
      panels.push_back(analysis::load_kymograph(
          run.string(), o,
          runs.size() > 1 ? run.parent_path().filename().string() : folder_name(dir)));
  } catch (const std::exception& e) {
    std::cerr << "perigran kymograph: " << e.what() << "\n";
    return 2;
  }
  // Fewer bins stored than asked for: the diagram has the stored ones, said so.
  const auto& first = panels.front();
  const std::int64_t wanted =
      a.bins > 0 ? a.bins : std::max<std::int64_t>(1, std::llround(first.L / a.bin_width));
  if (wanted > first.stored_bins)
    std::cerr << "perigran kymograph: note: " << (a.bins > 0 ? "--bins " : "--bin-width ")
              << (a.bins > 0 ? std::to_string(a.bins) : std::to_string(a.bin_width)) << " asks for "
              << wanted << " bins over L = " << first.L << ", but /fields has " << first.stored_bins
              << " (output.field_bins): drawing those\n";
  try {
    analysis::save_kymograph(panels, o, out);
  } catch (const analysis::PlotPathError& e) {
    std::cerr << "perigran kymograph: --out " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "perigran kymograph: " << e.what() << "\n";
    return analysis::plots_available() ? 1 : 2;
  }
  std::cout << out << "\n";
  return 0;
}

} // namespace

void add_kymograph_command(CLI::App& app, int& exit_status) {
  auto a = std::make_shared<KymographArgs>();
  auto* cmd = app.add_subcommand(
      "kymograph", "Space-time diagram of a run's /fields (an ensemble: one tile per run)");
  cmd->add_option("dir", a->dir, "run folder (run.h5), or an ensemble or sweep point folder")
      ->required();
  cmd->add_option("--field", a->field,
                  "count (spheres per unit length) or vz (mean velocity along the wave / c)")
      ->capture_default_str();
  cmd->add_option("--frame", a->frame,
                  "lab (z) or wave (zeta = z + ct mod L: a jammed plug is a vertical band)")
      ->capture_default_str();
  cmd->add_option("--from", a->from, "first time shown");
  cmd->add_option("--to", a->to, "last time shown");
  cmd->add_option("--out", a->out, "PNG to write (default DIR/kymograph.png)");
  cmd->add_option("--bin-width", a->bin_width,
                  "width of the diagram's bins along z in sphere diameters d (stored bins are "
                  "merged; at most output.field_bins)")
      ->capture_default_str();
  cmd->add_option("--bins", a->bins, "number of bins along z instead of --bin-width");
  cmd->add_option("--smooth", a->smooth,
                  "box average over this many bins along z and rows along t (1: none)")
      ->capture_default_str();
  cmd->add_flag("--events", a->events,
                "the section's crossings as ticks on the time axis, and beside the diagram their "
                "cumulative count against the integral of J dt");
  cmd->callback([a, &exit_status] { exit_status = draw(*a); });
}

} // namespace perigran::cli
