// Where a sweep's results live and how they come together.
//   DIR/plan.txt                 the expanded plan (sweep_plan.h), written when a sweep starts
//   DIR/points/pPPPP/run-KKK/    one run each: run.h5, run.log, done (run_pool.h)
//   DIR/shards/shard-I-of-N.txt  written when shard I of N has finished all its units
//   DIR/sweep.h5                 the results, assembled from the runs by `collect` (or at the end
//                                of a whole or MPI sweep, which is the single shard 0 of 1)
// sweep.h5 depends only on the runs' data and the plan: the same numbers, whichever way the
// units were spread over processes. Layout:
//   attributes  format ("perigran-sweep 1"), fingerprint, points, runs_per_point, grid_keys
//   /parameters/<grid key>   the point's value of each grid key, as written in the sweep file
//   per point (1-D over points): w, strain_rate, density, N, initial, J_st_mean, J_st_sem,
//   tau_mean, chi_tau, transitions, runs, chi_J_max, t_chi_J_max
//   /points/pPPPP            the point's ensemble (ensemble.h's layout)
#pragma once
#include <hdf5.h>
#include <string>
#include <vector>

#include "analysis/ensemble.h"
#include "analysis/sweep_plan.h"

namespace perigran::analysis {

std::string shard_manifest_path(const std::string& out_dir, int shard, int shards);
void write_shard_manifest(const std::string& out_dir, const SweepPlan& plan, int shard, int shards);

// Writes plan.txt, or checks that the one already there is the same plan (resume, or another
// shard); throws SweepError naming both fingerprints otherwise.
void adopt_plan(const std::string& out_dir, const SweepPlan& plan);

// Checks the shard manifests against plan.txt (same fingerprint, same n, every shard present)
// and that every run has finished; throws SweepError with the first problem. Then summarizes
// every point and writes DIR/sweep.h5. Returns its path.
std::string collect_sweep(const std::string& out_dir);

struct SweepResults {
  std::string fingerprint;
  std::vector<std::string> grid_keys;
  std::vector<std::vector<std::string>> values; // [point][key]
  std::vector<EnsembleSummary> points;
};
void write_sweep_file(const std::string& path, const SweepPlan& plan,
                      const std::vector<EnsembleSummary>& points);
SweepResults read_sweep_file(const std::string& path);
// True when an open file's root is a sweep.h5's (its format attribute and /parameters).
bool is_sweep_file(hid_t file);

} // namespace perigran::analysis
