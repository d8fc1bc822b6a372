#include "sim/io/run_file.h"

#include "sim/hdf5/h5_error.h"

#include <type_traits>

#include "sim/hdf5/h5_checks.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

#include "sim/hdf5/file_diagnosis.h"
#include "sim/version.h"

namespace perigran {

namespace {

constexpr hsize_t kChunkRows = RunFile::kRowsPerWrite;
constexpr unsigned kSwmrReadAttempts = 12;

using run_layout::CrossingRecord;
using run_layout::LogRecord;

// A failed HDF5 call, as an OutputError with the system's reason (h5_error.h).
void check(herr_t status, const std::string& what) {
  if (status < 0) throw OutputError("run.h5: " + h5::failure(what));
}

hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw OutputError("run.h5: " + h5::failure(what));
  return id;
}

h5::Handle create_series(hid_t group, const char* name, hid_t type, hsize_t chunk = kChunkRows) {
  const hsize_t dims[1] = {0}, max_dims[1] = {H5S_UNLIMITED}, chunk_dims[1] = {chunk};
  const h5::Handle space(H5Screate_simple(1, dims, max_dims));
  const h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl, 1, chunk_dims);
  H5Pset_obj_track_times(dcpl, 0); // no creation times: same run, same bytes
  // Rows are written whole, a chunk's worth at a time: filling new chunks first would only be
  // overwritten (HDF5 otherwise clears each chunk it allocates).
  H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER);
  return h5::Handle(checked(H5Dcreate2(group, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                            std::string("creating dataset ") + name));
}

// Appends `rows` rows after the first `already` of a dataset extendible in its first dimension:
// one value a row (columns = 0, a 1-D series) or `columns` values a row (a 2-D table).
void append_block(hid_t ds, hid_t mem_type, const void* data, hsize_t rows, hsize_t columns,
                  hsize_t already) {
  if (rows == 0) return;
  const int rank = columns == 0 ? 1 : 2;
  const hsize_t new_size[2] = {already + rows, columns}, start[2] = {already, 0},
                n[2] = {rows, columns};
  check(H5Dset_extent(ds, new_size), "extending a dataset");
  const h5::Handle file_space(H5Dget_space(ds));
  H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, n, nullptr);
  const h5::Handle mem_space(H5Screate_simple(rank, n, nullptr));
  check(H5Dwrite(ds, mem_type, mem_space, file_space, H5P_DEFAULT, data), "writing rows");
}

void append_rows(hid_t ds, hid_t mem_type, const void* data, hsize_t count, hsize_t already) {
  append_block(ds, mem_type, data, count, 0, already);
}

RunFile::TableChunks chunks_of(hid_t ds) {
  RunFile::TableChunks c;
  const h5::Handle dcpl(H5Dget_create_plist(ds));
  hsize_t dims[2] = {0, 0};
  if (dcpl.valid() && H5Pget_chunk(dcpl, 2, dims) > 0) { // a series (rank 1) or a table (rank 2)
    c.rows = dims[0];
    c.unfiltered = H5Pget_nfilters(dcpl) == 0;
  }
  return c;
}

// As append_block, for rows that are exactly one whole chunk at a chunk boundary of an unfiltered
// dataset (a table, or a series with columns = 0): that chunk goes straight to the file
// (H5Dwrite_chunk), without the selection machinery and without the chunk cache, which would
// copy each new chunk into memory it has just allocated (each new page a page fault). The dataset
// holds the same values either way (docs/speed-history.md has the measurements).
void append_table(hid_t ds, const RunFile::TableChunks& chunks, hid_t mem_type,
                  std::size_t value_size, const void* data, hsize_t rows, hsize_t columns,
                  hsize_t already) {
  if (!chunks.unfiltered || chunks.rows == 0 || rows != chunks.rows || already % chunks.rows != 0)
    return append_block(ds, mem_type, data, rows, columns, already);
  const hsize_t new_size[2] = {already + rows, columns}, offset[2] = {already, 0};
  check(H5Dset_extent(ds, new_size), "extending a dataset");
  check(H5Dwrite_chunk(ds, H5P_DEFAULT, 0, offset,
                       rows * std::max<hsize_t>(columns, 1) * value_size, data),
        "writing a chunk of rows");
}

