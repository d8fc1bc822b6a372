#include "sim/io/checkpoint.h"

#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "sim/io/file_diagnosis.h"
#include "sim/version.h"

namespace perigran {

namespace {

namespace fs = std::filesystem;
constexpr int kCheckpointVersion = 1;
constexpr std::size_t kNameLength = 64;

struct File {
  hid_t id;
  ~File() {
    if (id >= 0) H5Fclose(id);
  }
};

void write_array(hid_t file, const char* name, hid_t type, const void* data, hsize_t rows,
                 hsize_t cols) {
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols == 0 ? 1 : 2, dims, nullptr);
  const hid_t ds = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t status = (rows == 0) ? 0 : H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(ds);
  H5Sclose(space);
  if (ds < 0 || status < 0) throw std::runtime_error(std::string("cannot write ") + name);
}

// Reads a dataset of exactly `count` elements of `type`.
void read_array(hid_t file, const char* name, hid_t type, void* data, hsize_t count) {
  const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error(std::string("missing dataset ") + name);
  const hid_t space = H5Dget_space(ds);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  H5Sclose(space);
  herr_t status = 0;
  if (n != static_cast<hssize_t>(count))
    status = -1;
  else if (count > 0)
    status = H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(ds);
  if (status < 0)
    throw std::runtime_error(std::string(name) + ": expected " + std::to_string(count) + " values");
}

hsize_t extent(hid_t file, const char* name) {
  const hid_t ds = H5Dopen2(file, name, H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error(std::string("missing dataset ") + name);
  const hid_t space = H5Dget_space(ds);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(ds);
  return dims[0];
}

void write_scalar(hid_t file, const char* name, hid_t type, const void* value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, value);
  H5Aclose(attr);
  H5Sclose(space);
}

void read_scalar(hid_t file, const char* name, hid_t type, void* value) {
  const hid_t attr = H5Aopen(file, name, H5P_DEFAULT);
  if (attr < 0) throw std::runtime_error(std::string("missing attribute ") + name);
  const herr_t status = H5Aread(attr, type, value);
  H5Aclose(attr);
  if (status < 0) throw std::runtime_error(std::string("unreadable attribute ") + name);
}

hid_t string_type(std::size_t size) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, size);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}

void write_entries(hid_t file, const char* times, const char* names,
                   const FrameSeries::Entries& e) {
  std::vector<double> t;
  std::vector<char> n(e.size() * kNameLength, '\0');
  for (std::size_t i = 0; i < e.size(); ++i) {
    t.push_back(e[i].first);
    std::strncpy(&n[i * kNameLength], e[i].second.c_str(), kNameLength - 1);
  }
  write_array(file, times, H5T_NATIVE_DOUBLE, t.data(), t.size(), 0);
  const hid_t type = string_type(kNameLength);
  write_array(file, names, type, n.data(), e.size(), 0);
  H5Tclose(type);
}

