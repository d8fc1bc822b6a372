#include "analysis/run_pool.h"
#include "analysis/sweep_plan.h"

#include "sim/number_text.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

extern char** environ;

namespace perigran::analysis {

namespace fs = std::filesystem;

namespace {
volatile std::sig_atomic_t g_signal = 0;
extern "C" void remember_signal(int sig) {
  g_signal = sig;
}

struct SignalGuard { // installs remember_signal for SIGINT/SIGTERM, restores the old handlers
  struct sigaction old_int {
  }, old_term{};
  SignalGuard() {
    struct sigaction sa {};
    sa.sa_handler = remember_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

// Whether a run that did not finish left a checkpoint to continue from.
bool resumable(const RunJob& job) {
  std::error_code ec;
  const fs::path dir(job.directory);
  return fs::exists(dir / "checkpoint.h5", ec) && fs::exists(dir / "run.h5", ec);
}

// Starts the job's run: continued from its checkpoint (`run --resume`, its log appended) when
// `resume`, else from the start (`run --out DIR --force`, a new log).
pid_t spawn(const std::string& executable, const RunJob& job, bool resume) {
  std::error_code ec;
  fs::remove(fs::path(job.directory) / "done", ec);
  fs::create_directories(job.directory, ec);
  if (ec)
    throw std::runtime_error(job.directory + ": cannot create the run directory: " + ec.message());
  std::vector<std::string> args = {executable, "run", "--resume", job.directory};
  if (!resume) {
    args = {executable, "run", job.scene_path, "--out", job.directory, "--force"};
    for (const auto& o : job.overrides)
      args.push_back("--set"), args.push_back(o);
  }
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (fs::path(job.directory) / "run.log").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | (resume ? O_APPEND : O_TRUNC), 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, executable.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw std::runtime_error(executable + ": cannot start: " + std::string(strerror(rc)));
  return pid;
}

int status_of(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return 1;
}

// Written after the child's exit: run.h5 is complete and closed by then. Returns whether the run
// counts as done: it finished, or a guard stopped it and the job excludes such runs.
bool mark_done(const RunJob& job, int status) {
  if (!exit_counts_as_done(job, status)) return false;
  std::ofstream(fs::path(job.directory) / "done")
      << (status == 0 ? "finished\n" : "excluded: stopped by a guard\n");
  return true;
}
} // namespace

bool run_finished(const std::string& directory) {
  std::error_code ec;
  return fs::exists(fs::path(directory) / "done", ec) &&
         fs::exists(fs::path(directory) / "run.h5", ec);
}

bool exit_counts_as_done(const RunJob& job, int status) {
  return status == 0 || (status == kExitGuardStop && job.guard_stop_excludes);
}

std::string last_run_message(const std::string& directory) {
  std::ifstream in(fs::path(directory) / "run.log");
  std::string line, last;
  const std::string prefix = "perigran: ";
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    const std::string message = line.substr(prefix.size());
    if (message.rfind("note:", 0) == 0 || message.rfind("warning:", 0) == 0) continue;
    last = message;
  }
  return last;
}

std::string describe_exit(const RunJob& job, int status) {
  const std::string log = (fs::path(job.directory) / "run.log").string();
  if (status == 0) return "finished";
  std::string why = last_run_message(job.directory);
  why = why.empty() ? "see " + log : why + " (" + log + ")";
  if (exit_counts_as_done(job, status))
    return "stopped by a guard, excluded from its point's statistics (guard_stops = "
           "\"exclude\"): " +
           why;
  return "failed with status " + std::to_string(status) + ": " + why;
}

std::string run_folder_state(const std::string& directory) {
  std::error_code ec;
  const fs::path dir(directory);
  if (run_finished(directory)) {
    if (!run_excluded(directory)) return "finished";
    const std::string why = last_run_message(directory);
    return "excluded: " + (why.empty() ? std::string("stopped by a guard") : why);
  }
  if (!fs::exists(dir / "run.log", ec) && !fs::exists(dir / "run.h5", ec)) return "not started";
  const std::string why = last_run_message(directory);
  if (!why.empty() && why.rfind("interrupted", 0) != 0) return "failed: " + why;
  return "started, not finished (continue with --resume)";
}

bool run_excluded(const std::string& directory) {
  std::ifstream done(fs::path(directory) / "done");
  std::string first;
  std::getline(done, first);
  return first.rfind("excluded", 0) == 0;
}

std::string own_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw std::runtime_error("cannot find the perigran executable (/proc/self/exe): " +
                             ec.message());
  return p.string();
}

bool interrupted() {
  return g_signal != 0;
}

int run_job(const std::string& executable, const RunJob& job) {
  SignalGuard guard;
  const bool resumed = resumable(job);
  for (bool fresh = false;; fresh = true) {
    const pid_t pid = spawn(executable, job, resumed && !fresh);
    int wait_status = 0;
    while (waitpid(pid, &wait_status, 0) < 0) {
      if (errno != EINTR) return 1;
      if (g_signal) kill(pid, g_signal); // pass the signal on; the child writes what it has
    }
    const int status = status_of(wait_status);
    // A checkpoint that --resume refuses (exit 2, its reason in run.log): the run starts over.
    if (resumed && !fresh && status == 2 && !g_signal) continue;
    mark_done(job, status);
    return status;
  }
}

int run_jobs(const std::string& executable, const std::vector<RunJob>& jobs, int parallel,
             const std::function<void(std::size_t, int)>& on_exit) {
  SignalGuard guard;
  struct Running {
    std::size_t index;
    bool resumed; // continued from its checkpoint (a refusal then starts it over)
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  int failures = 0;
  bool forwarded = false;
  parallel = std::max(1, parallel);
  while (true) {
    while (!g_signal && running.size() < static_cast<std::size_t>(parallel) && next < jobs.size()) {
      const std::size_t index = next++;
      if (run_finished(jobs[index].directory)) continue; // resume: never run a finished run again
      const bool resume = resumable(jobs[index]);
      running[spawn(executable, jobs[index], resume)] = {index, resume};
    }
    if (running.empty()) break;
    int wait_status = 0;
    const pid_t pid = waitpid(-1, &wait_status, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        if (g_signal && !forwarded) {
          for (const auto& [child, job] : running)
            kill(child, g_signal);
          forwarded = true;
        }
        continue;
      }
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const auto [index, resumed] = it->second;
    running.erase(it);
    const int status = status_of(wait_status);
    if (resumed && status == 2 && !g_signal) {
      running[spawn(executable, jobs[index], false)] = {index, false};
      continue;
    }
    if (!mark_done(jobs[index], status)) ++failures;
    if (on_exit) on_exit(index, status);
  }
  for (std::size_t i = next; i < jobs.size(); ++i)
    if (!run_finished(jobs[i].directory)) ++failures; // not started because of a signal
  return failures;
}

std::vector<StudyRunState> study_run_states(const std::string& folder) {
  std::error_code ec;
  const fs::path root(folder);
  std::vector<StudyRunState> out;
  if (!fs::is_regular_file(root / "plan.txt", ec)) return out;
  SweepPlan plan;
  try {
    plan = read_plan_file((root / "plan.txt").string());
  } catch (const std::exception& e) {
    out.push_back({"plan.txt", std::string("unreadable: ") + e.what()});
    return out;
  }
  // Every run the plan holds, started or not: an ensemble's run-NNN, a sweep's
  // points/pNNNN/run-NNN.
  const bool ensemble = plan.grid_keys.empty();
  for (std::size_t unit = 0; unit < plan.units(); ++unit) {
    char name[16];
    std::snprintf(name, sizeof name, "run-%03d", plan.run_of(unit));
    const fs::path dir =
        ensemble
            ? root / name
            : fs::path(SweepPlan::run_directory(folder, plan.point_of(unit), plan.run_of(unit)));
    out.push_back({dir.lexically_relative(root).string(), run_folder_state(dir.string())});
  }
  return out;
}

StudyProgress::StudyProgress(std::size_t total, std::size_t finished_before)
    : total_(total), before_(finished_before), start_(std::chrono::steady_clock::now()) {}

std::string StudyProgress::one_ended() {
  return one_ended_after(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
}

std::string StudyProgress::one_ended_after(double seconds) {
  ++ended_;
  const std::size_t count = std::min(total_, before_ + ended_);
  std::string text = "[" + std::to_string(count) + "/" + std::to_string(total_);
  if (count < total_)
    text +=
        ", about " +
        clock_text(seconds / static_cast<double>(ended_) * static_cast<double>(total_ - count)) +
        " left";
  return text + "]";
}

} // namespace perigran::analysis
