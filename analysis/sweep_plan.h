// A sweep: a base scene, a grid of parameter values (every combination is one point), an ensemble
// of runs per point and fixed overrides. The plan expands it into work units, one per
// (point, run), numbered u = point · runs + run; `--shard i/n` takes the units with u mod n = i,
// so every shard gets points from the whole grid and the slow points near w_c are spread out.
//
// The sweep file (TOML; relative paths from the sweep file's folder):
//   scene = "scenes/paper.toml"
//   [grid]                       every combination is one point, in the order the keys are written
//   "control.w" = [2.0, 2.1]     a list, or a single value
//   "run.initial" = ["rest", "comoving"]
//   [[grid]] instead of [grid]:  several blocks, each a product of its own values; the sweep is
//                                their union (every block names the same keys in the same order)
//   [ensemble]
//   runs = 4                     seeds per point: run k has run.seed = (the scene's seed) + k
//   guard_stops = "fail"         a run stopped by a guard (a sphere through the wall, an overlap
//                                beyond guards.max_overlap) fails the sweep ("fail", the default),
//                                or "exclude": it counts as done, is left out of its point's
//                                statistics, and every report and file says how many and why
//   [set]                        fixed overrides for every run
//   "run.steps" = 200000
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/run_pool.h"

namespace perigran::analysis {

// Bad sweep input; the message names the file, the key, its value and what was expected.
struct SweepError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A whole decimal integer in [lo, hi] from a file perigran wrote (plan.txt, shard manifests, run
// attributes); anything else is a SweepError naming `what` and the text.
std::int64_t parse_integer(const std::string& text, const std::string& what, std::int64_t lo,
                           std::int64_t hi);

struct SweepPlan {
  std::string scene_path;         // absolute
  std::vector<std::string> fixed; // overrides for every run: [set], then --set
  std::vector<std::string> grid_keys;
  std::vector<std::vector<std::string>> points; // points[p][j]: value of grid_keys[j] (TOML text)
  int runs = 1;
  std::uint64_t base_seed = 1;
  bool exclude_guard_stops = false; // [ensemble] guard_stops = "exclude"
  std::string fingerprint;          // hex; identifies the scene text and everything above

  std::size_t units() const { return points.size() * static_cast<std::size_t>(runs); }
  std::size_t point_of(std::size_t unit) const { return unit / runs; }
  int run_of(std::size_t unit) const { return static_cast<int>(unit % runs); }
  // Overrides of one run, in order: output.frame_every=0, output.frames_per_period=0, fixed, the
  // point's grid values, seed.
  std::vector<std::string> overrides(std::size_t point, int run) const;
  RunJob job(const std::string& out_dir, std::size_t unit) const;
  // The runs write VTK frames only when [set] or --set asks for them (output.frame_every or
  // output.frames_per_period).
  bool frames_requested() const;
  // out/points/p0003, out/points/p0003/run-001
  static std::string point_directory(const std::string& out_dir, std::size_t point);
  static std::string run_directory(const std::string& out_dir, std::size_t point, int run);
};

// Reads and checks a sweep file; every point's scene is loaded once, so that a bad value is
// reported before anything runs. `extra` are the command line's --set, applied after [set].
SweepPlan load_sweep_file(const std::string& path, const std::vector<std::string>& extra = {});

// An ensemble is a sweep of one point without grid keys.
SweepPlan ensemble_plan(const std::string& scene_path, int runs,
                        const std::vector<std::string>& extra, bool exclude_guard_stops = false);

// plan.txt in a sweep directory: what `collect` needs to know without the sweep file.
void write_plan_file(const std::string& path, const SweepPlan& plan);
SweepPlan read_plan_file(const std::string& path);

// "i/n" → (i, n) with 0 <= i < n; throws SweepError naming the value otherwise.
std::pair<int, int> parse_shard(const std::string& text);

// The fingerprint of a plan: its scene text, overrides, grid, runs and seed (what plan.txt keeps).
std::string plan_fingerprint(const SweepPlan& plan);
// The fingerprint plans had before it ignored the order of different --set keys (their settings
// in the order given), which adopting an existing folder still accepts.
std::string plan_fingerprint_as_given(const SweepPlan& plan);

// Hex FNV-1a 64 of a text (the fingerprint of a plan).
std::string fnv1a_hex(const std::string& text);

} // namespace perigran::analysis