// rows × columns, extendible in rows, chunked; shuffled and deflated if asked. The fields' counts
// (small integers) then shrink 16 to 1 and their mean velocities (noisy floats) less than 2 to 1,
// at a cost a run notices with a row every 10 steps (docs/speed-history.md), so
// output.compress_fields is off unless a scene asks.
h5::Handle create_table(hid_t group, const char* name, hid_t type, hsize_t columns, bool deflate) {
  const hsize_t dims[2] = {0, columns}, max_dims[2] = {H5S_UNLIMITED, columns};
  // Up to 512 rows a chunk, and at most 128 Ki values (512 kB of 4-byte values; 512 rows of the
  // paper's 200 bins): each chunk written costs an extent change of three datasets (SWMR), so
  // fewer, larger chunks keep that change a small part of a row's cost.
  const hsize_t chunk_rows = std::max<hsize_t>(1, std::min<hsize_t>(512, 131072 / columns));
  const hsize_t chunk_dims[2] = {chunk_rows, columns};
  const h5::Handle space(H5Screate_simple(2, dims, max_dims));
  const h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl, 2, chunk_dims);
  H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER); // as for the series
  if (deflate) {
    H5Pset_shuffle(dcpl); // bytes of equal rank together: they then deflate well, quickly
    H5Pset_deflate(dcpl, 1);
  }
  H5Pset_obj_track_times(dcpl, 0);
  return h5::Handle(checked(H5Dcreate2(group, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                            std::string("creating dataset ") + name));
}

// The newest file format, which SWMR needs (HDF5 ≥ 1.10 reads it; h5py does).
h5::Handle swmr_access() {
  h5::Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  return fapl;
}

// Groups without time stamps, so that the same run writes the same bytes.
h5::Handle create_group(hid_t parent, const char* name) {
  const h5::Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl, 0);
  return h5::Handle(checked(H5Gcreate2(parent, name, H5P_DEFAULT, gcpl, H5P_DEFAULT),
                            std::string("creating group ") + name));
}

h5::Handle fixed_string(std::size_t size) {
  h5::Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t, size);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}

// Numbers are stored as numbers, so that h5py gives floats and ints, not strings (unless text:
// a column's units, "1", is text).
void write_attribute(hid_t object, const std::string& name, const std::string& value,
                     bool text = false) {
  const h5::Handle space(H5Screate(H5S_SCALAR));
  char* end = nullptr;
  const long long as_int = std::strtoll(value.c_str(), &end, 10);
  const bool is_int = !text && !value.empty() && *end == '\0';
  const double as_double = std::strtod(value.c_str(), &end);
  const bool is_double = !text && !value.empty() && *end == '\0';
  if (is_int) {
    const std::int64_t v = as_int;
    const h5::Handle attr(
        H5Acreate2(object, name.c_str(), H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT));
    H5Awrite(attr, H5T_NATIVE_INT64, &v);
  } else if (is_double) {
    const h5::Handle attr(
        H5Acreate2(object, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT));
    H5Awrite(attr, H5T_NATIVE_DOUBLE, &as_double);
  } else {
    const h5::Handle type = fixed_string(std::max<std::size_t>(1, value.size() + 1));
    const h5::Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
    H5Awrite(attr, type, value.c_str());
  }
}

// The shortest text that reads back to the same double ("0.0548", not 0.054800000000000001).
std::string fmt(double v) {
  char buffer[64];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
}

} // namespace

// A constructor that throws half way leaves nothing open: an HDF5 handle left behind would be
// closed at exit by the library, on a file that may by then be damaged or replaced (it crashed
// inside H5F__close_cb in the fuzzer, HDF5 1.10.8).
RunFile::RunFile(const std::string& path, const Scene& scene,
                 std::span<const run_layout::SeriesTable* const> extra) {
  try {
    register_tables(extra);
    create(path, scene);
  } catch (...) {
    release();
    throw;
  }
}

RunFile::RunFile(const std::string& path, const Lengths& keep, const Scene& scene,
                 std::span<const run_layout::SeriesTable* const> extra) {
  try {
    register_tables(extra);
    reopen(path, keep, scene);
  } catch (...) {
    release();
    throw;
  }
}

void RunFile::register_tables(std::span<const run_layout::SeriesTable* const> extra) {
  series_.push_back(std::make_unique<Series>(run_layout::kTimeseries));
  for (const auto* table : extra)
    series_.push_back(std::make_unique<Series>(*table));
  timeseries_ = series_.front().get();
}

RunFile::Series& RunFile::series(const run_layout::SeriesTable& table) {
  for (auto& s : series_)
    if (&s->table() == &table) return *s;
  throw std::logic_error(std::string("run.h5: the table /") + table.group +
                         " was not registered when the file was opened");
}

