#include "sim/io/run_file.h"

#include <type_traits>

#include "sim/hdf5/h5_checks.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

#include "sim/hdf5/file_diagnosis.h"
#include "sim/version.h"

namespace perigran {

namespace {

constexpr hsize_t kChunkRows = 4096;

struct CrossingRecord {
  double t;
  std::int64_t particle;
  std::int8_t direction;
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return id;
}

hid_t create_series(hid_t group, const char* name, hid_t type, hsize_t chunk = kChunkRows) {
  const hsize_t dims[1] = {0}, max_dims[1] = {H5S_UNLIMITED}, chunk_dims[1] = {chunk};
  const hid_t space = H5Screate_simple(1, dims, max_dims);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 1, chunk_dims);
  H5Pset_obj_track_times(dcpl, 0); // no creation times: same run, same bytes
  const hid_t ds = H5Dcreate2(group, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  H5Sclose(space);
  return checked(ds, std::string("creating dataset ") + name);
}

void append_rows(hid_t ds, hid_t mem_type, const void* data, hsize_t count, hsize_t already) {
  if (count == 0) return;
  const hsize_t new_size[1] = {already + count}, start[1] = {already}, n[1] = {count};
  check(H5Dset_extent(ds, new_size), "extending a dataset");
  const hid_t file_space = H5Dget_space(ds);
  H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, n, nullptr);
  const hid_t mem_space = H5Screate_simple(1, n, nullptr);
  const herr_t status = H5Dwrite(ds, mem_type, mem_space, file_space, H5P_DEFAULT, data);
  H5Sclose(mem_space);
  H5Sclose(file_space);
  check(status, "writing rows");
}

// Groups without time stamps, so that the same run writes the same bytes.
hid_t create_group(hid_t parent, const char* name) {
  const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(gcpl, 0);
  const hid_t g = H5Gcreate2(parent, name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  return checked(g, std::string("creating group ") + name);
}

hid_t fixed_string(std::size_t size) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, size);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}

void write_attribute(hid_t object, const std::string& name, const std::string& value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  // Numbers are stored as numbers, so that h5py gives floats and ints, not strings.
  char* end = nullptr;
  const long long as_int = std::strtoll(value.c_str(), &end, 10);
  const bool is_int = !value.empty() && *end == '\0';
  const double as_double = std::strtod(value.c_str(), &end);
  const bool is_double = !value.empty() && *end == '\0';
  hid_t attr;
  if (is_int) {
    const std::int64_t v = as_int;
    attr = H5Acreate2(object, name.c_str(), H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attr, H5T_NATIVE_INT64, &v);
  } else if (is_double) {
    attr = H5Acreate2(object, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attr, H5T_NATIVE_DOUBLE, &as_double);
  } else {
    const hid_t type = fixed_string(std::max<std::size_t>(1, value.size() + 1));
    attr = H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attr, type, value.c_str());
    H5Tclose(type);
  }
  H5Aclose(attr);
  H5Sclose(space);
}

// The shortest text that reads back to the same double ("0.0548", not 0.054800000000000001).
std::string fmt(double v) {
  char buffer[64];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
}

} // namespace

