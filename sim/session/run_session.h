// One run as `perigran run` makes it, set up in one place: the run file, the simulation, the
// observers on their schedules (jam watch, time series, crossings, frames, periodic checkpoints)
// and the checkpoint that ties them. `run` and `bench` use it, and so do the tests.
//
// checkpoint.h5 holds the resolved scene (root attribute scene_toml) and one group per component,
// written and read by the component itself (sim/hdf5/checkpoint_group.h):
//   /simulation          state arrays, contact statistics, friction springs    (Simulation)
//   /run_file            lengths of run.h5's datasets                           (RunFile)
//   /section_crossings   each sphere's last unwrapped z and section cell        (SectionCrossings)
//   /jam_watch           the last period's J/J̃ samples and the hold count       (JamWatch, if any)
//   /frames              the frames listed so far in particles.pvd and wall.pvd (FrameWriter, if
//   any)
// It is written to checkpoint.h5.tmp, synced and renamed, after run.h5 is flushed and synced, so
// a crash or a full disk while writing leaves the previous one, and every row it counts is on disk.
//
// A session holds its folder (FolderLock: a second writer is refused) and a guardian process that
// clears run.h5's open-for-writing mark if the run's process is killed (folder_lock.h).
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/io/frame_writer.h"
#include "sim/io/run_file.h"
#include "sim/observe/jam_watch.h"
#include "sim/observe/section_crossings.h"
#include "sim/run/simulation.h"
#include "sim/session/folder_lock.h"

namespace perigran {

// run.h5 cannot be continued (a fault left it damaged past what its writer's guardian repairs);
// the checkpoint is sound. The run is deterministic, so running it again from step 0 gives the
// same bytes (what `perigran run --resume` then does).
struct RunFileDamaged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What `run --resume` needs to know before it continues a run.
struct Checkpoint {
  std::string scene_toml;
  ParticleState state;
  bool stopped_jammed = false; // the jam watch ended the run (run.stop_when = "jammed")
};
// Throws std::runtime_error naming the file and what is wrong with it.
Checkpoint read_checkpoint(const std::string& path);

// When frames are written: every output.frame_every steps, or output.frames_per_period frames
// per wave period at the steps nearest to k T / n; from t = output.frames_from on.
Schedule frame_schedule(const Scene& scene);

class RunSession {
public:
  // A new run into dir: run.h5 created, the spheres placed as the scene says, the setup notes and
  // the preflight warnings logged (warnings() lists the latter, for the terminal).
  static std::unique_ptr<RunSession> start(const Scene& scene, const std::filesystem::path& dir);
  // A new run from a given state (bench: every measurement from the same warmed-up state).
  static std::unique_ptr<RunSession>
  from_state(const Scene& scene, const std::filesystem::path& dir, const ParticleState& state);
  // Continues the run in dir from dir/checkpoint.h5 (scene: the checkpoint's, run.steps as given).
  static std::unique_ptr<RunSession> resume(const Scene& scene, const std::filesystem::path& dir);
  ~RunSession();

  Simulation& simulation() { return *simulation_; }
  RunFile& file() { return *file_; }
  // The series tables beside /timeseries that the scene's observers write (output.wall_power).
  static std::vector<const run_layout::SeriesTable*> series_tables(const Scene& scene);
  bool writes_frames() const { return frames_ != nullptr; }
  bool frames_on_a_thread() const { return frames_ && frames_->threaded(); }
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Writes checkpoint.h5 from every component's slice (after flushing run.h5 and the frames).
  void write_checkpoint();
  void finish() { simulation_->finish_observers(); }
  // Closes run.h5; the folder's guardian then has nothing to do (folder_lock.h).
  void close() {
    file_->close();
    lock_->file_closed();
  }

private:
  RunSession(const Scene& scene, std::filesystem::path dir);
  // Takes the folder (one writer a folder) and starts the guardian of its run.h5.
  void hold_folder();
  void attach_observers();
  void restore(const std::filesystem::path& checkpoint);

  Scene scene_;
  std::filesystem::path dir_, checkpoint_path_;
  std::shared_ptr<FolderLock> lock_;
  std::unique_ptr<RunFile> file_;
  std::unique_ptr<Simulation> simulation_;
  std::shared_ptr<SectionCrossings> crossings_;
  std::shared_ptr<FrameWriter> frames_;
  std::shared_ptr<JamWatch> jam_watch_; // only with run.stop_when = "jammed"
  std::vector<std::string> warnings_;
};

} // namespace perigran