std::vector<std::pair<h5::Handle*, std::string>> RunFile::datasets() {
  std::vector<std::pair<h5::Handle*, std::string>> all;
  all.reserve(16);
  auto add_series = [&](Series& s) {
    for (std::size_t k = 0; k < s.columns_.size(); ++k)
      all.emplace_back(&s.columns_[k], s.paths_[k]);
  };
  add_series(*timeseries_);
  all.emplace_back(&crossings_ds_, run_layout::kCrossings);
  all.emplace_back(&log_ds_, run_layout::kLog);
  all.emplace_back(&fields_t_, run_layout::kFieldsT);
  all.emplace_back(&fields_count_, run_layout::kFieldsCount);
  all.emplace_back(&fields_vz_, run_layout::kFieldsMeanVz);
  for (std::size_t k = 1; k < series_.size(); ++k)
    add_series(*series_[k]);
  return all;
}

void RunFile::release() {
  if (failed_) {
    // A file a write failed on is left to the kernel: HDF5 1.10.8 can crash closing it (it
    // flushes again), and nothing more can reach the disk. Its mark is the guardian's to clear.
    for (auto [ds, name] : datasets())
      ds->release();
    crossing_type_.release(), log_type_.release(), file_.release();
    return;
  }
  for (auto [ds, name] : datasets())
    ds->reset();
  crossing_type_.reset(), log_type_.reset(), file_.reset();
}

void RunFile::Series::create(hid_t file) {
  const h5::Handle group = create_group(file, table_.group);
  for (const auto& column : table_.columns) {
    const hid_t type =
        column.type == run_layout::ColumnType::f64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    columns_.push_back(create_series(group, column.name, type));
    paths_.push_back(run_layout::column_path(table_, paths_.size()));
    if (table_.units_attributes) write_attribute(columns_.back(), "units", column.units, true);
  }
  chunks_ = chunks_of(columns_.front());
}

void RunFile::create(const std::string& path, const Scene& scene) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported by exceptions
  const h5::Handle fapl = swmr_access();
  // The newest format gives the root group a header with time stamps unless told not to.
  const h5::Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_obj_track_times(fcpl, 0);
  file_ = h5::Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl));
  // The reason before the next HDF5 call clears the error stack (errno if the stack has none).
  const int why = errno;
  std::string failed = !file_.valid() ? h5::failure("creating the HDF5 file") : "";
  if (failed == "creating the HDF5 file failed")
    failed += " (" + std::string(std::strerror(why)) + ")";
  if (!file_.valid()) throw OutputError(path + ": " + failed);

  {
    const h5::Handle scene_group = create_group(file_, run_layout::kScene);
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
  }

  timeseries_->create(file_);
  make_types();
  {
    const h5::Handle events = create_group(file_, run_layout::kEvents);
    // On disk the compound is packed (17 bytes a row): the struct's padding never reaches the
    // file, so the same run writes the same bytes.
    const h5::Handle packed(H5Tcopy(crossing_type_));
    H5Tpack(packed);
    crossings_ds_ = create_series(events, "crossings", packed, 1024);
    log_ds_ = create_series(events, "log", log_type_, 64);
  }
  if (scene.output.fields_every > 0) create_fields(scene);
  for (std::size_t k = 1; k < series_.size(); ++k)
    series_[k]->create(file_);
  start_swmr(path);
}

void RunFile::create_fields(const Scene& scene) {
  field_bins_ = scene.output.field_bins;
  const h5::Handle fields = create_group(file_, run_layout::kFields);
  fields_t_ = create_series(fields, "t", H5T_NATIVE_DOUBLE);
  const bool deflate = scene.output.compress_fields;
  fields_count_ = create_table(fields, "count", H5T_NATIVE_INT32, field_bins_, deflate);
  // Single precision: a kymograph's colours need no more, and it halves the bytes.
  fields_vz_ = create_table(fields, "mean_vz", H5T_NATIVE_FLOAT, field_bins_, deflate);
  set_field_chunks();
  std::vector<double> edges(static_cast<std::size_t>(field_bins_) + 1);
  for (std::size_t k = 0; k < edges.size(); ++k)
    edges[k] = scene.tube.length * static_cast<double>(k) / static_cast<double>(field_bins_);
  const hsize_t n[1] = {edges.size()};
  const h5::Handle space(H5Screate_simple(1, n, nullptr));
  const h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl, 0);
  const h5::Handle ds(
      H5Dcreate2(fields, "z_edges", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  check(!ds.valid() ? -1
                    : H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, edges.data()),
        std::string("writing ") + run_layout::kFieldsZEdges);
}

