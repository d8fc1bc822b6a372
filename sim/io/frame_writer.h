// The writing side of the VTK frames (layout: sim/io/frame_layout.h, read by
// render/frame_reader.h): a FrameSeriesWriter writes one series, NAME.pvd and
// frames/NAME_<step>.vtp (appended raw binary, UInt64 headers): sphere frames through the thin
// encoder of sim/io/vtp_spheres.h, the same bytes as vtkXMLPolyDataWriter's at a fraction of its
// cost; surfaces, and frames holding a value that is not finite, through vtkXMLPolyDataWriter
// itself. A reader never sees half a frame: the .pvd lists a frame only once it is complete, and
// the .pvd itself, like a frame written again under a name that is there already (a resumed run),
// is written to a temporary name and renamed. Mobile spheres are Float64; the wall is Float32.
// FrameWriter is the observer that writes the particles and the wall model's frame
// (sim/wall/wall_frame.h) on its schedule.
#pragma once
#include <Eigen/Core>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <sys/uio.h>
#include <thread>
#include <vector>

#include "sim/hdf5/checkpoint_group.h"
#include "sim/run/observer.h"
#include "sim/wall/wall_model.h"

class vtkPolyData;

namespace perigran {

// How sphere frames are encoded: the thin encoder, or VTK's writer for all of them (the tests
// compare the two).
enum class FrameEncoder { Thin, Vtk };

class FrameSeriesWriter {
public:
  FrameSeriesWriter(const std::string& directory, const std::string& name,
                    FrameEncoder encoder = FrameEncoder::Thin);
  ~FrameSeriesWriter();
  // Scalar double (mobile spheres: the exact state) or float (the wall: 10^4 prescribed spheres,
  // where half the bytes matter more than digits beyond the 7th).
  template <class Scalar>
  void write(std::int64_t step, double time, double J_over_Jtilde,
             const Eigen::Matrix<Scalar, 3, Eigen::Dynamic>& position,
             const Eigen::Matrix<Scalar, 3, Eigen::Dynamic>& velocity, double radius,
             const Eigen::VectorXd* diameters = nullptr); // per-sphere sizes, if polydisperse
  // A surface (a continuous wall): vertices, their velocities and triangles (3 indices each).
  void write_surface(std::int64_t step, double time, double J_over_Jtilde,
                     const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& velocity,
                     const std::vector<std::int64_t>& triangles);
  // Lists an earlier frame's file again, at a new time (a wall frame whose phase repeats).
  void repeat(double time, const std::string& file) { entries_.emplace_back(time, file); }
  void write_collection() const; // NAME.pvd
  std::size_t frames() const { return entries_.size(); }
  using Entries = std::vector<std::pair<double, std::string>>; // time, relative file name
  const Entries& entries() const { return entries_; }
  // A resumed series: its next frame is written as the one-go run writes it, as a frame after
  // others with the same arrays (vtp_spheres.h, arrays_written_before).
  void restore(Entries entries) {
    continues_ = !entries.empty();
    entries_ = std::move(entries);
  }

private:
  void write_polydata(vtkPolyData* poly, std::int64_t step, double time, double J_over_Jtilde);
  void write_pieces(std::vector<iovec> pieces, std::int64_t step, double time);
  struct Cache;
  FrameEncoder encoder_;
  std::string directory_, name_;
  std::unique_ptr<Cache> cache_;
  Entries entries_;
  bool continues_ = false; // restored with frames, none written by this process yet
};

// Writes a particles frame (and a wall frame if the scene asks) each time it observes. With
// output.frame_thread (the default) the VTK work runs on a writer thread: observe() copies the
// spheres' columns (a few kB) into a bounded queue and returns, so a second core absorbs VTK's
// per-file overhead; flush() waits until every queued frame is on disk, so checkpoints and the
// .pvd collections only ever name complete files. Errors on the writer thread surface at the next
// observe() or flush().
class FrameWriter : public Observer, public Checkpointed {
public:
  FrameWriter(const std::string& directory, const Scene& scene);
  ~FrameWriter() override;
  void observe(const Snapshot& snapshot) override;
  void flush() override;
  FrameSeriesWriter& particles() { return particles_; }
  FrameSeriesWriter* wall() { return wall_.get(); }
  // Whether frames go to a writer thread: output.frame_thread, unless this process may run on one
  // CPU only (usable_cpus()), where the thread would only take turns with the step loop.
  bool threaded() const { return threaded_; }
  // The CPUs this process may run on (its affinity mask: taskset, a cgroup's cpuset, a batch
  // system's slot), at least 1.
  static int usable_cpus();
  // Its slice of a checkpoint: the frames listed so far in particles.pvd and wall.pvd (after a
  // flush, so that every file named is complete).
  void save_checkpoint(CheckpointGroup& group) const override;
  void restore_checkpoint(const CheckpointGroup& group) override;

private:
  struct Frame {
    std::int64_t step;
    double time, J_over_Jtilde;
    Eigen::Matrix3Xd position, velocity;
    Eigen::VectorXd diameter; // empty for monodisperse spheres
  };
  void write(const Frame& frame);
  void write_wall(const Frame& frame);
  void remember_wall_phases();                 // from the wall's entries, after a restore
  double wave_phase(double time) const;        // ct mod λ, in wavelengths, in [0, 1)
  std::int64_t grid_phase(double phase) const; // the grid phase m nearest it (phase_grid_ > 0)
  void drain();
  void work();

  double radius_;
  FrameSeriesWriter particles_;
  std::unique_ptr<FrameSeriesWriter> wall_;
  Wall wall_model_; // the writer's own copy: the wall at any t follows from the scene
  WallFrame wall_frame_;
  // Reusing wall frames (write_wall): the phase grid's M (0: no reuse) and the file written at
  // each grid phase m so far.
  double c_, wavelength_;
  std::int64_t phase_grid_;
  std::map<std::int64_t, std::string> grid_files_;
  bool threaded_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Frame> queue_;
  bool busy_ = false, stopping_ = false;
  std::exception_ptr failure_;
  std::thread worker_;
};

} // namespace perigran
