// The start of a run, before its first step: the folder of a new run made ready, or the plan of a
// resumed one. `perigran run` and `perigran.run` (Python) share it, so both refuse and replace
// the same things with the same words.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scene/scene.h"
#include "sim/session/folder_lock.h"

namespace perigran {

// Refused before anything was changed. what(): the whole message, its lines starting
// "perigran" as the command prints them.
struct RunRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What `perigran run` writes into its --out folder. kymograph.png and view.py are what
// `perigran kymograph` and `perigran paraview` write there by default: made from the earlier
// run, they go with it.
const std::vector<std::string>& run_output_patterns();

// Makes `dir` ready for a new run: the --out contract (output_folder.h), the folder's lock taken
// (returned, held by the caller until the run's session holds it too), and an earlier run's
// outputs removed only with `force`. `notes` gets what was removed that a user may not expect.
// Throws RunRefused.
std::shared_ptr<FolderLock> prepare_run_folder(const std::filesystem::path& dir, bool force,
                                               std::vector<std::string>& notes);

// What `--resume DIR` continues: the checkpoint's scene, with run.steps changed where
// `overrides` says (nothing else may change). Throws RunRefused when the folder, its checkpoint
// or its run.h5 cannot be continued, naming why.
struct ResumePlan {
  Scene scene;
  std::int64_t done = 0;     // steps the checkpoint holds
  std::string nothing_to_do; // non-empty: the run is complete (or stopped jammed); why
  std::shared_ptr<FolderLock> lock;
};
ResumePlan plan_resume(const std::filesystem::path& dir, const std::vector<std::string>& overrides);

} // namespace perigran
