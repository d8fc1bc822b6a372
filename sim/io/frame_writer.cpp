#include "sim/io/frame_writer.h"

#include "sim/hdf5/h5_error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <fcntl.h>
#include <limits.h>
#include <sched.h>
#include <sys/uio.h>
#include <unistd.h>
#include <vtkAOSDataArrayTemplate.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include "sim/io/frame_layout.h"
#include "sim/io/vtp_spheres.h"
#include "sim/observe/diagnostics.h"

namespace perigran {

namespace fs = std::filesystem;

namespace {

// Writes the pieces, in order, with one writev for all of them: the arrays go to the kernel from
// where they are. A new name is written in place: no reader looks at a frame before its .pvd lists
// it, and the .pvd is rewritten (flush()) only after its frames are complete. A name that is
// already there (a resumed run writing again a frame that the .pvd on disk may list), and a .pvd
// always (`listing`: readers open it by name), is written to PATH.tmp and renamed, so that a reader
// sees the old file or the whole new one (a rename is a metadata write a frame, so new names
// are written in place).
void write_file(const fs::path& path, std::vector<iovec> pieces, bool listing = false) {
  fs::path written = path;
  int fd = listing ? -1 : ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (listing || (fd < 0 && errno == EEXIST)) {
    written = path.string() + ".tmp";
    fd = ::open(written.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  }
  if (fd < 0)
    throw OutputError(written.string() + ": cannot create the file (" + std::strerror(errno) + ")");
  std::size_t first = 0;
  int failure = 0;
  while (first < pieces.size()) {
    const int count = static_cast<int>(std::min<std::size_t>(pieces.size() - first, IOV_MAX));
    const ssize_t n = ::writev(fd, pieces.data() + first, count);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failure = n < 0 ? errno : EIO;
      break;
    }
    // Skip what was written: whole pieces, then part of the next.
    std::size_t done = static_cast<std::size_t>(n);
    while (first < pieces.size() && done >= pieces[first].iov_len)
      done -= pieces[first++].iov_len;
    if (done > 0) {
      pieces[first].iov_base = static_cast<char*>(pieces[first].iov_base) + done;
      pieces[first].iov_len -= done;
    }
  }
  if (::close(fd) != 0 && !failure) failure = errno;
  if (failure)
    throw OutputError(written.string() + ": write failed (" + std::strerror(failure) + ")");
  if (written != path) {
    std::error_code ec;
    fs::rename(written, path, ec);
    if (ec) throw OutputError(path.string() + ": replacing it failed (" + ec.message() + ")");
  }
}

} // namespace

// Arrays that do not change between frames of one series (ids, radii, Verts), built once.
struct FrameSeriesWriter::Cache {
  vtkNew<vtkXMLPolyDataWriter> writer;
  // For the thin encoder: 0, 1, …, n (ids, connectivity and offsets), the radii in both precisions.
  std::vector<std::int32_t> counting;
  std::vector<double> radii64;
  std::vector<float> radii32;
  bool written = false; // a frame has been written with these arrays
  // For VTK's writer, built when it first needs them.
  vtkSmartPointer<vtkTypeInt32Array> ids;
  vtkSmartPointer<vtkDataArray> radii;
  vtkSmartPointer<vtkCellArray> verts, none; // the vertex cells; an empty array for the others
  std::int64_t size = -1;
  double radius = -1;
  VtpPieces pieces; // the thin encoder's output, reused from frame to frame
  template <class Scalar> const std::vector<Scalar>& radii_of() const {
    if constexpr (std::is_same_v<Scalar, double>)
      return radii64;
    else
      return radii32;
  }
};

FrameSeriesWriter::FrameSeriesWriter(const std::string& directory, const std::string& name,
                                     FrameEncoder encoder)
    : encoder_(encoder), directory_(directory), name_(name), cache_(std::make_unique<Cache>()) {
  fs::create_directories(fs::path(directory_) / frame_layout::kFolder);
  // The run is one core's work: VTK's threaded (TBB) backend would spin helper threads
  // alongside it for arrays this small.
  // (vtkSMPTools.h of VTK 9.1 does not compile as C++20, so the backend is chosen by the
  // environment variable VTK reads when its SMP layer first starts; a user's choice wins.)
  setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 0);
  auto& w = cache_->writer;
  w->WriteToOutputStringOn();
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff(); // raw binary
  w->SetHeaderTypeToUInt64();
  w->SetCompressorTypeToNone();
}

