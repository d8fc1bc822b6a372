// Running a sweep (perigran sweep): every (point, run) unit of the plan (sweep_plan.h) that is not
// finished yet, `jobs` at a time. A whole sweep (no shard) ends with DIR/sweep.h5; shard i of n
// ends with DIR/shards/shard-i-of-n.txt, and `perigran collect DIR` merges the shards.
// Built with MPI and started by mpirun with K >= 2 ranks: rank 0 hands out units one at a time to
// the K − 1 others as they become free (each runs one `perigran run` child at a time) and writes
// the same sweep.h5 at the end. Progress and reasons go to stderr.
#pragma once
#include <string>
#include <vector>

namespace perigran::analysis {

struct SweepOptions {
  std::string sweep_path, out_dir, shard = "0/1";
  int jobs = 1;
  bool force = false;
  std::vector<std::string> overrides;
};

// The exit status: 0 done, 1 runs failed (the same command retries them), 2 bad input,
// 130 interrupted (the same command resumes).
int run_sweep(const SweepOptions& options);

} // namespace perigran::analysis