// Everything the file will hold is created by now (SWMR allows no new objects after this).
void RunFile::start_swmr(const std::string& path) {
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing " + path);
  check(H5Fstart_swmr_write(file_), "starting SWMR writing of " + path);
}

void RunFile::append(const TubeFields& row) {
  if (!fields_count_.valid()) return;
  field_t_.push_back(row.t);
  field_count_.insert(field_count_.end(), row.count.begin(), row.count.end());
  const std::size_t at = field_vz_.size(), bins = row.mean_vz.size();
  field_vz_.resize(at + bins);
  float* out = field_vz_.data() + at;
  const double* in = row.mean_vz.data();
#pragma omp simd
  for (std::size_t k = 0; k < bins; ++k)
    out[k] = static_cast<float>(in[k]);
  // A chunk's worth of rows goes out at once: each chunk is compressed once, whole, and the
  // buffer stays small (a flush interval of rows would be megabytes). The buffer is written when
  // it completes a chunk, so that after a flush's partial chunk the writes fall on chunk
  // boundaries again.
  const hsize_t chunk_rows = std::max<hsize_t>(1, count_chunks_.rows);
  if ((static_cast<hsize_t>(fields_total_) + field_t_.size()) % chunk_rows == 0) write_fields();
}

void RunFile::set_field_chunks() {
  count_chunks_ = chunks_of(fields_count_);
  vz_chunks_ = chunks_of(fields_vz_);
}

void RunFile::write_fields() {
  if (field_t_.empty()) return;
  const hsize_t rows = field_t_.size(), bins = static_cast<hsize_t>(field_bins_);
  append_table(fields_count_, count_chunks_, H5T_NATIVE_INT32, sizeof(std::int32_t),
               field_count_.data(), rows, bins, fields_total_);
  append_table(fields_vz_, vz_chunks_, H5T_NATIVE_FLOAT, sizeof(float), field_vz_.data(), rows,
               bins, fields_total_);
  append_rows(fields_t_, H5T_NATIVE_DOUBLE, field_t_.data(), rows, fields_total_);
  fields_total_ += static_cast<std::int64_t>(rows);
  field_t_.clear();
  field_count_.clear();
  field_vz_.clear();
}

void RunFile::make_types() {
  crossing_type_ = run_layout::crossing_type();
  log_type_ = run_layout::log_type();
}

namespace {

// Opens a 1-D dataset of a file being continued and cuts it back to the checkpoint's length
// first, then checks what is left: rows past the checkpoint may never have reached the disk (a
// full disk, a kill), and are written again.
h5::Handle open_cut_back(hid_t file, const std::string& path, const std::string& name,
                         std::int64_t length) {
  h5::Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  if (!ds.valid()) throw std::runtime_error(path + ": missing dataset " + name);
  hsize_t n = 0;
  {
    const h5::Handle space(H5Dget_space(ds));
    const bool one_dimension = space.valid() && H5Sget_simple_extent_ndims(space) == 1 &&
                               H5Sget_simple_extent_dims(space, &n, nullptr) == 1;
    if (!one_dimension) throw std::runtime_error(path + ": " + name + " is not a list of rows");
  }
  if (static_cast<std::int64_t>(n) < length)
    throw std::runtime_error(path + ": " + name + " holds " + std::to_string(n) +
                             " rows, fewer than the checkpoint's " + std::to_string(length));
  const hsize_t cut[1] = {static_cast<hsize_t>(length)};
  check(H5Dset_extent(ds, cut), "cutting back " + name);
  h5check::extent(ds, 1, H5T_NO_CLASS, 1, path + ": " + name);
  return ds;
}

// The same for a rows × bins table of /fields.
h5::Handle open_cut_back_table(hid_t file, const std::string& path, const char* name,
                               std::int64_t length, std::int64_t bins) {
  h5::Handle ds(H5Dopen2(file, name, H5P_DEFAULT));
  if (!ds.valid()) throw std::runtime_error(path + ": missing dataset " + name);
  std::vector<hsize_t> dims(2, 0);
  {
    const h5::Handle space(H5Dget_space(ds));
    const bool two_dimensions = space.valid() && H5Sget_simple_extent_ndims(space) == 2 &&
                                H5Sget_simple_extent_dims(space, dims.data(), nullptr) == 2;
    if (!two_dimensions) throw std::runtime_error(path + ": " + name + " is not a table");
  }
  if (dims[1] != static_cast<hsize_t>(bins) || dims[0] < static_cast<hsize_t>(length))
    throw std::runtime_error(path + ": " + name + " is not " + std::to_string(length) +
                             "+ rows of " + std::to_string(bins) + " bins");
  const hsize_t cut[2] = {static_cast<hsize_t>(length), dims[1]};
  if (H5Dset_extent(ds, cut) < 0)
    throw OutputError(path + ": " + h5::failure(std::string("cutting back ") + name));
  h5check::extent(ds, 2, H5T_NO_CLASS, 1, path + ": " + name);
  return ds;
}

} // namespace