FrameSeriesWriter::~FrameSeriesWriter() = default;

template <class Scalar>
void FrameSeriesWriter::write(std::int64_t step, double time, double J_over_Jtilde,
                              const Eigen::Matrix<Scalar, 3, Eigen::Dynamic>& position,
                              const Eigen::Matrix<Scalar, 3, Eigen::Dynamic>& velocity,
                              double radius, const Eigen::VectorXd* diameters) {
  using Array = vtkAOSDataArrayTemplate<Scalar>;
  const std::int64_t n = position.cols();
  Cache& c = *cache_;
  if (n >= std::numeric_limits<std::int32_t>::max())
    throw std::runtime_error(name_ + " frame: " + std::to_string(n) +
                             " spheres; a frame's Int32 ids and cells hold fewer than 2^31 - 1");
  if (c.size != n || c.radius != radius || diameters) {
    c.size = n;
    c.radius = radius;
    c.written = continues_ && !diameters; // a resumed series' arrays were written before
    continues_ = false;
    c.ids = nullptr; // VTK's arrays follow when needed
    c.counting.resize(static_cast<std::size_t>(n) + 1);
    std::iota(c.counting.begin(), c.counting.end(), std::int32_t{0});
    c.radii64.resize(static_cast<std::size_t>(n));
    c.radii32.resize(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      const double r = diameters ? 0.5 * (*diameters)[i] : radius;
      c.radii64[i] = r;
      c.radii32[i] = static_cast<float>(r);
    }
  }
  if (encoder_ == FrameEncoder::Thin) {
    const VtpSpheres<Scalar> frame{step,
                                   time,
                                   J_over_Jtilde,
                                   n,
                                   position.data(),
                                   velocity.data(),
                                   c.template radii_of<Scalar>().data(),
                                   c.counting.data(),
                                   c.written};
    if (encode_vtp_spheres(frame, c.pieces)) {
      std::vector<iovec> pieces;
      pieces.reserve(c.pieces.pieces.size());
      for (const auto& p : c.pieces.pieces)
        pieces.push_back({const_cast<void*>(p.data), p.size});
      write_pieces(std::move(pieces), step, time);
      c.written = true;
      return;
    }
  }
  if (!c.ids) {
    c.ids = vtkSmartPointer<vtkTypeInt32Array>::New();
    c.ids->SetName(frame_layout::kId);
    c.ids->SetNumberOfTuples(n);
    auto radii = vtkSmartPointer<Array>::New();
    radii->SetName(frame_layout::kRadius);
    radii->SetNumberOfTuples(n);
    for (std::int64_t i = 0; i < n; ++i)
      radii->SetValue(i, c.template radii_of<Scalar>()[i]);
    c.radii = radii;
    // Cells in 32-bit storage, so that VTK writes them as Int32 (as the thin encoder does); the
    // empty kinds too.
    vtkNew<vtkTypeInt32Array> offsets, connectivity;
    offsets->SetNumberOfTuples(n + 1);
    connectivity->SetNumberOfTuples(n);
    for (std::int64_t i = 0; i < n; ++i) {
      c.ids->SetValue(i, static_cast<std::int32_t>(i));
      offsets->SetValue(i, static_cast<std::int32_t>(i));
      connectivity->SetValue(i, static_cast<std::int32_t>(i));
    }
    offsets->SetValue(n, static_cast<std::int32_t>(n));
    c.verts = vtkSmartPointer<vtkCellArray>::New();
    c.verts->SetData(offsets, connectivity);
    c.none = vtkSmartPointer<vtkCellArray>::New();
    c.none->Use32BitStorage();
    // After thin frames, VTK's arrays are new but stand for arrays already written: their ranges,
    // cached in their information as a first write leaves them, make VTK write them as it would
    // have (vtp_spheres.h, arrays_written_before).
    if (c.written) {
      c.ids->GetRange();
      c.radii->GetRange();
    }
  }
  c.written = true;
  // Positions and velocities are handed over without copies (save = 1: VTK must not free them).
  vtkNew<Array> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetArray(const_cast<Scalar*>(position.data()), 3 * n, 1);
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  vtkNew<Array> vel;
  vel->SetName(frame_layout::kVelocity);
  vel->SetNumberOfComponents(3);
  vel->SetArray(const_cast<Scalar*>(velocity.data()), 3 * n, 1);

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(c.verts);
  poly->SetLines(c.none);
  poly->SetStrips(c.none);
  poly->SetPolys(c.none);
  poly->GetPointData()->AddArray(c.ids);
  poly->GetPointData()->AddArray(c.radii);
  poly->GetPointData()->AddArray(vel);
  poly->GetPointData()->SetActiveScalars(frame_layout::kRadius);
  write_polydata(poly, step, time, J_over_Jtilde);
}

