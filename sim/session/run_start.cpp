#include "sim/session/run_start.h"

#include "sim/io/run_file.h"
#include "sim/session/output_folder.h"
#include "sim/session/run_session.h"

#include <algorithm>
#include <sstream>

namespace perigran {

namespace fs = std::filesystem;

namespace {
// A message the folder contract wrote for stderr, as the text of an exception.
std::string without_final_newlines(std::string text) {
  while (!text.empty() && text.back() == '\n')
    text.pop_back();
  return text;
}

std::shared_ptr<FolderLock> hold(const fs::path& dir, const std::string& what) {
  try {
    return FolderLock::hold(dir, what);
  } catch (const std::exception& e) {
    throw RunRefused("perigran: " + std::string(e.what()) + "\n  nothing was changed");
  }
}
} // namespace

const std::vector<std::string>& run_output_patterns() {
  static const std::vector<std::string> patterns{
      "run.h5*", "particles.pvd*", "wall.pvd*", "checkpoint.h5*",
      "frames",  "kymograph.png",  "view.py"};
  return patterns;
}

std::shared_ptr<FolderLock> prepare_run_folder(const fs::path& dir, bool force,
                                               std::vector<std::string>& notes) {
  const OwnOutputs own{"run", run_output_patterns()};
  std::ostringstream refusal;
  const FolderCheck folder = prepare_output_folder(dir.string(), own, force, "--out", &refusal);
  if (!folder.ok) throw RunRefused(without_final_newlines(refusal.str()));
  std::shared_ptr<FolderLock> lock = hold(dir, "perigran run --out " + dir.string());
  if (folder.own.empty()) return lock;
  if (!force) {
    std::error_code ec;
    throw RunRefused("perigran run: --out " + dir.string() +
                     ": holds an earlier run; pass --force to replace it" +
                     (fs::exists(dir / "checkpoint.h5", ec)
                          ? " or --resume " + dir.string() + " to continue it"
                          : std::string()));
  }
  std::ostringstream failed;
  if (!remove_entries(dir.string(), folder.own, &failed))
    throw RunRefused(without_final_newlines(failed.str()));
  std::string derived;
  for (const char* name : {"kymograph.png", "view.py"})
    if (std::find(folder.own.begin(), folder.own.end(), name) != folder.own.end())
      derived += (derived.empty() ? "" : " and ") + std::string(name);
  if (!derived.empty()) notes.push_back("removed " + derived + ", made from the earlier run");
  return lock;
}

ResumePlan plan_resume(const fs::path& dir, const std::vector<std::string>& overrides) {
  ResumePlan plan;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) plan.lock = hold(dir, "perigran run --resume " + dir.string());
  Checkpoint checkpoint;
  try {
    if (!fs::is_directory(dir, ec))
      throw std::runtime_error(fs::exists(dir, ec) ? "not a folder" : "no such folder");
    checkpoint = read_checkpoint((dir / "checkpoint.h5").string());
    // Only the length of the run may change on resume; anything else would not continue it.
    for (const auto& o : overrides)
      if (o.rfind("run.steps=", 0) != 0)
        throw SceneError("--set " + o + ": only run.steps may be changed with --resume");
    plan.scene =
        load_scene_string(checkpoint.scene_toml, overrides, (dir / "checkpoint.h5").string());
    const RunFileContents before = read_run_file((dir / "run.h5").string()); // damaged: clear
    // A guard stopped it: its last state is not a solution, and its checkpoint is older than the
    // stop; continuing would rerun into the same stop and drop the error from the log.
    for (const auto& entry : before.log)
      if (entry.is(run_layout::LogKind::error))
        throw std::runtime_error("the run was " + entry.message +
                                 "; a run stopped by a guard cannot be continued (run it again "
                                 "with other parameters, e.g. a smaller run.dt)");
  } catch (const std::exception& e) {
    throw RunRefused("perigran: --resume " + dir.string() + ": " + e.what() +
                     "\n  nothing was changed");
  }
  plan.done = checkpoint.state.step;
  if (plan.scene.run.steps < plan.done)
    throw RunRefused("perigran: --resume " + dir.string() +
                     ": run.steps = " + std::to_string(plan.scene.run.steps) + " is below the " +
                     std::to_string(plan.done) + " steps already done; nothing was changed");
  const bool stopped = checkpoint.stopped_jammed;
  if (plan.scene.run.steps == plan.done || stopped)
    plan.nothing_to_do =
        "perigran: --resume " + dir.string() + ": nothing more to do: the run " +
        (stopped ? "stopped jammed (run.stop_when)" : "is finished") + " at step " +
        std::to_string(plan.done) +
        (stopped ? "" : " of run.steps = " + std::to_string(plan.scene.run.steps)) +
        "; no file was changed" + (stopped ? "" : " (extend it with --set run.steps=N)");
  return plan;
}

} // namespace perigran
