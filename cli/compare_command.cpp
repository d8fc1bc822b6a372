// perigran compare A B: the image comparison CI uses (same metric as the golden-image tests).
// Exit status 0 within tolerance, 1 beyond it, 2 on bad input.
#include "cli/commands.h"
#include "sim/session/output_folder.h"

#include "render/compare_job.h"
#include "render/input_error.h"

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace perigran::cli {

namespace {

struct CompareOptions {
  std::string a, b, out;
  bool force = false;
  render::CompareTolerance tolerance;
};

int compare(const CompareOptions& o) {
  try {
    if (!(o.tolerance.max_rms >= 0) ||
        !(o.tolerance.max_share >= 0 && o.tolerance.max_share <= 1) ||
        o.tolerance.pixel_threshold < 0 || o.tolerance.pixel_threshold > 255)
      throw render::InputError(
          "--tolerance must be >= 0, --max-share in [0, 1], --threshold in [0, 255]");
    std::optional<std::filesystem::path> out;
    std::vector<std::string> earlier; // report images of an earlier compare in --out
    if (!o.out.empty()) {
      const OwnOutputs own{"compare", {"*_diff.png", "*_panel.png"}};
      const FolderCheck folder = prepare_output_folder(o.out, own, o.force);
      if (!folder.ok) return 2;
      earlier = folder.own;
      out = o.out;
    }
    const render::CompareReport report =
        render::compare_paths(o.a, o.b, out, o.tolerance, std::cout);
    std::vector<std::string> written; // compare_job.h: NAME_diff.png and NAME_panel.png per pair
    for (const auto& pair : report.pairs) {
      const std::string stem = std::filesystem::path(pair.name).stem().string();
      written.push_back(stem + "_diff.png"), written.push_back(stem + "_panel.png");
    }
    if (out) remove_stale(o.out, earlier, written, "compare");
    return report.all_within() ? 0 : 1;
  } catch (const render::InputError& e) {
    std::cerr << "perigran compare: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "perigran compare: " << e.what() << "\n";
    return 2;
  }
}

} // namespace

void add_compare_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<CompareOptions>();
  auto* cmd = app.add_subcommand(
      "compare", "Compare two PNG images, or two folders of frames matched by name");
  cmd->add_option("a", o->a, "reference PNG or folder")->required();
  cmd->add_option("b", o->b, "PNG or folder to check")->required();
  cmd->add_option("--out", o->out, "folder for NAME_diff.png and NAME_panel.png (A | B | diff)");
  cmd->add_flag("--force", o->force,
                "Write into an --out folder that holds other files (they are left alone)");
  cmd->add_option("--tolerance", o->tolerance.max_rms, "largest RMS difference (0-255 scale)")
      ->capture_default_str();
  cmd->add_option("--max-share", o->tolerance.max_share,
                  "largest share of pixels beyond --threshold")
      ->capture_default_str();
  cmd->add_option("--threshold", o->tolerance.pixel_threshold,
                  "channel difference a pixel may have and still match")
      ->capture_default_str();
  cmd->callback([o, &exit_status] { exit_status = compare(*o); });
}

} // namespace perigran::cli