// Field data (TIME, J_over_Jtilde, step) and the file frames/NAME_<step>.vtp, listed in the series.
void FrameSeriesWriter::write_polydata(vtkPolyData* poly, std::int64_t step, double time,
                                       double J_over_Jtilde) {
  auto field = [&](const char* name, double value) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(1);
    a->SetValue(0, value);
    poly->GetFieldData()->AddArray(a);
  };
  field(frame_layout::kTime, time);
  field(frame_layout::kJOverJTilde, J_over_Jtilde);
  vtkNew<vtkTypeInt64Array> step_array;
  step_array->SetName(frame_layout::kStep);
  step_array->SetNumberOfTuples(1);
  step_array->SetValue(0, step);
  poly->GetFieldData()->AddArray(step_array);

  // VTK's writer emits many small writes and seeks back to patch offsets; writing into its
  // output string and then the file in one call makes a frame several times cheaper.
  Cache& c = *cache_;
  c.writer->SetInputData(poly);
  if (c.writer->Write() != 1)
    throw std::runtime_error(
        (fs::path(directory_) / frame_layout::file_name(name_, step)).string() +
        ": VTK could not write the frame");
  const std::string& bytes = c.writer->GetOutputString();
  write_pieces({{const_cast<char*>(bytes.data()), bytes.size()}}, step, time);
}

void FrameSeriesWriter::write_pieces(std::vector<iovec> pieces, std::int64_t step, double time) {
  const std::string file = frame_layout::file_name(name_, step);
  write_file(fs::path(directory_) / file, std::move(pieces));
  entries_.emplace_back(time, file);
}

template void FrameSeriesWriter::write<double>(std::int64_t, double, double,
                                               const Eigen::Matrix3Xd&, const Eigen::Matrix3Xd&,
                                               double, const Eigen::VectorXd*);
template void FrameSeriesWriter::write<float>(std::int64_t, double, double, const Eigen::Matrix3Xf&,
                                              const Eigen::Matrix3Xf&, double,
                                              const Eigen::VectorXd*);

void FrameSeriesWriter::write_surface(std::int64_t step, double time, double J_over_Jtilde,
                                      const Eigen::Matrix3Xf& points,
                                      const Eigen::Matrix3Xf& velocity,
                                      const std::vector<std::int64_t>& triangles) {
  using Array = vtkAOSDataArrayTemplate<float>;
  const std::int64_t n = points.cols();
  const std::int64_t cells = static_cast<std::int64_t>(triangles.size() / 3);
  vtkNew<Array> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetArray(const_cast<float*>(points.data()), 3 * n, 1);
  vtkNew<vtkPoints> vtk_points;
  vtk_points->SetData(xyz);
  vtkNew<Array> vel;
  vel->SetName(frame_layout::kVelocity);
  vel->SetNumberOfComponents(3);
  vel->SetArray(const_cast<float*>(velocity.data()), 3 * n, 1);
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfTuples(cells + 1);
  connectivity->SetNumberOfTuples(3 * cells);
  for (std::int64_t c = 0; c <= cells; ++c)
    offsets->SetValue(c, 3 * c);
  for (std::int64_t k = 0; k < 3 * cells; ++k)
    connectivity->SetValue(k, triangles[k]);
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(vtk_points);
  poly->SetPolys(polys);
  poly->GetPointData()->AddArray(vel);
  write_polydata(poly, step, time, J_over_Jtilde);
}

