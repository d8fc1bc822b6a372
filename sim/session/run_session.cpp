#include "sim/session/run_session.h"

#include "sim/number_text.h"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "sim/hdf5/file_diagnosis.h"
#include "sim/hdf5/h5_error.h"
#include "sim/io/fields_writer.h"
#include "sim/io/frame_layout.h"
#include "sim/io/timeseries_writer.h"
#include "sim/io/wall_power.h"
#include "sim/run/preflight.h"
#include "sim/version.h"

namespace perigran {

namespace fs = std::filesystem;

namespace {
// fsync(2) of a file or folder, or an OutputError naming it and the reason.
void sync_path(const std::string& path, const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  const int why = errno;
  if (fd >= 0) ::close(fd);
  if (!synced) throw OutputError(path + ": " + what + " failed (" + std::strerror(why) + ")");
}

// A fault of run.h5 found while resuming (not of the checkpoint).
struct RunFileFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};
} // namespace

namespace {

// The layout of checkpoint.h5; version 1 was one flat group written by a single function.
constexpr std::int64_t kCheckpointVersion = 2;

struct H5File {
  hid_t id;
  ~H5File() {
    if (id >= 0) H5Fclose(id);
  }
};

// Writes a checkpoint every output.checkpoint_every steps.
class PeriodicCheckpoints : public Observer {
public:
  explicit PeriodicCheckpoints(RunSession& session) : session_(session) {}
  void observe(const Snapshot& snap) override {
    if (snap.state.step == last_) return; // not twice for one step (e.g. at a resume)
    session_.write_checkpoint();
    last_ = snap.state.step;
  }

private:
  RunSession& session_;
  std::int64_t last_ = -1;
};

// Opens checkpoint.h5 and checks its version; the scene is the root's scene_toml.
H5File open_checkpoint(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!fs::exists(path)) throw std::runtime_error(path + ": no checkpoint here");
  H5File f{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)};
  if (f.id < 0) throw std::runtime_error(path + ": " + why_hdf5_unreadable(path));
  return f;
}

std::int64_t checked_version(hid_t file, const std::string& path) {
  const CheckpointGroup root = CheckpointGroup::open(file, "/");
  const std::int64_t version = root.get_int("checkpoint_version");
  if (version != kCheckpointVersion)
    throw std::runtime_error("checkpoint_version " + std::to_string(version) + ", expected " +
                             std::to_string(kCheckpointVersion) +
                             (version < kCheckpointVersion
                                  ? " (written by an earlier perigran: rerun it with this one)"
                                  : "") +
                             " in " + path);
  return version;
}

// A checkpoint's state must be one the scene could have produced before the engine indexes
// cells and lattice layers with it: N spheres, z in [0, L), centres within the lattice, sizes and
// masses as the scene allows, finite velocities.
void check_state_fits_scene(const ParticleState& s, const Scene& scene) {
  if (s.size() != scene.derived.N)
    throw std::runtime_error("simulation: " + std::to_string(s.size()) +
                             " spheres, the scene has " + std::to_string(scene.derived.N));
  const double reach =
      scene.tube.lattice_radius + 2 * scene.derived.max_diameter + std::fabs(scene.derived.b);
  for (std::int64_t i = 0; i < s.size(); ++i) {
    const double z = s.position(2, i), r = std::hypot(s.position(0, i), s.position(1, i));
    const double d = s.diameter[i];
    if (!(z >= 0 && z < scene.tube.length) || !(r <= reach) || !(d >= 0.2 && d <= 2) ||
        !(s.mass[i] > 0 && std::isfinite(s.mass[i])) || !s.velocity.col(i).allFinite())
      throw std::runtime_error(
          "simulation: sphere " + std::to_string(i) +
          " is not where, or what, the scene allows (z = " + std::to_string(z) +
          ", r = " + std::to_string(r) + ", d = " + std::to_string(d) + ")");
  }
  if (s.rotates() && !(s.angular_velocity.allFinite() && s.torque.allFinite()))
    throw std::runtime_error("simulation: non-finite rotation");
  if (!s.force.allFinite() || s.step < 0)
    throw std::runtime_error("simulation: non-finite force, or a negative step");
  // t = step·dt, summed step by step (relative rounding far below 1e-6). A time the steps cannot
  // have reached would put the wave's phase k·c·t beyond double range (NaN wall radii).
  const double reached = static_cast<double>(s.step) * scene.run.dt;
  if (!(s.time >= 0 && s.time <= reached * (1 + 1e-6) + scene.run.dt))
    throw std::runtime_error(
        "simulation: time " + std::to_string(s.time) + " after " + std::to_string(s.step) +
        " steps of dt = " + std::to_string(scene.run.dt) + " (expected about step·dt)");
}

} // namespace

