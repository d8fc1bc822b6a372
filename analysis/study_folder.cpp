#include "analysis/study_folder.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "analysis/sweep_store.h"
#include "sim/session/folder_lock.h"
#include "sim/session/output_estimate.h"
#include "sim/session/output_folder.h"

namespace perigran::analysis {

bool adopt_study_folder(const std::string& out_dir, const SweepPlan& plan, bool force,
                        const std::string& command, bool exclusive) {
  // What ensemble, sweep, collect and analyze write into a study's folder.
  const OwnOutputs own{
      command,
      {"plan.txt", "run-*", "points", "shards", "ensemble.h5*", "sweep.h5*", "report.md", "plots"}};
  const FolderCheck folder = prepare_output_folder(out_dir, own, force);
  if (!folder.ok) return false;
  if (exclusive) {
    static std::shared_ptr<FolderLock> held; // until the process exits
    try {
      held = FolderLock::hold(out_dir, "perigran " + command + " --out " + out_dir);
    } catch (const std::exception& e) {
      std::cerr << "perigran " << command << ": " << e.what() << "\n";
      return false;
    }
  }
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

bool study_fits_on_disk(const std::vector<RunJob>& jobs, const std::string& out_dir, bool force,
                        const std::string& command) {
  std::int64_t left = 0;
  for (const auto& j : jobs)
    left += !analysis::run_finished(j.directory);
  if (left == 0) return true; // nothing to run
  Scene scene;
  try {
    scene = load_scene_file(jobs.front().scene_path, jobs.front().overrides);
  } catch (const std::exception&) {
    return true; // the runs report their scene themselves
  }
  const double each = estimate_outputs(scene).total(), free = free_bytes(out_dir);
  const double all = each * static_cast<double>(left);
  if (all >= 1e8 || (free >= 0 && all > free))
    std::cerr << "perigran " << command << ": " << out_dir << ": the " << left
              << " runs to go will write about " << human_bytes(all) << " (" << human_bytes(each)
              << " each)"
              << (free >= 0 ? "; " + human_bytes(free) + " are free there" : std::string()) << "\n";
  if (free >= 0 && all > free && !force) {
    std::cerr << "perigran " << command << ": " << out_dir
              << ": refused: more than the free space; write less, choose another folder, or pass "
                 "--force to start anyway\n";
    return false;
  }
  return true;
}

void adopt_settings_folder(const std::string& out_dir, const std::string& file_name,
                           const std::vector<std::pair<std::string, std::string>>& mine,
                           const std::string& command) {
  namespace fs = std::filesystem;
  const fs::path dir = out_dir, file = dir / file_name;
  std::error_code ec;
  if (fs::exists(file)) {
    std::ifstream in(file);
    std::string line;
    std::map<std::string, std::string> theirs;
    while (std::getline(in, line)) {
      const auto eq = line.find(" = ");
      if (eq != std::string::npos) theirs[line.substr(0, eq)] = line.substr(eq + 3);
    }
    for (const auto& [key, value] : mine) {
      const auto it = theirs.find(key);
      const std::string was = it == theirs.end() ? "(missing)" : it->second;
      if (was != value)
        throw SweepError(file.string() + ": the search in this folder has " + key + " = " + was +
                         ", this command asks " + value +
                         "; expected the same search to resume (give another --out)");
    }
    return;
  }
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw SweepError("--out " + out_dir + ": is a file; expected a folder");
  if (fs::exists(dir) && !fs::is_empty(dir, ec))
    throw SweepError("--out " + out_dir + ": holds files " + command + " did not write (no " +
                     file_name + "); expected a new or empty folder, or one of an earlier " +
                     command);
  fs::create_directories(dir);
  std::ofstream out(file);
  for (const auto& [key, value] : mine)
    out << key << " = " << value << "\n";
  if (!out) throw SweepError(file.string() + ": cannot be written");
}

} // namespace perigran::analysis
