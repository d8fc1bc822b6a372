// Faults are part of the interface (docs/reliability.md): a run killed with SIGKILL, a full disk,
// an I/O error and a second writer each leave outputs that every HDF5 reader opens and a run that
// continues to the same bytes as one made in one go. The injected faults come from
// tests/faults/fault_shim.c, preloaded: the k-th write, fsync or rename of a run fails with ENOSPC
// or EIO, or the process is killed inside it, for k over the run's writes; every count and every
// verdict is the same on any machine (no timing decides one).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sim/hdf5/write_flag.h"
#include "sim/io/run_file.h"
#include "sim/scene/scene.h"
#include "sim/session/output_estimate.h"

namespace fs = std::filesystem;

namespace {

const std::string kExe = PERIGRAN_EXECUTABLE;
const std::string kShim = PERIGRAN_FAULT_SHIM;
const std::string kScene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
// 3,000 steps of the paper's scene with a checkpoint every 1,000 and a frame a wave period: about
// 300 writes, fsyncs and renames (the campaign's k), 32 frames, /fields and crossings.
const std::string kSettings = " --set run.steps=3000 --set output.checkpoint_every=1000"
                              " --set output.frames_from=0 --set output.frames_per_period=1";

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("perigran-faults-" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

struct Exit {
  int status = -1; // exit status, or 128 + signal
  std::string output;
};

// Runs `command` through sh with `env` before it; returns its exit status and its stderr+stdout.
Exit run(const std::string& command, const std::string& env = "") {
  static std::atomic<int> counter{0};
  const fs::path log = fs::temp_directory_path() / ("perigran-faults-" + std::to_string(getpid()) +
                                                    "-" + std::to_string(counter++) + ".txt");
  const int raw = std::system((env + " " + command + " >" + log.string() + " 2>&1").c_str());
  Exit e;
  // sh reports a child killed by signal s as exit status 128 + s.
  e.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  std::ifstream in(log);
  e.output.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(log);
  return e;
}

// A run's outputs that must survive a fault: the time series, the crossings, /fields and every
// frame file (the log is left out: a resumed run logs its resumption).
struct Outputs {
  perigran::RunFileContents run;
  perigran::RunFields fields;
  std::map<std::string, std::string> files; // frames/*, *.pvd: name → bytes
};

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

Outputs read_outputs(const fs::path& dir) {
  Outputs o;
  o.run = perigran::read_run_file((dir / "run.h5").string());
  o.fields = perigran::read_run_fields((dir / "run.h5").string());
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".pvd") o.files[e.path().filename().string()] = bytes_of(e.path());
  if (fs::exists(dir / "frames"))
    for (const auto& e : fs::directory_iterator(dir / "frames"))
      o.files["frames/" + e.path().filename().string()] = bytes_of(e.path());
  return o;
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// "" when equal, else what differs.
std::string difference(const Outputs& a, const Outputs& b) {
  const auto& x = a.run;
  const auto& y = b.run;
  if (!same_bits(x.t, y.t) || !same_bits(x.step, y.step)) return "the time series' t or step";
  if (!same_bits(x.J, y.J) || !same_bits(x.J_over_Jtilde, y.J_over_Jtilde)) return "J";
  if (!same_bits(x.kinetic_energy, y.kinetic_energy)) return "the kinetic energy";
  if (!same_bits(x.max_overlap, y.max_overlap) || !same_bits(x.contacts, y.contacts))
    return "the overlaps or contacts";
  if (x.crossings.size() != y.crossings.size()) return "the number of crossings";
  for (std::size_t k = 0; k < x.crossings.size(); ++k)
    if (std::memcmp(&x.crossings[k].t, &y.crossings[k].t, sizeof(double)) != 0 ||
        x.crossings[k].particle != y.crossings[k].particle ||
        x.crossings[k].direction != y.crossings[k].direction)
      return "crossing " + std::to_string(k);
  if (!same_bits(a.fields.t, b.fields.t) || !same_bits(a.fields.count, b.fields.count) ||
      !same_bits(a.fields.mean_vz, b.fields.mean_vz))
    return "/fields";
  if (a.files.size() != b.files.size())
    return std::to_string(a.files.size()) + " frame files against " +
           std::to_string(b.files.size());
  for (const auto& [name, content] : a.files) {
    const auto it = b.files.find(name);
    if (it == b.files.end()) return name + " missing";
    if (it->second != content) return name;
  }
  return "";
}

// Whether plain HDF5 (no SWMR) opens the file, as h5py.File(path) does.
bool opens_plainly(const fs::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  H5Fclose(f);
  return true;
}

// The guardian clears run.h5's mark moments after its run dies: waits for it, bounded by count.
bool mark_cleared(const fs::path& file) {
  for (int k = 0; k < 200; ++k) {
    if (!perigran::h5::marked_open_for_writing(file.c_str())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  return false;
}

// Continues a run stopped by a fault until it has finished: --resume from its checkpoint, or,
// with none written yet, the same command again (what the messages say to do). "" or what failed.
std::string continue_run(const fs::path& dir, const std::string& start) {
  const std::string again =
      kExe + " run " + kScene + " --out " + dir.string() + " --force" + kSettings;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const bool checkpoint = fs::exists(dir / "checkpoint.h5");
    const Exit e = run(checkpoint ? kExe + " run --resume " + dir.string() : again);
    if (e.status == 0) return "";
    if (attempt == 2) return "continuing failed (" + std::to_string(e.status) + "): " + e.output;
  }
  (void)start;
  return "";
}

const Outputs& reference() {
  static const Outputs outputs = [] {
    const fs::path dir = scratch("reference");
    const Exit e = run(kExe + " run " + kScene + " --out " + dir.string() + kSettings);
    if (e.status != 0) throw std::runtime_error("the reference run failed: " + e.output);
    return read_outputs(dir);
  }();
  return outputs;
}

int writes_of_a_run() {
  static const int writes = [] {
    const fs::path dir = scratch("count");
    const fs::path count = dir.parent_path() / "count.txt";
    run(kExe + " run " + kScene + " --out " + dir.string() + kSettings,
        "LD_PRELOAD=" + kShim + " PERIGRAN_FAULT_COUNT=" + count.string());
    std::ifstream in(count);
    int n = 0;
    in >> n;
    return n;
  }();
  return writes;
}

struct Trial {
  std::string mode; // ENOSPC, EIO or KILL
  int k;
};

struct Tally {
  std::mutex mutex;
  std::map<std::string, int> tried, stopped_before_first_checkpoint, finished_anyway;
  std::vector<std::string> failures;
};

// One injected fault into a run, then the run continued and compared with the reference.
void try_fault(const Trial& trial, Tally& tally) {
  const fs::path dir = scratch(trial.mode + "-" + std::to_string(trial.k));
  const std::string start = kExe + " run " + kScene + " --out " + dir.string() + kSettings;
  const Exit e = run(start, "LD_PRELOAD=" + kShim + " PERIGRAN_FAULT=" + trial.mode +
                                " PERIGRAN_FAULT_AT=" + std::to_string(trial.k));
  std::string failure;
  const std::string what = trial.mode + " at write " + std::to_string(trial.k);
  const bool killed = trial.mode == "KILL";
  const bool finished = e.status == 0; // the fault came after the run's last write
  if (!finished) {
    if (killed && e.status != 128 + SIGKILL)
      failure = what + ": exit " + std::to_string(e.status) + ", expected a kill: " + e.output;
    if (!killed) {
      const std::string reason =
          trial.mode == "EIO" ? "Input/output error" : "No space left on device";
      if (e.status != 4)
        failure = what + ": exit " + std::to_string(e.status) + ", expected 4: " + e.output;
      else if (e.output.find(reason) == std::string::npos ||
               (e.output.find("--resume") == std::string::npos &&
                e.output.find("start it again") == std::string::npos))
        failure = what + ": the message names no reason or no way on: " + e.output;
    }
  }
  // Once the run has its first checkpoint, run.h5 is a whole file (before, the fault may have
  // come while it was being created: the run is then started again).
  if (failure.empty() && fs::exists(dir / "checkpoint.h5")) {
    if (!mark_cleared(dir / "run.h5") || !opens_plainly(dir / "run.h5"))
      failure = what + ": run.h5 does not open with plain HDF5 after the fault";
  }
  const bool had_checkpoint = fs::exists(dir / "checkpoint.h5");
  if (failure.empty() && !finished) failure = continue_run(dir, start);
  if (failure.empty()) {
    try {
      const std::string differs = difference(read_outputs(dir), reference());
      if (!differs.empty()) failure = what + ": after continuing, " + differs + " differs";
    } catch (const std::exception& x) {
      failure = what + ": " + x.what();
    }
  }
  const std::lock_guard<std::mutex> guard(tally.mutex);
  ++tally.tried[trial.mode];
  if (finished) ++tally.finished_anyway[trial.mode];
  if (!finished && !had_checkpoint) ++tally.stopped_before_first_checkpoint[trial.mode];
  if (!failure.empty()) tally.failures.push_back(failure);
  fs::remove_all(dir);
}

void run_trials(const std::vector<Trial>& trials, Tally& tally) {
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < 2; ++w)
    workers.emplace_back([&] {
      for (std::size_t i; (i = next++) < trials.size();)
        try_fault(trials[i], tally);
    });
  for (auto& w : workers)
    w.join();
}

} // namespace

// The shim counts a run's writes, fsyncs and renames the same way every time (the campaign's k).
TEST(Faults, TheShimCountsTheSameWritesEveryTime) {
  const int first = writes_of_a_run();
  const fs::path dir = scratch("count-again");
  const fs::path count = dir.parent_path() / "count-again.txt";
  run(kExe + " run " + kScene + " --out " + dir.string() + kSettings,
      "LD_PRELOAD=" + kShim + " PERIGRAN_FAULT_COUNT=" + count.string());
  std::ifstream in(count);
  int again = 0;
  in >> again;
  EXPECT_GT(first, 100);
  EXPECT_EQ(first, again);
}

// Every k: ENOSPC at each write, EIO at every third, a kill inside every second. Each run stops
// with exit 4 and the system's reason (or is killed), its run.h5 opens with plain HDF5, and once
// continued (--resume, or started again where no checkpoint was written yet) it ends with the
// reference's time series, crossings, /fields and frames, bit for bit.
TEST(Faults, EveryInjectedFaultLeavesARunThatContinuesToTheSameBytes) {
  ASSERT_NO_THROW(reference());
  const int writes = writes_of_a_run();
  ASSERT_GT(writes, 100);
  std::vector<Trial> trials;
  for (int k = 1; k <= writes; ++k) {
    trials.push_back({"ENOSPC", k});
    if (k % 3 == 1) trials.push_back({"EIO", k});
    if (k % 2 == 0) trials.push_back({"KILL", k});
  }
  Tally tally;
  run_trials(trials, tally);
  std::ostringstream table;
  for (const auto& [mode, n] : tally.tried)
    table << mode << ": " << n << " faults, " << tally.stopped_before_first_checkpoint[mode]
          << " before the first checkpoint (started again), " << tally.finished_anyway[mode]
          << " after the run's last write\n";
  std::cout << "fault campaign over " << writes << " writes:\n" << table.str();
  EXPECT_GE(trials.size(), 500u);
  for (const auto& f : tally.failures)
    ADD_FAILURE() << f;
}

// SIGKILL at five moments of one run, each time resumed: the run ends with the time series,
// crossings, /fields and frames of one made in one go. The moments are drawn from a fixed seed as
// write counts (the shim kills the process inside its k-th write, fsync or rename), so that they
// are the same on every machine; the next test kills a run from outside, at a moment of the
// clock's choosing.
TEST(Faults, KilledFiveTimesAndResumedEndsLikeOneRun) {
  ASSERT_NO_THROW(reference());
  const int writes = writes_of_a_run();
  const fs::path dir = scratch("killed-five");
  std::uint64_t seed = 2026;
  int kills = 0;
  for (int segment = 0; segment < 5; ++segment) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    const int k = 1 + static_cast<int>((seed >> 33) % static_cast<std::uint64_t>(writes / 3));
    const std::string command =
        fs::exists(dir / "checkpoint.h5")
            ? kExe + " run --resume " + dir.string()
            : kExe + " run " + kScene + " --out " + dir.string() + " --force" + kSettings;
    const Exit e = run(command, "LD_PRELOAD=" + kShim +
                                    " PERIGRAN_FAULT=KILL PERIGRAN_FAULT_AT=" + std::to_string(k));
    if (e.status == 128 + SIGKILL) {
      ++kills;
      ASSERT_TRUE(mark_cleared(dir / "run.h5")) << "segment " << segment;
      EXPECT_TRUE(opens_plainly(dir / "run.h5")) << "segment " << segment;
    } else {
      ASSERT_EQ(e.status, 0) << e.output;
    }
  }
  EXPECT_EQ(kills, 5);
  ASSERT_EQ(continue_run(dir, ""), "");
  EXPECT_EQ(difference(read_outputs(dir), reference()), "");
}