Schedule frame_schedule(const Scene& scene) {
  const auto from = static_cast<std::int64_t>(std::ceil(scene.output.frames_from / scene.run.dt));
  if (scene.output.frames_per_period > 0)
    return {0,
            scene.derived.period /
                (static_cast<double>(scene.output.frames_per_period) * scene.run.dt),
            from};
  return {scene.output.frame_every, 0, 0};
}

Checkpoint read_checkpoint(const std::string& path) {
  H5File f = open_checkpoint(path);
  Checkpoint c;
  try {
    checked_version(f.id, path);
    c.scene_toml = CheckpointGroup::open(f.id, "/").get_text("scene_toml");
    c.state = Simulation::checkpointed_state(CheckpointGroup::open(f.id, "simulation"));
    if (CheckpointGroup::exists(f.id, "jam_watch"))
      c.stopped_jammed =
          std::isfinite(CheckpointGroup::open(f.id, "jam_watch").get_double("stopped_time"));
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": damaged checkpoint: " + e.what());
  }
  return c;
}

// The series tables of run.h5 beside /timeseries that the scene's observers write.
std::vector<const run_layout::SeriesTable*> RunSession::series_tables(const Scene& scene) {
  std::vector<const run_layout::SeriesTable*> tables;
  if (scene.output.wall_power) tables.push_back(&kWallPowerTable);
  return tables;
}

RunSession::RunSession(const Scene& scene, fs::path dir)
    : scene_(scene), dir_(std::move(dir)), checkpoint_path_(dir_ / "checkpoint.h5") {}

RunSession::~RunSession() = default;

// The guardian starts with the lock, before run.h5 is created or opened: a kill at any moment
// after that finds it watching.
void RunSession::hold_folder() {
  lock_ = FolderLock::hold(dir_, "perigran run --out " + dir_.string());
  lock_->watch_for_crash(dir_ / "run.h5", "Continue with: perigran run --resume " + dir_.string());
}

std::unique_ptr<RunSession> RunSession::start(const Scene& scene, const fs::path& dir) {
  std::unique_ptr<RunSession> session(new RunSession(scene, dir));
  session->hold_folder();
  session->file_ =
      std::make_unique<RunFile>((dir / "run.h5").string(), scene, series_tables(scene));
  RunFile& file = *session->file_;
  file.log(0, 0, run_layout::LogKind::start,
           "perigran " + std::string(kVersion) + " run of " + scene.source +
               " (N = " + std::to_string(scene.derived.N) + ", N_wall = " +
               std::to_string(scene.derived.N_wall) + ", " + to_string(scene.run.integrator) + ")");
  session->simulation_ = std::make_unique<Simulation>(scene);
  for (const auto& note : session->simulation_->setup_notes())
    file.log(0, 0, run_layout::LogKind::setup, note);
  std::vector<std::string> warnings = preflight(scene).warnings;
  if (scene.output.frame_every > 0) {
    const std::string aliasing = frame_layout::aliasing_warning(
        static_cast<double>(scene.output.frame_every) * scene.run.dt, scene.derived.period);
    if (!aliasing.empty()) warnings.push_back("output.frame_every: " + aliasing);
  }
  const double end_time = static_cast<double>(scene.run.steps) * scene.run.dt;
  if (scene.output.frames_per_period > 0 && scene.output.frames_from > end_time)
    warnings.push_back("this run writes no frames: it ends at t = " + shortest(end_time) +
                       ", before output.frames_from = " + shortest(scene.output.frames_from) +
                       " (--set output.frames_from=0 to have frames from the start)");
  for (const auto& warning : warnings) {
    file.log(0, 0, run_layout::LogKind::warning, warning);
    session->warnings_.push_back(warning);
  }
  session->attach_observers();
  return session;
}