void FrameSeriesWriter::write_collection() const {
  std::ostringstream out;
  {
    out << "<?xml version=\"1.0\"?>\n"
           "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n  <Collection>\n";
    out.precision(17);
    for (const auto& [time, file] : entries_)
      out << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\"0\" file=\"" << file
          << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
  }
  const std::string text = out.str();
  write_file(fs::path(directory_) / frame_layout::collection_name(name_),
             {{const_cast<char*>(text.data()), text.size()}}, /*listing=*/true);
}

FrameWriter::FrameWriter(const std::string& directory, const Scene& scene)
    : radius_(0.5 * scene.particles.diameter), particles_(directory, frame_layout::kParticles),
      wall_model_(make_wall(scene)), c_(scene.derived.c), wavelength_(scene.tube.wavelength),
      phase_grid_(!scene.output.reuse_wall_frames ? 0
                  : scene.derived.c > 0
                      ? static_cast<std::int64_t>(
                            std::ceil(scene.tube.wavelength / (scene.derived.c * scene.run.dt)))
                      : 1), // a wave that does not move: one phase
      threaded_(scene.output.frame_thread && usable_cpus() > 1) {
  if (scene.output.wall_frames)
    wall_ = std::make_unique<FrameSeriesWriter>(directory, frame_layout::kWall);
  if (threaded_) worker_ = std::thread([this] { work(); });
}

int FrameWriter::usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 2; // unknown: as if not restricted
  return std::max(1, CPU_COUNT(&set));
}

FrameWriter::~FrameWriter() {
  if (!threaded_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join(); // writes what is still queued first
}

void FrameWriter::write(const Frame& f) {
  particles_.write(f.step, f.time, f.J_over_Jtilde, f.position, f.velocity, radius_,
                   f.diameter.size() ? &f.diameter : nullptr);
  if (wall_) write_wall(f);
}

std::int64_t FrameWriter::grid_phase(double phase) const {
  return static_cast<std::int64_t>(std::nearbyint(phase * static_cast<double>(phase_grid_))) %
         phase_grid_;
}

double FrameWriter::wave_phase(double time) const {
  const double phase = std::fmod(c_ * time, wavelength_) / wavelength_;
  return phase < 0 ? phase + 1 : phase;
}

// r(t; z) and ṙ depend on t only through ct mod λ. With reuse, the wall is written only at the
// phases m / M of a fixed grid, M = ⌈λ / (c dt)⌉ (the steps in a period, rounded up): a frame
// shows the wall at the grid phase nearest its own, at most 1 / (2M), half a step's advance of the
// wave, away; the first frame at a grid phase writes its file, and later ones list that file. The
// grid bounds a run's wall files by M (100 on the paper's scene) whatever the frame schedule:
// reusing the phases written so far, as earlier versions did, kept up to twice as many.
void FrameWriter::write_wall(const Frame& f) {
  double t = f.time;
  std::int64_t m = -1;
  if (phase_grid_ > 0) {
    const double phase = wave_phase(f.time), M = static_cast<double>(phase_grid_);
    m = grid_phase(phase);
    if (const auto known = grid_files_.find(m); known != grid_files_.end())
      return wall_->repeat(f.time, known->second);
    // The time nearest the frame's at which the wave is at the grid phase (c > 0 when M > 1).
    double shift = static_cast<double>(m) / M - phase; // in wavelengths, within ±1/(2M) mod 1
    shift -= std::nearbyint(shift);
    if (phase_grid_ > 1) t += shift * wavelength_ / c_;
  }
  visit_wall(wall_model_, [&](auto& model) {
    model.update(t);
    model.frame(wall_frame_);
  });
  // The file is listed at the frame's time and says so in its TIME (its wall is within half a
  // step's advance of the wave of that time, as for every later listing).
  const WallFrame& w = wall_frame_;
  if (w.sphere_diameter > 0)
    wall_->write(f.step, f.time, f.J_over_Jtilde, w.points, w.velocities, 0.5 * w.sphere_diameter);
  else
    wall_->write_surface(f.step, f.time, f.J_over_Jtilde, w.points, w.velocities, w.triangles);
  if (m >= 0) grid_files_.emplace(m, wall_->entries().back().second);
}

// The first entry of each file is the frame that wrote it: its grid phase (grid_phase, as in
// write_wall) is the file's. A file of an earlier version, written at its frame's own phase,
// stands for the grid phase nearest it.
void FrameWriter::remember_wall_phases() {
  grid_files_.clear();
  if (!wall_ || phase_grid_ <= 0) return;
  std::set<std::string> seen;
  for (const auto& [time, file] : wall_->entries())
    if (seen.insert(file).second) grid_files_.emplace(grid_phase(wave_phase(time)), file);
}

void FrameWriter::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return; // stopping, nothing left
    Frame frame = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    try {
      if (!failure_) write(frame);
    } catch (...) {
      failure_ = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    changed_.notify_all();
  }
}