void RunFile::Series::open(hid_t file, const std::string& path, std::int64_t keep) {
  for (std::size_t k = 0; k < table_.columns.size(); ++k) {
    paths_.push_back(run_layout::column_path(table_, k));
    columns_.push_back(open_cut_back(file, path, paths_.back(), keep));
  }
  chunks_ = chunks_of(columns_.front()); // the same for every column
  total_ = keep;
}

void RunFile::reopen(const std::string& path, const Lengths& keep, const Scene& scene) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  {
    const h5::Handle fapl = swmr_access();
    file_ = h5::Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl));
  }
  if (!file_.valid())
    throw std::runtime_error(path + ": cannot open the run file to continue it (" +
                             why_hdf5_unreadable(path) + ")");
  timeseries_->open(file_, path, keep.of(run_layout::kTimeseries.checkpoint_key));
  crossings_ds_ = open_cut_back(file_, path, run_layout::kCrossings, keep.crossings);
  log_ds_ = open_cut_back(file_, path, run_layout::kLog, keep.logs);
  crossings_total_ = keep.crossings;
  logs_total_ = keep.logs;
  make_types();
  if (scene.output.fields_every > 0) {
    if (H5Lexists(file_, run_layout::kFields, H5P_DEFAULT) > 0) {
      field_bins_ = scene.output.field_bins;
      fields_t_ = open_cut_back(file_, path, run_layout::kFieldsT, keep.fields);
      fields_count_ =
          open_cut_back_table(file_, path, run_layout::kFieldsCount, keep.fields, field_bins_);
      fields_vz_ =
          open_cut_back_table(file_, path, run_layout::kFieldsMeanVz, keep.fields, field_bins_);
      set_field_chunks();
      fields_total_ = keep.fields;
    } else {
      create_fields(scene); // a run begun before /fields existed: its fields start here
    }
  }
  for (std::size_t k = 1; k < series_.size(); ++k) {
    Series& s = *series_[k];
    if (H5Lexists(file_, s.table().group, H5P_DEFAULT) > 0)
      s.open(file_, path, keep.of(s.table().checkpoint_key));
    else
      s.create(file_); // a run begun without this table: its rows start here
  }
  // A file begun by a perigran before SWMR has the older format, in which SWMR cannot start: it
  // is continued as before, and the session says that readers cannot follow it.
  // H5Fstart_swmr_write re-reads the metadata of every open object, and on a damaged file that
  // re-read crashed inside HDF5 1.10.8 (H5FO_opened, found by the h5 fuzzer): the datasets are
  // closed first, checked and cut back as they are, and opened again by name after.
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing " + path);
  std::vector<std::pair<h5::Handle*, std::string>> closed; // this run's datasets
  for (auto [ds, name] : datasets())
    if (ds->valid()) ds->reset(), closed.emplace_back(ds, name);
  swmr_ = H5Fstart_swmr_write(file_) >= 0;
  for (auto [ds, name] : closed)
    *ds = h5::Handle(
        checked(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), path + ": reopening " + name));
}

RunFile::~RunFile() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() was the caller's chance to hear about it.
  }
}

void RunFile::log(double t, std::int64_t step, run_layout::LogKind kind,
                  const std::string& message) {
  LogRecord r{};
  r.t = t;
  r.step = step;
  const std::string_view name = run_layout::name(kind);
  std::memcpy(r.kind, name.data(), std::min(name.size(), sizeof r.kind - 1));
  std::strncpy(r.message, message.c_str(), sizeof r.message - 1);
  logs_.push_back(r);
}

