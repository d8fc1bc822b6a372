#include "sim/hdf5/checkpoint_group.h"

#include <cstring>

#include "sim/hdf5/h5_checks.h"
#include <stdexcept>

namespace perigran {

namespace {

constexpr std::size_t kStringLength = 64; // names in put_strings (frame files)

hid_t fixed_string(std::size_t size) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, size);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}

void write_attribute(hid_t where, const char* name, hid_t type, const void* value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t status = attr < 0 ? -1 : H5Awrite(attr, type, value);
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  if (status < 0) throw std::runtime_error(std::string("cannot write attribute ") + name);
}

void write_dataset(hid_t where, const char* name, hid_t type, const void* data, std::size_t rows,
                   std::size_t cols) {
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols == 0 ? 1 : 2, dims, nullptr);
  const hid_t dcpl = untimed_creation(H5P_DATASET_CREATE);
  const hid_t ds = H5Dcreate2(where, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  const herr_t status =
      ds < 0 ? -1 : (rows == 0 ? 0 : H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data));
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(space);
  if (status < 0) throw std::runtime_error(std::string("cannot write dataset ") + name);
}

} // namespace

hid_t untimed_creation(hid_t property_class) {
  const hid_t plist = H5Pcreate(property_class);
  H5Pset_obj_track_times(plist, 0); // no creation times: the same run, the same bytes
  return plist;
}

CheckpointGroup CheckpointGroup::create(hid_t parent, const std::string& name) {
  const hid_t gcpl = untimed_creation(H5P_GROUP_CREATE);
  const hid_t id = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  if (id < 0) throw std::runtime_error("cannot create checkpoint group " + name);
  return CheckpointGroup(id, name);
}

bool CheckpointGroup::exists(hid_t parent, const std::string& name) {
  return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0;
}

CheckpointGroup CheckpointGroup::open(hid_t parent, const std::string& name) {
  if (!exists(parent, name)) throw std::runtime_error("missing group " + name);
  const hid_t id = H5Gopen2(parent, name.c_str(), H5P_DEFAULT);
  if (id < 0) throw std::runtime_error(name + " is not a group");
  return CheckpointGroup(id, name);
}

CheckpointGroup::CheckpointGroup(CheckpointGroup&& other) noexcept
    : id_(other.id_), name_(std::move(other.name_)) {
  other.id_ = -1;
}

CheckpointGroup::~CheckpointGroup() {
  if (id_ >= 0) H5Gclose(id_);
}

void CheckpointGroup::fail(const char* name, const std::string& what) const {
  throw std::runtime_error(name_ + "/" + name + ": " + what);
}

void CheckpointGroup::put(const char* name, double value) {
  write_attribute(id_, name, H5T_NATIVE_DOUBLE, &value);
}
void CheckpointGroup::put(const char* name, std::int64_t value) {
  write_attribute(id_, name, H5T_NATIVE_INT64, &value);
}
void CheckpointGroup::put(const char* name, const std::string& text) {
  const hid_t type = fixed_string(text.size() + 1);
  write_attribute(id_, name, type, text.c_str());
  H5Tclose(type);
}
void CheckpointGroup::put(const char* name, const double* data, std::size_t rows,
                          std::size_t cols) {
  write_dataset(id_, name, H5T_NATIVE_DOUBLE, data, rows, cols);
}
void CheckpointGroup::put(const char* name, const std::int64_t* data, std::size_t rows,
                          std::size_t cols) {
  write_dataset(id_, name, H5T_NATIVE_INT64, data, rows, cols);
}
void CheckpointGroup::put_strings(const char* name, const std::vector<std::string>& texts) {
  std::vector<char> packed(texts.size() * kStringLength, '\0');
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (texts[i].size() >= kStringLength)
      fail(name, "\"" + texts[i] + "\" is too long for a checkpoint");
    std::memcpy(&packed[i * kStringLength], texts[i].data(), texts[i].size());
  }
  const hid_t type = fixed_string(kStringLength);
  write_dataset(id_, name, type, packed.data(), texts.size(), 0);
  H5Tclose(type);
}

bool CheckpointGroup::has(const char* name) const {
  return H5Lexists(id_, name, H5P_DEFAULT) > 0 || H5Aexists(id_, name) > 0;
}

double CheckpointGroup::get_double(const char* name) const {
  double value = 0;
  const hid_t attr = H5Aexists(id_, name) > 0 ? H5Aopen(id_, name, H5P_DEFAULT) : -1;
  if (attr < 0) fail(name, "missing");
  const hid_t space = H5Aget_space(attr);
  const bool single = space >= 0 && H5Sget_simple_extent_npoints(space) == 1;
  if (space >= 0) H5Sclose(space);
  const herr_t status = single ? H5Aread(attr, H5T_NATIVE_DOUBLE, &value) : -1;
  H5Aclose(attr);
  if (status < 0) fail(name, "not a number");
  return value;
}