// A run killed from outside with SIGKILL while it runs (a batch system's limit, the OOM killer):
// its guardian clears run.h5's mark, so that plain HDF5 (h5py.File) opens it, says how to
// continue, and --resume continues it.
TEST(Faults, AKilledRunOpensPlainlyAndResumes) {
  const fs::path dir = scratch("killed-outside");
  const fs::path log = dir.parent_path() / "killed-outside.log";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, 1), dup2(out, 2);
    execl(kExe.c_str(), kExe.c_str(), "run", kScene.c_str(), "--out", dir.c_str(), "--force",
          "--set", "run.steps=20000000", "--set", "output.frames_per_period=0", "--set",
          "output.fields_every=0", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Once it has written its first checkpoint (bounded by count).
  for (int k = 0; k < 1000 && !fs::exists(dir / "checkpoint.h5"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(dir / "checkpoint.h5"));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(mark_cleared(dir / "run.h5"));
  EXPECT_TRUE(opens_plainly(dir / "run.h5"));
  // The guardian's word, on the run's own stderr.
  for (int k = 0; k < 200 && bytes_of(log).find("--resume") == std::string::npos; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_NE(bytes_of(log).find("ended without closing it"), std::string::npos) << bytes_of(log);
  const Exit resumed = run(kExe + " run --resume " + dir.string() + " --halt-after 500");
  EXPECT_EQ(resumed.status, 130) << resumed.output;
  EXPECT_EQ(resumed.output.find("damaged checkpoint"), std::string::npos) << resumed.output;
}

// A second writer on a folder that a run is writing is refused, naming the first, --force and
// --resume included; the first goes on and ends as it would have.
TEST(Faults, ASecondWriterIsRefusedNamingTheFirst) {
  const fs::path dir = scratch("busy");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1), dup2(null, 2);
    execl(kExe.c_str(), kExe.c_str(), "run", kScene.c_str(), "--out", dir.c_str(), "--set",
          "run.steps=400000", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Until the first run holds its folder (bounded by count).
  for (int k = 0; k < 400 && !fs::exists(dir / "run.h5"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(dir / "run.h5"));
  const std::string holder = "pid " + std::to_string(pid);
  for (const std::string& second :
       {kExe + " run " + kScene + " --out " + dir.string() + " --force --set run.steps=1000",
        kExe + " run --resume " + dir.string(),
        kExe + " ensemble " + kScene + " --runs 2 --out " + dir.string() + " --force"}) {
    const Exit e = run(second);
    EXPECT_EQ(e.status, 2) << second << "\n" << e.output;
    EXPECT_NE(e.output.find(holder), std::string::npos) << second << "\n" << e.output;
  }
  kill(pid, SIGINT); // the first stops cleanly, with its checkpoint
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGINT) << status;
  EXPECT_TRUE(fs::exists(dir / "checkpoint.h5"));
  EXPECT_TRUE(opens_plainly(dir / "run.h5"));
  EXPECT_EQ(run(kExe + " run --resume " + dir.string() + " --halt-after 100").status, 130);
}

namespace {

// Every run.h5 under a study's folder, by its path relative to the folder.
std::vector<fs::path> runs_under(const fs::path& study) {
  std::vector<fs::path> runs;
  for (const auto& e : fs::recursive_directory_iterator(study))
    if (e.path().filename() == "run.h5")
      runs.push_back(fs::relative(e.path().parent_path(), study));
  std::sort(runs.begin(), runs.end());
  return runs;
}

// "" when every run of `study` has the outputs of the same run of `reference`, else what differs.
std::string study_difference(const fs::path& study, const fs::path& reference) {
  const auto a = runs_under(study), b = runs_under(reference);
  if (a != b || a.empty())
    return "the runs differ (" + std::to_string(a.size()) + " against " + std::to_string(b.size()) +
           ")";
  for (const auto& run : a) {
    const std::string differs =
        difference(read_outputs(study / run), read_outputs(reference / run));
    if (!differs.empty()) return run.string() + ": " + differs;
  }
  return "";
}

// Whether a run of the study was continued from its checkpoint (its log says so).
bool some_run_resumed(const fs::path& study) {
  for (const auto& run : runs_under(study))
    for (const auto& entry : perigran::read_run_file((study / run / "run.h5").string()).log)
      if (entry.kind == "resume") return true;
  return false;
}

const std::string kEnsemble = " --runs 2 --jobs 2" + kSettings;

std::string write_small_sweep(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path path = dir / "sweep.toml";
  std::ofstream(path) << "scene = \"" << kScene << "\"\n[grid]\n\"control.w\" = [2.0, 2.8]\n"
                      << "[ensemble]\nruns = 1\n[set]\n\"run.steps\" = 3000\n"
                      << "\"output.checkpoint_every\" = 1000\n";
  return path.string();
}

} // namespace

// An ensemble whose runs die by a fault (each run's k-th write fails or kills it) continues them
// from their checkpoints when it is run again, and ends with the runs of one made in one go.
TEST(Faults, AnEnsembleContinuesItsRunsAfterAFault) {
  const fs::path reference = scratch("ensemble-reference");
  ASSERT_EQ(run(kExe + " ensemble " + kScene + " --out " + reference.string() + kEnsemble).status,
            0);
  int faults = 0;
  for (const std::string mode : {"KILL", "ENOSPC"})
    for (int k : {100, 140, 180, 200}) { // after the runs' first checkpoints, before their ends
      SCOPED_TRACE(mode + " at write " + std::to_string(k));
      const fs::path dir = scratch("ensemble-" + mode + std::to_string(k));
      const std::string command =
          kExe + " ensemble " + kScene + " --out " + dir.string() + kEnsemble;
      const Exit faulted = run(command, "LD_PRELOAD=" + kShim + " PERIGRAN_FAULT=" + mode +
                                            " PERIGRAN_FAULT_AT=" + std::to_string(k));
      EXPECT_NE(faulted.status, 0) << faulted.output;
      faults += 2; // one in each run
      const Exit again = run(command);
      ASSERT_EQ(again.status, 0) << again.output;
      EXPECT_TRUE(some_run_resumed(dir)) << "the runs were started over, not continued";
      EXPECT_EQ(study_difference(dir, reference), "");
      fs::remove_all(dir);
    }
  std::cout << "ensemble: " << faults << " faults injected\n";
}

// A sharded sweep whose worker's runs are killed: the shard run again continues them, the other
// shard runs, collect merges them, and every run ends as in a sweep made in one go.
TEST(Faults, AShardedSweepContinuesAfterItsWorkerIsKilled) {
  const std::string sweep = write_small_sweep(scratch("sweep-definition"));
  const fs::path reference = scratch("sweep-reference");
  ASSERT_EQ(run(kExe + " sweep " + sweep + " --out " + reference.string()).status, 0);
  int faults = 0;
  for (int k : {30, 60, 100}) {
    SCOPED_TRACE("KILL at write " + std::to_string(k));
    const fs::path dir = scratch("sweep-" + std::to_string(k));
    const std::string shard0 = kExe + " sweep " + sweep + " --out " + dir.string() + " --shard 0/2";
    const Exit killed =
        run(shard0,
            "LD_PRELOAD=" + kShim + " PERIGRAN_FAULT=KILL PERIGRAN_FAULT_AT=" + std::to_string(k));
    EXPECT_NE(killed.status, 0) << killed.output;
    ++faults;
    ASSERT_EQ(run(shard0).status, 0);
    ASSERT_EQ(run(kExe + " sweep " + sweep + " --out " + dir.string() + " --shard 1/2").status, 0);
    const Exit collected = run(kExe + " collect " + dir.string());
    ASSERT_EQ(collected.status, 0) << collected.output;
    EXPECT_EQ(study_difference(dir, reference), "");
    fs::remove_all(dir);
  }
  std::cout << "sharded sweep: " << faults << " workers killed\n";
}

namespace {

// A small tmpfs for a full disk (needs root: mount(8)); "" when mounted, else why not.
std::string mount_tmpfs(const fs::path& dir, const std::string& size) {
  fs::create_directories(dir);
  const Exit e = run("mount -t tmpfs -o size=" + size + " tmpfs '" + dir.string() + "'");
  return e.status == 0 ? "" : "cannot mount a tmpfs here (" + e.output + ")";
}

struct Unmount {
  fs::path dir;
  ~Unmount() { run("umount '" + dir.string() + "'"); }
};

} // namespace

// A real full disk: a 3 MB tmpfs. The run stops with exit 4, naming the file, the operation and
// "No space left on device"; with room made, --resume finishes it, with the reference's outputs.
TEST(Faults, AFullDiskStopsTheRunWithItsReasonAndItContinues) {
  ASSERT_NO_THROW(reference());
  const fs::path mount = scratch("tmpfs");
  if (const std::string why = mount_tmpfs(mount, "1m"); !why.empty()) GTEST_SKIP() << why;
  const Unmount unmount{mount};
  const fs::path dir = mount / "run";
  const Exit full =
      run(kExe + " run " + kScene + " --out " + dir.string() + " --force" + kSettings);
  EXPECT_EQ(full.status, 4) << full.output;
  EXPECT_NE(full.output.find("No space left on device"), std::string::npos) << full.output;
  EXPECT_NE(full.output.find(dir.string()), std::string::npos) << full.output;
  ASSERT_TRUE(mark_cleared(dir / "run.h5"));
  ASSERT_EQ(run("mount -o remount,size=64m '" + mount.string() + "'").status, 0);
  ASSERT_EQ(continue_run(dir, ""), "");
  EXPECT_EQ(difference(read_outputs(dir), reference()), "");
}

// Before it starts, a run that would write more than its file system has free is refused (exit
// 2, nothing written) with the estimate; a large one says what it will write.
TEST(Faults, ARunThatWouldFillTheDiskIsRefusedBeforeItStarts) {
  const fs::path mount = scratch("tmpfs-small");
  if (const std::string why = mount_tmpfs(mount, "3m"); !why.empty()) GTEST_SKIP() << why;
  const Unmount unmount{mount};
  const fs::path dir = mount / "w22";
  const Exit e = run(kExe + " run " + kScene + " --out " + dir.string() +
                     " --set control.w=2.2 --set run.steps=200000 --set output.frames_from=0");
  EXPECT_EQ(e.status, 2) << e.output;
  EXPECT_NE(e.output.find("will write about"), std::string::npos) << e.output;
  EXPECT_NE(e.output.find("refused: more than the free space"), std::string::npos) << e.output;
  EXPECT_FALSE(fs::exists(dir / "run.h5"));
}

// The estimate against what a real run wrote: within a factor 1.5 either way.
TEST(Faults, TheOutputEstimateMatchesARealRun) {
  ASSERT_NO_THROW(reference());
  const fs::path dir =
      fs::temp_directory_path() / ("perigran-faults-" + std::to_string(getpid())) / "reference";
  double written = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) written += static_cast<double>(e.file_size());
  const perigran::Scene scene =
      perigran::load_scene_string(bytes_of(kScene),
                                  {"run.steps=3000", "output.checkpoint_every=1000",
                                   "output.frames_from=0", "output.frames_per_period=1"},
                                  kScene);
  const double estimate = perigran::estimate_outputs(scene).total();
  EXPECT_GT(estimate, written / 1.5) << perigran::estimate_outputs(scene).describe();
  EXPECT_LT(estimate, written * 1.5) << perigran::estimate_outputs(scene).describe();
}
