// The --out folder of `ensemble` and `sweep`: output_folder.h's contract with plan.txt as the
// mark of resumable work. The same plan resumes (or, for an ensemble, extends); another plan is
// refused, or with --force replaces this command's earlier outputs.
#pragma once
#include <string>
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

} // namespace perigran::analysis
