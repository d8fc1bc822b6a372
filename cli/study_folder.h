// The --out folder of `ensemble` and `sweep`: output_folder.h's contract with plan.txt as the
// mark of resumable work. The same plan resumes (or, for an ensemble, extends); another plan is
// refused, or with --force replaces this command's earlier outputs.
#pragma once
#include <string>

#include "analysis/sweep_plan.h"

namespace perigran::cli {

// Returns true when the folder is ready for `plan`; otherwise prints why and returns false.
bool adopt_study_folder(const std::string& out_dir, const analysis::SweepPlan& plan, bool force,
                        const std::string& command);

} // namespace perigran::cli
