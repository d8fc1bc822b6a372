// The --out folder of `ensemble` and `sweep`: output_folder.h's contract with plan.txt as the
// mark of resumable work. The same plan resumes (or, for an ensemble, extends); another plan is
// refused, or with --force replaces this command's earlier outputs.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "analysis/run_pool.h"
#include "analysis/sweep_plan.h"

namespace perigran::analysis {

// Returns true when the folder is ready for `plan`; otherwise prints why and returns false.
// `exclusive`: the folder is this process's alone until it exits (an ensemble, a sweep that is not
// sharded: sim/session/folder_lock.h); a second writer is refused, naming this one.
bool adopt_study_folder(const std::string& out_dir, const SweepPlan& plan, bool force,
                        const std::string& command, bool exclusive);

// What the study's unfinished runs will write (the first run's estimate, sim/session/
// output_estimate.h, times their number) against the free space of out_dir's file system: said on
// stderr when large, refused (false, with the reason) when it exceeds the free space, unless
// `force`.
bool study_fits_on_disk(const std::vector<RunJob>& jobs, const std::string& out_dir, bool force,
                        const std::string& command);

// The folder of a search (find-wc, phase-line): new, or one the same search wrote. `file` (in
// out_dir) holds the search's settings, one "key = value" a line: written when the folder is new
// (or empty); compared when it exists, and a setting that differs is refused with a SweepError
// naming it, both values and what was expected. A folder holding other files without `file` is
// refused too, naming `command`.
void adopt_settings_folder(const std::string& out_dir, const std::string& file,
                           const std::vector<std::pair<std::string, std::string>>& settings,
                           const std::string& command);

} // namespace perigran::analysis
