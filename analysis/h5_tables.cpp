#include "analysis/h5_tables.h"

#include "sim/hdf5/file_diagnosis.h"
#include "sim/hdf5/h5_checks.h"

#include <stdexcept>

namespace perigran::analysis::h5 {

namespace {
std::runtime_error failure(const std::string& what) {
  return std::runtime_error("HDF5: " + what);
}

Handle no_times_dataset_properties() {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_obj_track_times(dcpl, false);
  return dcpl;
}

void write_raw(hid_t parent, const std::string& name, hid_t type, int rank, const hsize_t* dims,
               const void* data) {
  Handle space(H5Screate_simple(rank, dims, nullptr));
  Handle dcpl = no_times_dataset_properties();
  Handle ds(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  if (ds < 0) throw failure("cannot create dataset " + name);
  if (dims[0] > 0 && (rank == 1 || dims[1] > 0) &&
      H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw failure("cannot write dataset " + name);
}

// Opens a dataset of the rank and type class the reader expects, no larger than its storage.
Handle open_dataset(hid_t parent, const std::string& name, std::vector<hsize_t>& dims, int rank,
                    H5T_class_t type_class, std::size_t element_size) {
  if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) <= 0) throw failure("missing dataset " + name);
  Handle ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  if (ds < 0) throw failure(name + " is not a dataset");
  try {
    dims = h5check::extent(ds, rank, type_class, element_size, name);
  } catch (const std::runtime_error& e) {
    throw failure(e.what());
  }
  return ds;
}

Handle string_type(std::size_t size) {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t, std::max<std::size_t>(1, size));
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}

Handle open_attribute(hid_t object, const std::string& name) {
  if (H5Aexists(object, name.c_str()) <= 0) throw failure("missing attribute " + name);
  Handle a(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  if (a < 0) throw failure("missing attribute " + name);
  try {
    h5check::single_value(a, name);
  } catch (const std::runtime_error& e) {
    throw failure(e.what());
  }
  return a;
}
} // namespace

Handle create_file(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE));
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT));
  if (f < 0) throw std::runtime_error(path + ": cannot create the HDF5 file");
  return f;
}

Handle open_file_read(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (f < 0) throw std::runtime_error(path + ": " + why_hdf5_unreadable(path));
  return f;
}

Handle create_group(hid_t parent, const std::string& name) {
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE));
  H5Pset_obj_track_times(gcpl, false);
  Handle g(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT));
  if (g < 0) throw failure("cannot create group " + name);
  return g;
}

Handle open_group(hid_t parent, const std::string& name) {
  Handle g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT));
  if (g < 0) throw failure("missing group " + name);
  return g;
}

bool exists(hid_t parent, const std::string& name) {
  return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0;
}

void write(hid_t parent, const std::string& name, const std::vector<double>& values) {
  const hsize_t dims[1] = {values.size()};
  write_raw(parent, name, H5T_NATIVE_DOUBLE, 1, dims, values.data());
}

void write(hid_t parent, const std::string& name, const std::vector<std::int64_t>& values) {
  const hsize_t dims[1] = {values.size()};
  write_raw(parent, name, H5T_NATIVE_INT64, 1, dims, values.data());
}

void write(hid_t parent, const std::string& name, const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values)
    width = std::max(width, v.size() + 1);
  std::vector<char> buffer(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i].copy(buffer.data() + i * width, values[i].size());
  Handle type = string_type(width);
  const hsize_t dims[1] = {values.size()};
  write_raw(parent, name, type, 1, dims, buffer.data());
}

void write(hid_t parent, const std::string& name, const std::vector<std::vector<double>>& rows) {
  const hsize_t columns = rows.empty() ? 0 : rows.front().size();
  std::vector<double> flat;
  flat.reserve(rows.size() * columns);
  for (const auto& row : rows) {
    if (row.size() != columns) throw failure(name + ": rows of different lengths");
    flat.insert(flat.end(), row.begin(), row.end());
  }
  const hsize_t dims[2] = {rows.size(), columns};
  write_raw(parent, name, H5T_NATIVE_DOUBLE, 2, dims, flat.data());
}