void RunFile::Series::append(std::span<const Value> row) {
  buffer_.insert(buffer_.end(), row.begin(), row.end());
  const std::size_t rows = buffer_.size() / columns_.size();
  if ((static_cast<hsize_t>(total_) + rows) % std::max<hsize_t>(1, chunks_.rows) == 0) write();
}

// The buffered rows, column by column. A chunk's worth goes out at once, so the buffer never
// grows past it (a flush interval of rows would be megabytes, built anew each interval).
void RunFile::Series::write() {
  const std::size_t width = columns_.size();
  const hsize_t n = width == 0 ? 0 : buffer_.size() / width;
  if (n == 0) return;
  column_.resize(n, Value(0.0));
  for (std::size_t k = 0; k < width; ++k) {
    for (hsize_t i = 0; i < n; ++i)
      column_[i] = buffer_[i * width + k];
    const bool f64 = table_.columns[k].type == run_layout::ColumnType::f64;
    static_assert(sizeof(Value) == 8);
    append_table(columns_[k], chunks_, f64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, sizeof(Value),
                 column_.data(), n, 0, total_);
  }
  total_ += n;
  buffer_.clear();
}

void RunFile::flush() {
  if (!file_.valid()) return;
  try {
    write_all();
  } catch (...) {
    failed_ = true;
    throw;
  }
}

void RunFile::write_all() {
  timeseries_->write();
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
  write_fields();
  for (std::size_t k = 1; k < series_.size(); ++k)
    series_[k]->write();
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing run.h5");
}

void RunFile::sync() {
  void* handle = nullptr;
  check(H5Fget_vfd_handle(file_, H5P_DEFAULT, &handle), "getting run.h5's file descriptor");
  if (handle == nullptr || ::fsync(*static_cast<int*>(handle)) != 0)
    throw OutputError("run.h5: syncing it to disk failed (" + std::string(std::strerror(errno)) +
                      ")");
}

void RunFile::close() {
  if (!file_.valid()) return;
  try {
    flush();
  } catch (...) {
    release();
    throw;
  }
  // The file last: closing it writes the superblock that marks it closed, and that write can fail
  // too (then the file is marked open, and the run's guardian clears the mark).
  const hid_t file = file_.release();
  release();
  if (H5Fclose(file) < 0) {
    failed_ = true;
    throw OutputError("run.h5: " + h5::failure("closing it"));
  }
}