std::unique_ptr<RunSession> RunSession::from_state(const Scene& scene, const fs::path& dir,
                                                   const ParticleState& state) {
  std::unique_ptr<RunSession> session(new RunSession(scene, dir));
  session->hold_folder();
  session->file_ =
      std::make_unique<RunFile>((dir / "run.h5").string(), scene, series_tables(scene));
  session->simulation_ = std::make_unique<Simulation>(scene, state);
  session->attach_observers();
  return session;
}

std::unique_ptr<RunSession> RunSession::resume(const Scene& scene, const fs::path& dir) {
  std::unique_ptr<RunSession> session(new RunSession(scene, dir));
  session->hold_folder();
  session->restore(session->checkpoint_path_);
  return session;
}

void RunSession::restore(const fs::path& path) {
  H5File f = open_checkpoint(path.string());
  try {
    checked_version(f.id, path.string());
    const CheckpointGroup simulation = CheckpointGroup::open(f.id, "simulation");
    const RunFile::Lengths lengths = RunFile::checkpointed_lengths(
        CheckpointGroup::open(f.id, "run_file"), series_tables(scene_));
    // run.h5's own faults are said as such, not as the checkpoint's: a writer killed before it
    // closed the file left HDF5's mark (cleared here: this session holds the folder), a full
    // disk left rows past the checkpoint (cut back by RunFile).
    const fs::path run_file = dir_ / "run.h5";
    try {
      const std::string cleared = clear_stale_write_flag(run_file);
      if (!cleared.empty()) warnings_.push_back(cleared);
      file_ = std::make_unique<RunFile>(run_file.string(), lengths, scene_, series_tables(scene_));
    } catch (const std::exception& e) {
      throw RunFileDamaged(e.what());
    }
    for (const auto& warning : warnings_)
      file_->log(simulation.get_double("time"), simulation.get_int("step"),
                 run_layout::LogKind::warning, warning);
    ParticleState state = Simulation::checkpointed_state(simulation);
    check_state_fits_scene(state, scene_);
    simulation_ = std::make_unique<Simulation>(scene_, std::move(state));
    file_->log(simulation_->state().time, simulation_->state().step, run_layout::LogKind::resume,
               "resumed from checkpoint.h5 at step " + std::to_string(simulation_->state().step));
    if (!file_->followable()) {
      const std::string note = "run.h5 was begun by a perigran from before SWMR: it is continued "
                               "in its older format, and readers cannot follow it while it grows";
      file_->log(simulation_->state().time, simulation_->state().step, run_layout::LogKind::warning,
                 note);
      warnings_.push_back(note);
    }
    simulation_->restore_checkpoint(simulation);
    attach_observers();
    crossings_->restore_checkpoint(CheckpointGroup::open(f.id, "section_crossings"));
    if (jam_watch_ && CheckpointGroup::exists(f.id, "jam_watch"))
      jam_watch_->restore_checkpoint(CheckpointGroup::open(f.id, "jam_watch"));
    if (frames_) frames_->restore_checkpoint(CheckpointGroup::open(f.id, "frames"));
  } catch (const RunFileDamaged&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": damaged checkpoint: " + e.what());
  }
}