std::vector<double> read_doubles(hid_t parent, const std::string& name) {
  std::vector<hsize_t> dims;
  Handle ds = open_dataset(parent, name, dims, 1, H5T_FLOAT, sizeof(double));
  std::vector<double> out(dims.empty() ? 0 : dims[0]);
  if (!out.empty() && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw failure("cannot read " + name);
  return out;
}

std::vector<std::int64_t> read_int64s(hid_t parent, const std::string& name) {
  std::vector<hsize_t> dims;
  Handle ds = open_dataset(parent, name, dims, 1, H5T_INTEGER, sizeof(std::int64_t));
  std::vector<std::int64_t> out(dims.empty() ? 0 : dims[0]);
  if (!out.empty() && H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw failure("cannot read " + name);
  return out;
}

std::vector<std::string> read_strings(hid_t parent, const std::string& name) {
  std::vector<hsize_t> dims;
  Handle ds = open_dataset(parent, name, dims, 1, H5T_STRING, 1);
  Handle file_type(H5Dget_type(ds));
  if (H5Tis_variable_str(file_type) > 0)
    throw failure(name + ": variable-length strings (perigran writes fixed ones)");
  const std::size_t width = H5Tget_size(file_type);
  if (width == 0 || width > 4096)
    throw failure(name + ": strings of " + std::to_string(width) + " bytes");
  const std::size_t n = dims.empty() ? 0 : dims[0];
  std::vector<char> buffer(n * width + 1, '\0');
  Handle type = string_type(width);
  if (n && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0)
    throw failure("cannot read " + name);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i)
    out.emplace_back(std::string(buffer.data() + i * width, width).c_str());
  return out;
}

std::vector<std::vector<double>> read_matrix(hid_t parent, const std::string& name) {
  std::vector<hsize_t> dims;
  Handle ds = open_dataset(parent, name, dims, 2, H5T_FLOAT, sizeof(double));
  std::vector<double> flat(dims[0] * dims[1]);
  if (!flat.empty() &&
      H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()) < 0)
    throw failure("cannot read " + name);
  std::vector<std::vector<double>> rows(dims[0]);
  for (hsize_t r = 0; r < dims[0]; ++r)
    rows[r].assign(flat.begin() + r * dims[1], flat.begin() + (r + 1) * dims[1]);
  return rows;
}

void set_attribute(hid_t object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle a(H5Acreate2(object, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT));
  if (a < 0 || H5Awrite(a, H5T_NATIVE_DOUBLE, &value) < 0)
    throw failure("cannot write attribute " + name);
}

void set_attribute(hid_t object, const std::string& name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle a(H5Acreate2(object, name.c_str(), H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT));
  if (a < 0 || H5Awrite(a, H5T_NATIVE_INT64, &value) < 0)
    throw failure("cannot write attribute " + name);
}

void set_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle type = string_type(value.size() + 1);
  Handle a(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (a < 0 || H5Awrite(a, type, value.c_str()) < 0)
    throw failure("cannot write attribute " + name);
}

double double_attribute(hid_t object, const std::string& name) {
  Handle a = open_attribute(object, name);
  double v = 0;
  if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0) throw failure("cannot read attribute " + name);
  return v;
}

std::int64_t int_attribute(hid_t object, const std::string& name) {
  Handle a = open_attribute(object, name);
  std::int64_t v = 0;
  if (H5Aread(a, H5T_NATIVE_INT64, &v) < 0) throw failure("cannot read attribute " + name);
  return v;
}

std::string string_attribute(hid_t object, const std::string& name) {
  Handle a = open_attribute(object, name);
  Handle file_type(H5Aget_type(a));
  if (H5Tget_class(file_type) != H5T_STRING || H5Tis_variable_str(file_type) > 0)
    throw failure("attribute " + name + " is not a fixed-length string");
  const std::size_t width = H5Tget_size(file_type);
  if (width > (std::size_t{1} << 24))
    throw failure("attribute " + name + ": a string of " + std::to_string(width) + " bytes");
  std::string buffer(width + 1, '\0');
  Handle type = string_type(width);
  if (H5Aread(a, type, buffer.data()) < 0) throw failure("cannot read attribute " + name);
  return buffer.c_str();
}

bool has_attribute(hid_t object, const std::string& name) {
  return H5Aexists(object, name.c_str()) > 0;
}

} // namespace perigran::analysis::h5