// ---------------------------------------------------------------------------------------------
namespace {

template <class T> std::vector<T> read_series(hid_t file, const std::string& path, hid_t mem_type) {
  std::vector<T> out;
  const h5::Handle ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  if (!ds.valid()) throw std::runtime_error("missing dataset " + path);
  constexpr H5T_class_t kClass = std::is_same_v<T, double>         ? H5T_FLOAT
                                 : std::is_same_v<T, std::int64_t> ? H5T_INTEGER
                                                                   : H5T_COMPOUND;
  out.resize(h5check::extent(ds, 1, kClass, sizeof(T), path)[0]);
  if (!out.empty() && H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw std::runtime_error("cannot read " + path);
  return out;
}

herr_t collect_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  auto* out = static_cast<std::vector<std::pair<std::string, std::string>>*>(data);
  const h5::Handle attr(H5Aopen(object, name, H5P_DEFAULT));
  const h5::Handle type(H5Aget_type(attr));
  std::string value;
  // One value per attribute, as perigran writes them: an array (a damaged or foreign file) is
  // shown as such, never read into a single number's room.
  hssize_t values = -1;
  {
    const h5::Handle space(H5Aget_space(attr));
    if (space.valid()) values = H5Sget_simple_extent_npoints(space);
  }
  if (values != 1) {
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
  out->emplace_back(name, value);
  return 0;
}

// A series table's columns as doubles (i64 columns converted), cut to the rows every column holds:
// a writer killed between the columns of one flush (SIGKILL, a lost node) can leave them at
// different lengths.
std::vector<std::vector<double>> read_columns(hid_t file, const run_layout::SeriesTable& table) {
  std::vector<std::vector<double>> columns;
  std::size_t rows = SIZE_MAX;
  for (std::size_t k = 0; k < table.columns.size(); ++k) {
    const std::string path = run_layout::column_path(table, k);
    if (table.columns[k].type == run_layout::ColumnType::f64) {
      columns.push_back(read_series<double>(file, path, H5T_NATIVE_DOUBLE));
    } else {
      const auto values = read_series<std::int64_t>(file, path, H5T_NATIVE_INT64);
      columns.emplace_back(values.begin(), values.end());
    }
    rows = std::min(rows, columns.back().size());
  }
  for (auto& c : columns)
    c.resize(rows);
  return columns;
}

} // namespace

std::string RunFileContents::attribute(const std::string& name) const {
  for (const auto& [k, v] : scene)
    if (k == name) return v;
  return "";
}

hid_t open_run_file_for_reading(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // A SWMR reader retries a piece of metadata whose checksum fails (the writer may be rewriting
  // it): a few times, not HDF5's 100 with a growing wait, which on a file that a fault left
  // damaged (a write that failed half way through a flush) waits for many minutes.
  hid_t file = -1;
  {
    const h5::Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
    H5Pset_metadata_read_attempts(fapl, kSwmrReadAttempts);
    file = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  }
  return file >= 0 ? file : H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
}

namespace {
// The file at path opened for reading, or a throw naming why it cannot be.
h5::Handle open_for_reading(const std::string& path) {
  h5::Handle file(open_run_file_for_reading(path));
  if (!file.valid()) throw std::runtime_error(path + ": " + why_hdf5_unreadable(path));
  return file;
}
} // namespace

RunFields read_run_fields(const std::string& path, double t_from, double t_to) {
  const h5::Handle file = open_for_reading(path);
  RunFields f;
  try {
    if (H5Lexists(file, run_layout::kFields, H5P_DEFAULT) <= 0)
      throw std::runtime_error("no /fields (the run had output.fields_every = 0, or was made by a "
                               "perigran from before /fields)");
    f.z_edges = read_series<double>(file, run_layout::kFieldsZEdges, H5T_NATIVE_DOUBLE);
    const std::vector<double> t =
        read_series<double>(file, run_layout::kFieldsT, H5T_NATIVE_DOUBLE);
    if (f.z_edges.size() < 2)
      throw std::runtime_error(std::string(run_layout::kFieldsZEdges) + ": fewer than 2 edges");
    f.bins = static_cast<std::int64_t>(f.z_edges.size()) - 1;
    // Rows in [first, last): t ascends (a run's clock), so the window is one slab.
    hsize_t first = 0, last = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= t_from && t[i] <= t_to) {
        if (last == 0) first = i;
        last = i + 1;
      }
    f.t.assign(t.begin() + static_cast<std::ptrdiff_t>(first),
               t.begin() + static_cast<std::ptrdiff_t>(last));
    const hsize_t rows = last - first, bins = static_cast<hsize_t>(f.bins);
    auto read_table = [&](const char* name, hid_t mem_type, H5T_class_t cls, std::size_t size,
                          void* out) {
      const h5::Handle ds(H5Dopen2(file, name, H5P_DEFAULT));
      if (!ds.valid()) throw std::runtime_error(std::string("missing dataset ") + name);
      const auto dims = h5check::extent(ds, 2, cls, size, name);
      // A writer appends count and mean_vz before t: a row in t is in both tables.
      if (dims[1] != bins || dims[0] < t.size())
        throw std::runtime_error(
            std::string(name) + ": " + std::to_string(dims[0]) + " × " + std::to_string(dims[1]) +
            ", expected at least " + std::to_string(t.size()) + " × " + std::to_string(bins) +
            " (rows of " + run_layout::kFieldsT + " × bins of " + run_layout::kFieldsZEdges + ")");
      if (rows == 0) return;
      const hsize_t start[2] = {first, 0}, n[2] = {rows, bins};
      const h5::Handle file_space(H5Dget_space(ds));
      H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, n, nullptr);
      const h5::Handle mem_space(H5Screate_simple(2, n, nullptr));
      if (H5Dread(ds, mem_type, mem_space, file_space, H5P_DEFAULT, out) < 0)
        throw std::runtime_error(std::string("cannot read ") + name);
    };
    f.count.resize(rows * bins);
    f.mean_vz.resize(rows * bins);
    read_table(run_layout::kFieldsCount, H5T_NATIVE_INT32, H5T_INTEGER, 4, f.count.data());
    read_table(run_layout::kFieldsMeanVz, H5T_NATIVE_DOUBLE, H5T_FLOAT, 4, f.mean_vz.data());
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return f;
}