void FrameWriter::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.empty() && !busy_; });
  if (failure_) std::rethrow_exception(failure_);
}

void FrameWriter::observe(const Snapshot& snap) {
  const double Jn =
      snap.scene.derived.J_tilde > 0
          ? flux(snap.scene, snap.state) / snap.scene.derived.J_tilde
          : std::numeric_limits<double>::quiet_NaN(); // J~ = 0: undefined (preflight says so)
  const bool poly = snap.scene.particles.distribution == SizeDistribution::Uniform;
  Frame frame{
      snap.state.step,     snap.state.time,     Jn,
      snap.state.position, snap.state.velocity, poly ? snap.state.diameter : Eigen::VectorXd()};
  if (!threaded_) return write(frame);
  std::unique_lock<std::mutex> lock(mutex_);
  if (failure_) std::rethrow_exception(failure_);
  // At most 16 frames wait: memory stays bounded when the disk is slower than the run.
  changed_.wait(lock, [this] { return queue_.size() < 16; });
  queue_.push_back(std::move(frame));
  lock.unlock();
  changed_.notify_all();
}

void FrameWriter::flush() {
  if (threaded_) drain();
  particles_.write_collection();
  if (wall_) wall_->write_collection();
}

namespace {
void save_entries(CheckpointGroup& g, const char* times, const char* files,
                  const FrameSeriesWriter::Entries& entries) {
  std::vector<double> t;
  std::vector<std::string> names;
  for (const auto& [time, file] : entries)
    t.push_back(time), names.push_back(file);
  g.put(times, t.data(), t.size());
  g.put_strings(files, names);
}
FrameSeriesWriter::Entries restore_entries(const CheckpointGroup& g, const char* times,
                                           const char* files) {
  const std::vector<double> t = g.get_doubles(times);
  const std::vector<std::string> names = g.get_strings(files, static_cast<std::int64_t>(t.size()));
  FrameSeriesWriter::Entries entries;
  for (std::size_t i = 0; i < t.size(); ++i)
    entries.emplace_back(t[i], names[i]);
  return entries;
}
} // namespace

void FrameWriter::save_checkpoint(CheckpointGroup& group) const {
  save_entries(group, "particle_times", "particle_files", particles_.entries());
  save_entries(group, "wall_times", "wall_files",
               wall_ ? wall_->entries() : FrameSeriesWriter::Entries{});
}

void FrameWriter::restore_checkpoint(const CheckpointGroup& group) {
  particles_.restore(restore_entries(group, "particle_times", "particle_files"));
  if (wall_) wall_->restore(restore_entries(group, "wall_times", "wall_files"));
  remember_wall_phases();
}

} // namespace perigran