RunFile::RunFile(const std::string& path, const Scene& scene) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported by exceptions
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0)
    throw std::runtime_error(path + ": cannot create the HDF5 file (" + std::strerror(errno) + ")");

  const hid_t scene_group = create_group(file_, "scene");
  for (const auto& [key, value] : scene.resolved())
    write_attribute(scene_group, key, value);
  const auto& D = scene.derived;
  const std::pair<const char*, std::string> derived[] = {
      {"N", std::to_string(D.N)},
      {"N_wall", std::to_string(D.N_wall)},
      {"N_wall_per_layer", std::to_string(D.per_layer)},
      {"N_layers", std::to_string(D.layers)},
      {"b", fmt(D.b)},
      {"c", fmt(D.c)},
      {"J_tilde", fmt(D.J_tilde)},
      {"rho_bar", fmt(D.rho_bar)},
      {"phi", fmt(D.phi)},
      {"period", fmt(D.period)},
      {"restitution", fmt(D.restitution)},
      {"dt_stable", fmt(D.dt_stable)},
      {"dt", fmt(scene.run.dt)},
      {"seed", std::to_string(scene.run.seed)},
      {"integrator", to_string(scene.run.integrator)},
      {"initial", to_string(scene.run.initial)},
      {"wave_direction", "-z"},
      {"source", scene.source},
      {"format_version", std::to_string(kFormatVersion)},
      {"perigran_version", std::string(kVersion)},
      {"resolved_toml", scene.annotated_toml()}, // the text `perigran run --print-scene` prints
  };
  for (const auto& [key, value] : derived)
    write_attribute(scene_group, key, value);
  H5Gclose(scene_group);

  const hid_t ts = create_group(file_, "timeseries");
  t_ = create_series(ts, "t", H5T_NATIVE_DOUBLE);
  step_ = create_series(ts, "step", H5T_NATIVE_INT64);
  J_ = create_series(ts, "J", H5T_NATIVE_DOUBLE);
  Jn_ = create_series(ts, "J_over_Jtilde", H5T_NATIVE_DOUBLE);
  ke_ = create_series(ts, "kinetic_energy", H5T_NATIVE_DOUBLE);
  overlap_ = create_series(ts, "max_overlap", H5T_NATIVE_DOUBLE);
  contacts_ = create_series(ts, "contacts", H5T_NATIVE_INT64);
  H5Gclose(ts);

  make_types();

  const hid_t events = create_group(file_, "events");
  // On disk the compound is packed (17 bytes a row): the struct's padding never reaches the file,
  // so the same run writes the same bytes.
  const hid_t packed = H5Tcopy(crossing_type_);
  H5Tpack(packed);
  crossings_ds_ = create_series(events, "crossings", packed, 1024);
  H5Tclose(packed);
  log_ds_ = create_series(events, "log", log_type_, 64);
  H5Gclose(events);
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing " + path);
}

void RunFile::make_types() {
  crossing_type_ = H5Tcreate(H5T_COMPOUND, sizeof(CrossingRecord));
  H5Tinsert(crossing_type_, "t", HOFFSET(CrossingRecord, t), H5T_NATIVE_DOUBLE);
  H5Tinsert(crossing_type_, "particle", HOFFSET(CrossingRecord, particle), H5T_NATIVE_INT64);
  H5Tinsert(crossing_type_, "direction", HOFFSET(CrossingRecord, direction), H5T_NATIVE_INT8);
  log_type_ = H5Tcreate(H5T_COMPOUND, sizeof(LogRecord));
  const hid_t kind_type = fixed_string(sizeof(LogRecord::kind));
  const hid_t message_type = fixed_string(sizeof(LogRecord::message));
  H5Tinsert(log_type_, "t", HOFFSET(LogRecord, t), H5T_NATIVE_DOUBLE);
  H5Tinsert(log_type_, "step", HOFFSET(LogRecord, step), H5T_NATIVE_INT64);
  H5Tinsert(log_type_, "kind", HOFFSET(LogRecord, kind), kind_type);
  H5Tinsert(log_type_, "message", HOFFSET(LogRecord, message), message_type);
  H5Tclose(kind_type);
  H5Tclose(message_type);
}

RunFile::RunFile(const std::string& path, const Lengths& keep) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file_ < 0) throw std::runtime_error(path + ": cannot open the run file to continue it");
  auto open = [&](const char* name, std::int64_t length) {
    const hid_t ds = H5Dopen2(file_, name, H5P_DEFAULT);
    if (ds < 0) throw std::runtime_error(path + ": missing dataset " + name);
    hsize_t n = 0;
    try {
      n = h5check::extent(ds, 1, H5T_NO_CLASS, 1, path + ": " + name)[0];
    } catch (...) {
      H5Dclose(ds);
      throw;
    }
    if (static_cast<std::int64_t>(n) < length)
      throw std::runtime_error(path + ": " + name + " holds " + std::to_string(n) +
                               " rows, fewer than the checkpoint's " + std::to_string(length));
    const hsize_t cut[1] = {static_cast<hsize_t>(length)};
    check(H5Dset_extent(ds, cut), std::string("cutting back ") + name);
    return ds;
  };
  t_ = open("/timeseries/t", keep.rows);
  step_ = open("/timeseries/step", keep.rows);
  J_ = open("/timeseries/J", keep.rows);
  Jn_ = open("/timeseries/J_over_Jtilde", keep.rows);
  ke_ = open("/timeseries/kinetic_energy", keep.rows);
  overlap_ = open("/timeseries/max_overlap", keep.rows);
  contacts_ = open("/timeseries/contacts", keep.rows);
  crossings_ds_ = open("/events/crossings", keep.crossings);
  log_ds_ = open("/events/log", keep.logs);
  rows_total_ = keep.rows;
  crossings_total_ = keep.crossings;
  logs_total_ = keep.logs;
  make_types();
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing " + path);
}

RunFile::~RunFile() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() was the caller's chance to hear about it.
  }
}