RunFileContents read_run_file(const std::string& path) {
  const h5::Handle file = open_for_reading(path);
  RunFileContents c;
  try {
    {
      const h5::Handle scene(H5Gopen2(file, run_layout::kScene, H5P_DEFAULT));
      if (!scene.valid()) throw std::runtime_error("missing group /scene");
      hsize_t index = 0;
      H5Aiterate2(scene, H5_INDEX_CRT_ORDER, H5_ITER_INC, &index, collect_attribute, &c.scene);
      if (c.scene.empty())
        H5Aiterate2(scene, H5_INDEX_NAME, H5_ITER_INC, &index, collect_attribute, &c.scene);
    }
    using namespace run_layout;
    // Each column in its own type: integers never pass through a double (a damaged file's
    // 2^63 would not fit back, and steps beyond 2^53 would lose their last bits).
    auto f64 = [&](TimeseriesColumn k) {
      return read_series<double>(file, column_path(kTimeseries, k), H5T_NATIVE_DOUBLE);
    };
    auto i64 = [&](TimeseriesColumn k) {
      return read_series<std::int64_t>(file, column_path(kTimeseries, k), H5T_NATIVE_INT64);
    };
    c.t = f64(kT), c.step = i64(kStep), c.J = f64(kJ), c.J_over_Jtilde = f64(kJOverJtilde);
    c.kinetic_energy = f64(kKineticEnergy), c.max_overlap = f64(kMaxOverlap);
    c.contacts = i64(kContacts);
    // A writer killed during a flush (SIGKILL, a lost node) can leave the columns of one row at
    // different lengths: the rows are those that every column holds.
    const std::size_t rows =
        std::min({c.t.size(), c.step.size(), c.J.size(), c.J_over_Jtilde.size(),
                  c.kinetic_energy.size(), c.max_overlap.size(), c.contacts.size()});
    c.t.resize(rows), c.step.resize(rows), c.J.resize(rows), c.J_over_Jtilde.resize(rows);
    c.kinetic_energy.resize(rows), c.max_overlap.resize(rows), c.contacts.resize(rows);

    for (const auto& r : read_series<CrossingRecord>(file, kCrossings, crossing_type()))
      c.crossings.push_back({r.t, r.particle, r.direction});
    for (const auto& r : read_series<LogRecord>(file, kLog, log_type()))
      c.log.push_back({r.t, r.step, std::string(r.kind, strnlen(r.kind, sizeof r.kind)),
                       std::string(r.message, strnlen(r.message, sizeof r.message))});
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return c;
}

std::optional<std::vector<std::vector<double>>>
read_series_table(const std::string& path, const run_layout::SeriesTable& table) {
  const h5::Handle file = open_for_reading(path);
  if (H5Lexists(file, table.group, H5P_DEFAULT) <= 0) return std::nullopt;
  try {
    return read_columns(file, table);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::int64_t RunFile::Lengths::of(const std::string& key) const {
  for (const auto& [k, n] : series)
    if (k == key) return n;
  return 0;
}

RunFile::Lengths RunFile::lengths() const {
  Lengths l{crossings_total_, logs_total_, fields_total_, {}};
  for (const auto& s : series_)
    l.series.emplace_back(s->table().checkpoint_key, s->rows());
  return l;
}

void RunFile::save_checkpoint(CheckpointGroup& group) {
  flush();
  sync(); // every row the checkpoint counts is on disk before the checkpoint is
  group.put(timeseries_->table().checkpoint_key, timeseries_->rows());
  group.put("crossings", crossings_total_);
  group.put("logs", logs_total_);
  group.put("fields", fields_total_);
  for (std::size_t k = 1; k < series_.size(); ++k)
    group.put(series_[k]->table().checkpoint_key, series_[k]->rows());
}

RunFile::Lengths
RunFile::checkpointed_lengths(const CheckpointGroup& group,
                              std::span<const run_layout::SeriesTable* const> extra) {
  Lengths keep{group.get_int("crossings"),
               group.get_int("logs"),
               group.has("fields") ? group.get_int("fields") : 0,
               {}};
  keep.series.emplace_back(run_layout::kTimeseries.checkpoint_key,
                           group.get_int(run_layout::kTimeseries.checkpoint_key));
  for (const auto* table : extra) // a checkpoint from before the table: it starts at the resume
    keep.series.emplace_back(table->checkpoint_key, group.has(table->checkpoint_key)
                                                        ? group.get_int(table->checkpoint_key)
                                                        : 0);
  bool negative = keep.crossings < 0 || keep.logs < 0 || keep.fields < 0;
  for (const auto& [key, n] : keep.series)
    negative = negative || n < 0;
  if (negative) throw std::runtime_error(group.name() + ": negative dataset lengths");
  return keep;
}

} // namespace perigran