FrameSeries::Entries read_entries(hid_t file, const char* times, const char* names) {
  const hsize_t count = extent(file, times);
  std::vector<double> t(count);
  std::vector<char> n(count * kNameLength);
  read_array(file, times, H5T_NATIVE_DOUBLE, t.data(), count);
  const hid_t type = string_type(kNameLength);
  read_array(file, names, type, n.data(), count);
  H5Tclose(type);
  FrameSeries::Entries out;
  for (hsize_t i = 0; i < count; ++i)
    out.emplace_back(t[i],
                     std::string(&n[i * kNameLength], strnlen(&n[i * kNameLength], kNameLength)));
  return out;
}

} // namespace

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const std::string temporary = path + ".tmp";
  {
    File f{H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)};
    if (f.id < 0) throw std::runtime_error(temporary + ": cannot create the checkpoint");
    const ParticleState& s = c.state;
    const auto n = static_cast<hsize_t>(s.size());
    const int version = kCheckpointVersion;
    write_scalar(f.id, "checkpoint_version", H5T_NATIVE_INT, &version);
    const hid_t text = string_type(c.scene_toml.size() + 1);
    write_scalar(f.id, "scene_toml", text, c.scene_toml.c_str());
    H5Tclose(text);
    const std::string version_text(kVersion);
    const hid_t vt = string_type(version_text.size() + 1);
    write_scalar(f.id, "perigran_version", vt, version_text.c_str());
    H5Tclose(vt);
    write_scalar(f.id, "time", H5T_NATIVE_DOUBLE, &s.time);
    write_scalar(f.id, "step", H5T_NATIVE_INT64, &s.step);
    write_scalar(f.id, "contacts", H5T_NATIVE_INT64, &c.stats.contacts);
    write_scalar(f.id, "max_overlap", H5T_NATIVE_DOUBLE, &c.stats.max_overlap);
    write_scalar(f.id, "max_overlap_share", H5T_NATIVE_DOUBLE, &c.stats.max_overlap_share);
    write_scalar(f.id, "rows", H5T_NATIVE_INT64, &c.run_file.rows);
    write_scalar(f.id, "crossing_rows", H5T_NATIVE_INT64, &c.run_file.crossings);
    write_scalar(f.id, "log_rows", H5T_NATIVE_INT64, &c.run_file.logs);
    write_scalar(f.id, "friction_evaluation", H5T_NATIVE_INT64, &c.friction_evaluation);
    write_scalar(f.id, "crossings_previous_time", H5T_NATIVE_DOUBLE, &c.crossings.previous_time);
    const int rotates = s.rotates() ? 1 : 0;
    write_scalar(f.id, "rotates", H5T_NATIVE_INT, &rotates);
    write_array(f.id, "position", H5T_NATIVE_DOUBLE, s.position.data(), n, 3);
    write_array(f.id, "velocity", H5T_NATIVE_DOUBLE, s.velocity.data(), n, 3);
    write_array(f.id, "force", H5T_NATIVE_DOUBLE, s.force.data(), n, 3);
    write_array(f.id, "image", H5T_NATIVE_INT64, s.image.data(), n, 0);
    write_array(f.id, "diameter", H5T_NATIVE_DOUBLE, s.diameter.data(), n, 0);
    write_array(f.id, "mass", H5T_NATIVE_DOUBLE, s.mass.data(), n, 0);
    if (rotates) {
      write_array(f.id, "angular_velocity", H5T_NATIVE_DOUBLE, s.angular_velocity.data(), n, 3);
      write_array(f.id, "torque", H5T_NATIVE_DOUBLE, s.torque.data(), n, 3);
    }
    std::vector<std::int64_t> keys, touched;
    std::vector<double> zeta;
    for (const auto& [key, spring] : c.springs) {
      keys.push_back(key);
      touched.push_back(spring.touched);
      zeta.insert(zeta.end(), spring.zeta, spring.zeta + 3);
    }
    write_array(f.id, "spring_key", H5T_NATIVE_INT64, keys.data(), keys.size(), 0);
    write_array(f.id, "spring_touched", H5T_NATIVE_INT64, touched.data(), touched.size(), 0);
    write_array(f.id, "spring_zeta", H5T_NATIVE_DOUBLE, zeta.data(), keys.size(), 3);
    write_array(f.id, "crossings_previous", H5T_NATIVE_DOUBLE, c.crossings.previous.data(),
                c.crossings.previous.size(), 0);
    write_array(f.id, "crossings_cell", H5T_NATIVE_INT64, c.crossings.cell.data(),
                c.crossings.cell.size(), 0);
    write_array(f.id, "jam_window", H5T_NATIVE_DOUBLE, c.jam_watch.window.data(),
                c.jam_watch.window.size(), 0);
    write_scalar(f.id, "jam_seen", H5T_NATIVE_INT64, &c.jam_watch.seen);
    write_scalar(f.id, "jam_held", H5T_NATIVE_INT64, &c.jam_watch.held);
    write_scalar(f.id, "jam_stopped_time", H5T_NATIVE_DOUBLE, &c.jam_watch.stopped_time);
    write_entries(f.id, "particle_frame_times", "particle_frame_files", c.particle_frames);
    write_entries(f.id, "wall_frame_times", "wall_frame_files", c.wall_frames);
    if (H5Fflush(f.id, H5F_SCOPE_GLOBAL) < 0)
      throw std::runtime_error(temporary + ": flush failed");
  }
  fs::rename(temporary, path);
}