void RunFile::log(double t, std::int64_t step, const std::string& kind,
                  const std::string& message) {
  LogRecord r{};
  r.t = t;
  r.step = step;
  std::strncpy(r.kind, kind.c_str(), sizeof r.kind - 1);
  std::strncpy(r.message, message.c_str(), sizeof r.message - 1);
  logs_.push_back(r);
}

void RunFile::flush() {
  if (file_ < 0) return;
  const hsize_t n = rows_.size();
  if (n > 0) {
    std::vector<double> column(n);
    std::vector<std::int64_t> integers(n);
    auto write_double = [&](hid_t ds, auto member) {
      for (hsize_t i = 0; i < n; ++i)
        column[i] = rows_[i].*member;
      append_rows(ds, H5T_NATIVE_DOUBLE, column.data(), n, rows_total_);
    };
    auto write_int = [&](hid_t ds, auto member) {
      for (hsize_t i = 0; i < n; ++i)
        integers[i] = rows_[i].*member;
      append_rows(ds, H5T_NATIVE_INT64, integers.data(), n, rows_total_);
    };
    write_double(t_, &TimeseriesRow::t);
    write_int(step_, &TimeseriesRow::step);
    write_double(J_, &TimeseriesRow::J);
    write_double(Jn_, &TimeseriesRow::J_over_Jtilde);
    write_double(ke_, &TimeseriesRow::kinetic_energy);
    write_double(overlap_, &TimeseriesRow::max_overlap);
    write_int(contacts_, &TimeseriesRow::contacts);
    rows_total_ += n;
    rows_.clear();
  }
  if (!crossings_.empty()) {
    std::vector<CrossingRecord> records;
    records.reserve(crossings_.size());
    for (const auto& e : crossings_)
      records.push_back({e.t, e.particle, static_cast<std::int8_t>(e.direction)});
    append_rows(crossings_ds_, crossing_type_, records.data(), records.size(), crossings_total_);
    crossings_total_ += records.size();
    crossings_.clear();
  }
  if (!logs_.empty()) {
    append_rows(log_ds_, log_type_, logs_.data(), logs_.size(), logs_total_);
    logs_total_ += logs_.size();
    logs_.clear();
  }
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing run.h5");
}

void RunFile::close() {
  if (file_ < 0) return;
  flush();
  for (hid_t ds : {t_, step_, J_, Jn_, ke_, overlap_, contacts_, crossings_ds_, log_ds_})
    H5Dclose(ds);
  H5Tclose(crossing_type_);
  H5Tclose(log_type_);
  H5Fclose(file_);
  file_ = -1;
}