void RunSession::attach_observers() {
  Simulation& sim = *simulation_;
  RunFile& file = *file_;
  if (scene_.run.stop_when == StopWhen::Jammed) {
    jam_watch_ = std::make_shared<JamWatch>(scene_);
    sim.attach(jam_watch_, {JamWatch::stride(scene_)});
  }
  sim.attach(std::make_shared<TimeseriesRecorder>(file), {scene_.output.timeseries_every});
  crossings_ =
      std::make_shared<SectionCrossings>(scene_.output.section_z, scene_.tube.length,
                                         [&file](const CrossingEvent& e) { file.append(e); });
  sim.attach(crossings_, {1});
  if (scene_.output.frame_every > 0 || scene_.output.frames_per_period > 0) {
    frames_ = std::make_shared<FrameWriter>(dir_.string(), scene_);
    sim.attach(frames_, frame_schedule(scene_));
    if (scene_.output.frame_thread && !frames_->threaded()) {
      const std::string note =
          "output.frame_thread = true, but this process may run on 1 CPU only (taskset, a "
          "cpuset, a batch slot of one core): frames are written in the step loop, where a "
          "writer thread would only take turns with it";
      file.log(simulation_->state().time, simulation_->state().step, run_layout::LogKind::warning,
               note);
      warnings_.push_back(note);
    }
  }
  if (scene_.output.fields_every > 0)
    sim.attach(std::make_shared<FieldsRecorder>(scene_, file), {scene_.output.fields_every});
  if (scene_.output.wall_power)
    sim.attach(std::make_shared<WallPowerRecorder>(scene_, file.series(kWallPowerTable)),
               {scene_.output.timeseries_every});
  sim.attach(std::make_shared<PeriodicCheckpoints>(*this), {scene_.output.checkpoint_every});
}

void RunSession::write_checkpoint() {
  if (frames_) frames_->flush(); // the checkpoint names only frames that are on disk
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const std::string temporary = checkpoint_path_.string() + ".tmp";
  {
    const hid_t fcpl = untimed_creation(H5P_FILE_CREATE); // the root group: no times either
    H5File f{H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT)};
    // The reason is read from HDF5's error stack, which the next call (H5Pclose) clears.
    const std::string failed = f.id < 0 ? h5::failure("creating the checkpoint") : "";
    H5Pclose(fcpl);
    if (f.id < 0) throw OutputError(temporary + ": " + failed);
    try {
      {
        CheckpointGroup root = CheckpointGroup::open(f.id, "/");
        root.put("checkpoint_version", kCheckpointVersion);
        root.put("scene_toml", scene_.to_toml());
        root.put("perigran_version", std::string(kVersion));
      }
      auto slice = [&](const char* name, const auto& save) {
        CheckpointGroup group = CheckpointGroup::create(f.id, name);
        save(group);
      };
      slice("simulation", [&](CheckpointGroup& g) { simulation_->save_checkpoint(g); });
      slice("run_file", [&](CheckpointGroup& g) { file_->save_checkpoint(g); });
      slice("section_crossings", [&](CheckpointGroup& g) { crossings_->save_checkpoint(g); });
      if (jam_watch_)
        slice("jam_watch", [&](CheckpointGroup& g) { jam_watch_->save_checkpoint(g); });
      if (frames_) slice("frames", [&](CheckpointGroup& g) { frames_->save_checkpoint(g); });
      if (H5Fflush(f.id, H5F_SCOPE_GLOBAL) < 0) {
        f.id = -1; // left to the kernel: HDF5 1.10.8 can crash closing a file whose flush failed
        throw OutputError(temporary + ": " + h5::failure("writing the checkpoint"));
      }
      const hid_t id = f.id;
      f.id = -1;
      if (H5Fclose(id) < 0)
        throw OutputError(temporary + ": " + h5::failure("closing the checkpoint"));

    } catch (const OutputError&) {
      f.id = -1; // left to the kernel: HDF5 1.10.8 can crash closing a file a write failed on
      throw;
    } catch (const std::exception& e) {
      f.id = -1;
      throw OutputError(temporary + ": " +
                        h5::failure(std::string("writing the checkpoint (") + e.what() + ")"));
    }
  }
  // On disk before it replaces the previous one, and the rename on disk before the run goes on.
  sync_path(temporary, "syncing the checkpoint");
  std::error_code ec;
  fs::rename(temporary, checkpoint_path_, ec);
  if (ec)
    throw OutputError(checkpoint_path_.string() + ": replacing the checkpoint failed (" +
                      ec.message() + ")");
  sync_path(dir_.string(), "syncing the folder after the checkpoint");
}

} // namespace perigran