std::int64_t CheckpointGroup::get_int(const char* name) const {
  std::int64_t value = 0;
  const hid_t attr = H5Aexists(id_, name) > 0 ? H5Aopen(id_, name, H5P_DEFAULT) : -1;
  if (attr < 0) fail(name, "missing");
  const hid_t type = H5Aget_type(attr);
  const hid_t space = H5Aget_space(attr);
  const bool integer =
      H5Tget_class(type) == H5T_INTEGER && space >= 0 && H5Sget_simple_extent_npoints(space) == 1;
  if (space >= 0) H5Sclose(space);
  H5Tclose(type);
  const herr_t status = integer ? H5Aread(attr, H5T_NATIVE_INT64, &value) : -1;
  H5Aclose(attr);
  if (status < 0) fail(name, "not an integer");
  return value;
}

std::string CheckpointGroup::get_text(const char* name) const {
  const hid_t attr = H5Aexists(id_, name) > 0 ? H5Aopen(id_, name, H5P_DEFAULT) : -1;
  if (attr < 0) fail(name, "missing");
  const hid_t type = H5Aget_type(attr);
  const hid_t space = H5Aget_space(attr);
  const bool text = H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type) && space >= 0 &&
                    H5Sget_simple_extent_npoints(space) == 1;
  if (space >= 0) H5Sclose(space);
  const std::size_t size = text ? H5Tget_size(type) : 0;
  std::string buffer(size + 1, '\0');
  const herr_t status =
      text && size < (std::size_t{1} << 26) ? H5Aread(attr, type, buffer.data()) : -1;
  H5Tclose(type);
  H5Aclose(attr);
  if (status < 0) fail(name, "not a fixed-length text");
  return buffer.c_str();
}

std::int64_t CheckpointGroup::extent(const char* name) const {
  if (H5Lexists(id_, name, H5P_DEFAULT) <= 0) fail(name, "missing");
  const hid_t ds = H5Dopen2(id_, name, H5P_DEFAULT);
  if (ds < 0) fail(name, "not a dataset");
  const hid_t space = H5Dget_space(ds);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  H5Sclose(space);
  H5Dclose(ds);
  if (n < 0) fail(name, "has no extent");
  return n;
}

void CheckpointGroup::read_into(const char* name, hid_t type, void* data,
                                std::int64_t count) const {
  const hid_t ds = H5Dopen2(id_, name, H5P_DEFAULT);
  if (ds < 0) fail(name, "not a dataset");
  const hid_t stored = H5Dget_type(ds);
  const H5T_class_t stored_class = H5Tget_class(stored), wanted_class = H5Tget_class(type);
  H5Tclose(stored);
  const herr_t status =
      stored_class != wanted_class
          ? -1
          : (count == 0 ? 0 : H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data));
  H5Dclose(ds);
  if (status < 0) fail(name, "unreadable or of the wrong type");
}

namespace {
// The number of elements to read: the expected count, which the dataset must hold, or the
// dataset's own, which must fit in the file (a damaged extent must not become a huge allocation).
std::int64_t checked_count(const CheckpointGroup& g, const char* name, std::int64_t expected,
                           std::size_t width) {
  const std::int64_t n = g.extent(name);
  if (expected >= 0 && n != expected)
    throw std::runtime_error(g.name() + "/" + name + ": holds " + std::to_string(n) +
                             " values, expected " + std::to_string(expected));
  const hid_t ds = H5Dopen2(g.id(), name, H5P_DEFAULT);
  try {
    h5check::fits_storage(ds, static_cast<long double>(n), width, g.name() + "/" + name);
  } catch (...) {
    H5Dclose(ds);
    throw;
  }
  H5Dclose(ds);
  return n;
}
} // namespace

std::vector<double> CheckpointGroup::get_doubles(const char* name, std::int64_t count) const {
  std::vector<double> out(
      static_cast<std::size_t>(checked_count(*this, name, count, sizeof(double))));
  read_into(name, H5T_NATIVE_DOUBLE, out.data(), static_cast<std::int64_t>(out.size()));
  return out;
}

std::vector<std::int64_t> CheckpointGroup::get_ints(const char* name, std::int64_t count) const {
  std::vector<std::int64_t> out(
      static_cast<std::size_t>(checked_count(*this, name, count, sizeof(std::int64_t))));
  read_into(name, H5T_NATIVE_INT64, out.data(), static_cast<std::int64_t>(out.size()));
  return out;
}

std::vector<std::string> CheckpointGroup::get_strings(const char* name, std::int64_t count) const {
  const std::int64_t n = checked_count(*this, name, count, 1);
  const hid_t ds = H5Dopen2(id_, name, H5P_DEFAULT);
  if (ds < 0) fail(name, "not a dataset");
  const hid_t stored = H5Dget_type(ds);
  const bool ok = H5Tget_class(stored) == H5T_STRING && !H5Tis_variable_str(stored) &&
                  H5Tget_size(stored) == kStringLength;
  H5Tclose(stored);
  std::vector<char> packed(static_cast<std::size_t>(n) * kStringLength + 1, '\0');
  const hid_t type = fixed_string(kStringLength);
  const herr_t status =
      !ok ? -1 : (n == 0 ? 0 : H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()));
  H5Tclose(type);
  H5Dclose(ds);
  if (status < 0) fail(name, "not a list of names");
  std::vector<std::string> out;
  for (std::int64_t i = 0; i < n; ++i)
    out.emplace_back(&packed[i * kStringLength],
                     strnlen(&packed[i * kStringLength], kStringLength));
  return out;
}

} // namespace perigran