// ---------------------------------------------------------------------------------------------
namespace {

template <class T> std::vector<T> read_series(hid_t file, const char* path, hid_t mem_type) {
  std::vector<T> out;
  const hid_t ds = H5Dopen2(file, path, H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error(std::string("missing dataset ") + path);
  constexpr H5T_class_t kClass = std::is_same_v<T, double>         ? H5T_FLOAT
                                 : std::is_same_v<T, std::int64_t> ? H5T_INTEGER
                                                                   : H5T_COMPOUND;
  try {
    out.resize(h5check::extent(ds, 1, kClass, sizeof(T), path)[0]);
  } catch (...) {
    H5Dclose(ds);
    throw;
  }
  if (!out.empty() && H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    H5Dclose(ds);
    throw std::runtime_error(std::string("cannot read ") + path);
  }
  H5Dclose(ds);
  return out;
}

herr_t collect_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  auto* out = static_cast<std::vector<std::pair<std::string, std::string>>*>(data);
  const hid_t attr = H5Aopen(object, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  std::string value;
  // One value per attribute, as perigran writes them: an array (a damaged or foreign file) is
  // shown as such, never read into a single number's room.
  const hid_t space = H5Aget_space(attr);
  const hssize_t values = space < 0 ? -1 : H5Sget_simple_extent_npoints(space);
  if (space >= 0) H5Sclose(space);
  if (values != 1) {
    H5Tclose(type);
    H5Aclose(attr);
    out->emplace_back(name, "(not a single value: " + std::to_string(values) + " values)");
    return 0;
  }
  switch (H5Tget_class(type)) {
  case H5T_INTEGER: {
    std::int64_t v = 0;
    H5Aread(attr, H5T_NATIVE_INT64, &v);
    value = std::to_string(v);
    break;
  }
  case H5T_FLOAT: {
    double v = 0;
    H5Aread(attr, H5T_NATIVE_DOUBLE, &v);
    value = fmt(v);
    break;
  }
  case H5T_STRING: {
    const std::size_t size = H5Tget_size(type);
    std::string buffer(size + 1, '\0');
    if (!H5Tis_variable_str(type)) H5Aread(attr, type, buffer.data());
    value = buffer.c_str();
    break;
  }
  default:
    value = "?";
  }
  H5Tclose(type);
  H5Aclose(attr);
  out->emplace_back(name, value);
  return 0;
}

} // namespace

std::string RunFileContents::attribute(const std::string& name) const {
  for (const auto& [k, v] : scene)
    if (k == name) return v;
  return "";
}

RunFileContents read_run_file(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error(path + ": " + why_hdf5_unreadable(path));
  RunFileContents c;
  try {
    const hid_t scene = H5Gopen2(file, "scene", H5P_DEFAULT);
    if (scene < 0) throw std::runtime_error("missing group /scene");
    hsize_t index = 0;
    H5Aiterate2(scene, H5_INDEX_CRT_ORDER, H5_ITER_INC, &index, collect_attribute, &c.scene);
    if (c.scene.empty())
      H5Aiterate2(scene, H5_INDEX_NAME, H5_ITER_INC, &index, collect_attribute, &c.scene);
    H5Gclose(scene);
    c.t = read_series<double>(file, "/timeseries/t", H5T_NATIVE_DOUBLE);
    c.step = read_series<std::int64_t>(file, "/timeseries/step", H5T_NATIVE_INT64);
    c.J = read_series<double>(file, "/timeseries/J", H5T_NATIVE_DOUBLE);
    c.J_over_Jtilde = read_series<double>(file, "/timeseries/J_over_Jtilde", H5T_NATIVE_DOUBLE);
    c.kinetic_energy = read_series<double>(file, "/timeseries/kinetic_energy", H5T_NATIVE_DOUBLE);
    c.max_overlap = read_series<double>(file, "/timeseries/max_overlap", H5T_NATIVE_DOUBLE);
    c.contacts = read_series<std::int64_t>(file, "/timeseries/contacts", H5T_NATIVE_INT64);

    const hid_t crossing_type = H5Tcreate(H5T_COMPOUND, sizeof(CrossingRecord));
    H5Tinsert(crossing_type, "t", HOFFSET(CrossingRecord, t), H5T_NATIVE_DOUBLE);
    H5Tinsert(crossing_type, "particle", HOFFSET(CrossingRecord, particle), H5T_NATIVE_INT64);
    H5Tinsert(crossing_type, "direction", HOFFSET(CrossingRecord, direction), H5T_NATIVE_INT8);
    for (const auto& r : read_series<CrossingRecord>(file, "/events/crossings", crossing_type))
      c.crossings.push_back({r.t, r.particle, r.direction});
    H5Tclose(crossing_type);

    struct Raw {
      double t;
      std::int64_t step;
      char kind[16];
      char message[240];
    };
    const hid_t log_type = H5Tcreate(H5T_COMPOUND, sizeof(Raw));
    const hid_t kind_type = fixed_string(16), message_type = fixed_string(240);
    H5Tinsert(log_type, "t", HOFFSET(Raw, t), H5T_NATIVE_DOUBLE);
    H5Tinsert(log_type, "step", HOFFSET(Raw, step), H5T_NATIVE_INT64);
    H5Tinsert(log_type, "kind", HOFFSET(Raw, kind), kind_type);
    H5Tinsert(log_type, "message", HOFFSET(Raw, message), message_type);
    for (const auto& r : read_series<Raw>(file, "/events/log", log_type))
      c.log.push_back({r.t, r.step, std::string(r.kind, strnlen(r.kind, 16)),
                       std::string(r.message, strnlen(r.message, 240))});
    H5Tclose(kind_type);
    H5Tclose(message_type);
    H5Tclose(log_type);
  } catch (const std::exception& e) {
    H5Fclose(file);
    throw std::runtime_error(path + ": " + e.what());
  }
  H5Fclose(file);
  return c;
}

void RunFile::save_checkpoint(CheckpointGroup& group) {
  flush();
  group.put("rows", rows_total_);
  group.put("crossings", crossings_total_);
  group.put("logs", logs_total_);
}

RunFile::Lengths RunFile::checkpointed_lengths(const CheckpointGroup& group) {
  Lengths keep{group.get_int("rows"), group.get_int("crossings"), group.get_int("logs")};
  if (keep.rows < 0 || keep.crossings < 0 || keep.logs < 0)
    throw std::runtime_error(group.name() + ": negative dataset lengths");
  return keep;
}

} // namespace perigran
