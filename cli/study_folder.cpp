#include "cli/study_folder.h"

#include <filesystem>
#include <iostream>

#include "analysis/sweep_store.h"
#include "cli/output_folder.h"

namespace perigran::cli {

bool adopt_study_folder(const std::string& out_dir, const analysis::SweepPlan& plan, bool force,
                        const std::string& command) {
  // What ensemble, sweep, collect and analyze write into a study's folder.
  const OwnOutputs own{
      command,
      {"plan.txt", "run-*", "points", "shards", "ensemble.h5", "sweep.h5", "report.md", "plots"}};
  const FolderCheck folder = prepare_output_folder(out_dir, own, force);
  if (!folder.ok) return false;
  const bool has_plan = std::filesystem::exists(std::filesystem::path(out_dir) / "plan.txt");
  if (!folder.own.empty() && !has_plan) {
    // Outputs of a study without its plan: nothing says what they belong to.
    if (!force) {
      std::cerr << "perigran " << command << ": --out " << out_dir
                << ": holds study outputs but no plan.txt, so they cannot be resumed; pass --force "
                   "to replace them\n";
      return false;
    }
    if (!remove_entries(out_dir, folder.own)) return false;
  }
  // "" when the plan is adopted, else why not (SweepError's words, or the folder's).
  auto adopt = [&]() -> std::string {
    try {
      analysis::adopt_plan(out_dir, plan);
      return "";
    } catch (const std::filesystem::filesystem_error& e) {
      return "--out " + out_dir + ": " + e.code().message();
    } catch (const std::exception& e) {
      return e.what();
    }
  };
  std::string why = adopt();
  if (why.empty()) return true;
  if (!force) {
    std::cerr << "perigran " << command << ": " << why << " (or pass --force to replace it)\n";
    return false;
  }
  std::cerr << "perigran " << command << ": --force: replacing the earlier study in " << out_dir
            << "\n";
  if (!remove_entries(out_dir, folder.own)) return false;
  why = adopt();
  if (!why.empty()) {
    std::cerr << "perigran " << command << ": " << why << "\n";
    return false;
  }
  return true;
}

} // namespace perigran::cli