Checkpoint read_checkpoint(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!fs::exists(path)) throw std::runtime_error(path + ": no checkpoint here");
  File f{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)};
  if (f.id < 0) throw std::runtime_error(path + ": " + why_hdf5_unreadable(path));
  Checkpoint c;
  try {
    int version = 0;
    read_scalar(f.id, "checkpoint_version", H5T_NATIVE_INT, &version);
    if (version != kCheckpointVersion)
      throw std::runtime_error("checkpoint_version " + std::to_string(version) + ", expected " +
                               std::to_string(kCheckpointVersion));
    {
      const hid_t attr = H5Aopen(f.id, "scene_toml", H5P_DEFAULT);
      if (attr < 0) throw std::runtime_error("missing attribute scene_toml");
      const hid_t type = H5Aget_type(attr);
      std::string buffer(H5Tget_size(type) + 1, '\0');
      H5Aread(attr, type, buffer.data());
      H5Tclose(type);
      H5Aclose(attr);
      c.scene_toml = buffer.c_str();
    }
    const auto n = static_cast<std::int64_t>(extent(f.id, "position"));
    ParticleState& s = c.state;
    s = ParticleState(n);
    read_scalar(f.id, "time", H5T_NATIVE_DOUBLE, &s.time);
    read_scalar(f.id, "step", H5T_NATIVE_INT64, &s.step);
    read_scalar(f.id, "contacts", H5T_NATIVE_INT64, &c.stats.contacts);
    read_scalar(f.id, "max_overlap", H5T_NATIVE_DOUBLE, &c.stats.max_overlap);
    read_scalar(f.id, "max_overlap_share", H5T_NATIVE_DOUBLE, &c.stats.max_overlap_share);
    read_scalar(f.id, "rows", H5T_NATIVE_INT64, &c.run_file.rows);
    read_scalar(f.id, "crossing_rows", H5T_NATIVE_INT64, &c.run_file.crossings);
    read_scalar(f.id, "log_rows", H5T_NATIVE_INT64, &c.run_file.logs);
    read_scalar(f.id, "friction_evaluation", H5T_NATIVE_INT64, &c.friction_evaluation);
    read_scalar(f.id, "crossings_previous_time", H5T_NATIVE_DOUBLE, &c.crossings.previous_time);
    int rotates = 0;
    read_scalar(f.id, "rotates", H5T_NATIVE_INT, &rotates);
    read_array(f.id, "position", H5T_NATIVE_DOUBLE, s.position.data(), 3 * n);
    read_array(f.id, "velocity", H5T_NATIVE_DOUBLE, s.velocity.data(), 3 * n);
    read_array(f.id, "force", H5T_NATIVE_DOUBLE, s.force.data(), 3 * n);
    read_array(f.id, "image", H5T_NATIVE_INT64, s.image.data(), n);
    read_array(f.id, "diameter", H5T_NATIVE_DOUBLE, s.diameter.data(), n);
    read_array(f.id, "mass", H5T_NATIVE_DOUBLE, s.mass.data(), n);
    if (rotates) {
      s.angular_velocity = Eigen::Matrix3Xd::Zero(3, n);
      s.torque = Eigen::Matrix3Xd::Zero(3, n);
      read_array(f.id, "angular_velocity", H5T_NATIVE_DOUBLE, s.angular_velocity.data(), 3 * n);
      read_array(f.id, "torque", H5T_NATIVE_DOUBLE, s.torque.data(), 3 * n);
    }
    const hsize_t springs = extent(f.id, "spring_key");
    std::vector<std::int64_t> keys(springs), touched(springs);
    std::vector<double> zeta(3 * springs);
    read_array(f.id, "spring_key", H5T_NATIVE_INT64, keys.data(), springs);
    read_array(f.id, "spring_touched", H5T_NATIVE_INT64, touched.data(), springs);
    read_array(f.id, "spring_zeta", H5T_NATIVE_DOUBLE, zeta.data(), 3 * springs);
    for (hsize_t k = 0; k < springs; ++k) {
      TangentialSpring spring;
      std::copy(&zeta[3 * k], &zeta[3 * k] + 3, spring.zeta);
      spring.touched = touched[k];
      c.springs.emplace_back(keys[k], spring);
    }
    const hsize_t remembered = extent(f.id, "crossings_previous");
    c.crossings.previous.resize(remembered);
    c.crossings.cell.resize(remembered);
    read_array(f.id, "crossings_previous", H5T_NATIVE_DOUBLE, c.crossings.previous.data(),
               remembered);
    read_array(f.id, "crossings_cell", H5T_NATIVE_INT64, c.crossings.cell.data(), remembered);
    if (H5Lexists(f.id, "jam_window", H5P_DEFAULT) > 0) { // absent in checkpoints before stop_when
      const hsize_t samples = extent(f.id, "jam_window");
      if (samples != 0 && samples != static_cast<hsize_t>(JamWatch::kSamplesPerPeriod))
        throw std::runtime_error("jam_window has " + std::to_string(samples) +
                                 " samples, expected 0 or " +
                                 std::to_string(JamWatch::kSamplesPerPeriod));
      c.jam_watch.window.resize(samples);
      read_array(f.id, "jam_window", H5T_NATIVE_DOUBLE, c.jam_watch.window.data(), samples);
      read_scalar(f.id, "jam_seen", H5T_NATIVE_INT64, &c.jam_watch.seen);
      read_scalar(f.id, "jam_held", H5T_NATIVE_INT64, &c.jam_watch.held);
      read_scalar(f.id, "jam_stopped_time", H5T_NATIVE_DOUBLE, &c.jam_watch.stopped_time);
    }
    c.particle_frames = read_entries(f.id, "particle_frame_times", "particle_frame_files");
    c.wall_frames = read_entries(f.id, "wall_frame_times", "wall_frame_files");
    if (!s.position.allFinite() || !s.velocity.allFinite())
      throw std::runtime_error("non-finite positions or velocities");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": damaged checkpoint: " + e.what());
  }
  return c;
}

} // namespace perigran
