// Runs of `perigran run` as child processes, a few at a time. Each run writes its own directory
// (run.h5, run.log with the child's output) and, once the child has exited with status 0, an
// empty file `done`: a run is finished exactly when `done` exists, so an interrupted run (killed,
// crashed, machine lost) is recognised and continued from its last checkpoint (`run --resume`,
// bit for bit the run made in one go), or redone from the start when it has none or --resume
// refuses it (the reason stays in run.log).
#pragma once
#include "sim/session/exit_status.h"

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace perigran::analysis {

struct RunJob {
  std::string scene_path;             // absolute
  std::vector<std::string> overrides; // "section.key=value", in order
  std::string directory;              // its own output directory
  // A stop by a guard (exit status 3) finishes the run as "excluded" instead of failing it.
  bool guard_stop_excludes = false;
};

bool run_finished(const std::string& directory);
// A finished run that a guard stopped, to be left out of its ensemble
// (RunJob::guard_stop_excludes).
bool run_excluded(const std::string& directory);

// The path of the running executable (/proc/self/exe), to start `perigran run` children with.
std::string own_executable();

// Runs one job and waits for it. Returns the child's exit status (128 + signal if killed).
int run_job(const std::string& executable, const RunJob& job);

// Runs the jobs that are not finished, `parallel` at a time. on_exit(index, status) is called as
// each child ends. SIGINT/SIGTERM received meanwhile are passed on to the running children and no
// new child is started. Returns the number of jobs that did not finish with status 0.
int run_jobs(const std::string& executable, const std::vector<RunJob>& jobs, int parallel,
             const std::function<void(std::size_t index, int status)>& on_exit = {});

// How a run ended, for the progress lines: "finished", "stopped by a guard, excluded from its
// point's statistics: REASON" or "failed with status N: REASON", where REASON is the run's own
// last word in DIR/run.log (a guard's message names the guard, the step and the values).
std::string describe_exit(const RunJob& job, int status);
// The last message `perigran run` printed in DIR/run.log ("run stopped at step 1 (t = 0.0548):
// an overlap ..."), without its "perigran: " prefix; notes and warnings are passed over. Empty
// when run.log is missing or holds no such line.
std::string last_run_message(const std::string& directory);

// Where a run of a study stands, from its folder alone: "finished", "excluded: REASON",
// "failed: REASON", "not started" or "started, not finished (continue with --resume)".
std::string run_folder_state(const std::string& directory);

// The runs of an ensemble's or a sweep's --out folder (run-NNN, or points/pNNNN/run-NNN), each
// with its run_folder_state, in order; empty when `folder` holds no plan.txt.
struct StudyRunState {
  std::string run; // relative to the folder: "run-000", "points/p0001/run-002"
  std::string state;
};
std::vector<StudyRunState> study_run_states(const std::string& folder);
// Whether a run that ended with `status` is done (finished, or excluded).
bool exit_counts_as_done(const RunJob& job, int status);

// Progress of a study across its runs, for the line printed as each run ends: runs are counted
// from 1 (the k-th of n to end, those finished before this invocation included) and the time
// left is the wall-clock time per run so far in this invocation times the runs left (parallel
// jobs included, since it is measured, not assumed).
class StudyProgress {
public:
  StudyProgress(std::size_t total, std::size_t finished_before);
  // Call as a run ends; returns "[k/n, about H:MM:SS left]" ("[n/n]" for the last).
  std::string one_ended();
  // Only for tests: the same, with the seconds since the start given.
  std::string one_ended_after(double seconds);

private:
  std::size_t total_, before_, ended_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// True once SIGINT or SIGTERM arrived during run_jobs / run_job.
bool interrupted();

} // namespace perigran::analysis
