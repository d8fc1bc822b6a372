// Structure-aware damage to real HDF5 files, for fuzzing perigran's HDF5 readers (run.h5,
// ensemble.h5, sweep.h5, checkpoint.h5) without hunting bugs inside the HDF5 library: the input is
// not a file but a program of edits that the HDF5 API applies to a copy of a real file, so the
// library always reads a well-formed file whose *contents* are not what perigran expects.
//
// Program: byte 0 picks the file (run, ensemble, sweep, checkpoint); then 3-byte edits
// (operation, object, parameter) on the file's datasets and attributes, listed in path order:
//   0 delete it                         1 recreate it with another type (double, int64, text)
//   2 recreate it with another length   (0, 1, half, one more, double, 2^20, 2^36 unallocated)
//   3 recreate it with another shape    (n × 3, 3 × n, n × 1 × 2, a scalar)
//   4 poison one value                  (NaN, ±Inf, ±1e308, −1, 2^40, INT64_MIN/MAX, −0)
//   5 replace a group by a dataset of its name, or a dataset by an empty group
//   6, 7 leave it (so that most programs make few edits)
// The same header serves the libFuzzer harness (fuzz_h5.cpp) and the corpus replay in the
// ordinary build (tests/fuzz/corpus_test.cpp), so a kept input replays exactly.
#pragma once
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace perigran::fuzz {

enum class H5Kind { Run, Ensemble, Sweep, Checkpoint };
inline constexpr const char* kH5Templates[] = {"run.h5", "ensemble.h5", "sweep.h5",
                                               "checkpoint.h5"};

struct H5Object {
  std::string path;   // of the dataset, or of the object an attribute is attached to
  std::string name;   // attribute name (empty for a dataset or group)
  bool group = false; // a group (path names it)
};

namespace detail {

inline herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* out) {
  auto* list = static_cast<std::vector<H5Object>*>(out);
  const std::string path = std::string("/") + (std::strcmp(name, ".") == 0 ? "" : name);
  if (info->type == H5O_TYPE_DATASET) list->push_back({path, "", false});
  if (info->type == H5O_TYPE_GROUP && path != "/") list->push_back({path, "", true});
  return 0;
}

inline herr_t collect_attribute(hid_t, const char* name, const H5A_info_t*, void* out) {
  auto* pair = static_cast<std::pair<std::string, std::vector<H5Object>*>*>(out);
  pair->second->push_back({pair->first, name, false});
  return 0;
}

inline hid_t text_type(std::size_t size) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, size);
  return t;
}

// Recreates a dataset `path` with the given type class (0 double, 1 int64, 2 text), shape and a
// fill pattern; huge extents are chunked and left unallocated, so the file stays small.
inline void write_dataset(hid_t file, const std::string& path, int type_class,
                          const std::vector<hsize_t>& dims) {
  hsize_t total = 1;
  for (hsize_t d : dims)
    total *= d;
  const hid_t space = dims.empty() ? H5Screate(H5S_SCALAR)
                                   : H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t type = type_class == 0   ? H5Tcopy(H5T_NATIVE_DOUBLE)
                     : type_class == 1 ? H5Tcopy(H5T_NATIVE_INT64)
                                       : text_type(16);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  const bool huge = total > (1u << 22);
  if (huge && !dims.empty()) {
    std::vector<hsize_t> chunk(dims.size(), 1);
    chunk.back() = std::min<hsize_t>(dims.back(), 1024);
    H5Pset_chunk(dcpl, int(chunk.size()), chunk.data());
  }
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hid_t ds = H5Dcreate2(file, path.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
  if (ds >= 0 && !huge && total > 0) {
    std::vector<unsigned char> bytes(total * H5Tget_size(type));
    for (std::size_t i = 0; i < bytes.size(); ++i)
      bytes[i] = static_cast<unsigned char>(i * 37 + 11);
    if (type_class == 0)
      for (hsize_t i = 0; i < total; ++i) {
        const double v = 0.5 * double(i) - 1.0;
        std::memcpy(&bytes[i * 8], &v, 8);
      }
    H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
  }
  if (ds >= 0) H5Dclose(ds);
  H5Pclose(lcpl);
  H5Pclose(dcpl);
  H5Tclose(type);
  H5Sclose(space);
}

inline std::vector<hsize_t> dataset_dims(hid_t file, const std::string& path, int& type_class) {
  std::vector<hsize_t> dims;
  type_class = 0;
  const hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (ds < 0) return dims;
  const hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  dims.resize(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  const hid_t type = H5Dget_type(ds);
  type_class = H5Tget_class(type) == H5T_FLOAT ? 0 : H5Tget_class(type) == H5T_INTEGER ? 1 : 2;
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(ds);
  return dims;
}

inline void poison_dataset(hid_t file, const std::string& path, std::uint8_t p) {
  const hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (ds < 0) return;
  const hid_t space = H5Dget_space(ds);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  const hid_t type = H5Dget_type(ds);
  const H5T_class_t cls = H5Tget_class(type);
  if (n > 0 && n < (1 << 22) && (cls == H5T_FLOAT || cls == H5T_INTEGER)) {
    const hsize_t at = static_cast<hsize_t>(p) * 7919 % static_cast<hsize_t>(n);
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(rank), coord(rank);
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    hsize_t rest = at;
    for (int r = rank - 1; r >= 0; --r)
      coord[r] = rest % dims[r], rest /= dims[r];
    const hid_t point = H5Screate_simple(1, std::vector<hsize_t>{1}.data(), nullptr);
    if (rank > 0) H5Sselect_elements(space, H5S_SELECT_SET, 1, coord.data());
    static const double doubles[] = {std::nan(""), HUGE_VAL, -HUGE_VAL,       1e308,
                                     -1e308,       -1.0,     1099511627776.0, -0.0};
    static const std::int64_t ints[] = {-1,
                                        std::numeric_limits<std::int64_t>::min(),
                                        std::numeric_limits<std::int64_t>::max(),
                                        std::int64_t(1) << 40,
                                        0,
                                        -(std::int64_t(1) << 40),
                                        1 << 30,
                                        7};
    if (cls == H5T_FLOAT)
      H5Dwrite(ds, H5T_NATIVE_DOUBLE, point, rank > 0 ? space : H5S_ALL, H5P_DEFAULT,
               &doubles[p % 8]);
    else
      H5Dwrite(ds, H5T_NATIVE_INT64, point, rank > 0 ? space : H5S_ALL, H5P_DEFAULT, &ints[p % 8]);
    H5Sclose(point);
  }
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(ds);
}

inline void rewrite_attribute(hid_t file, const H5Object& o, int op, std::uint8_t p) {
  const hid_t owner = H5Oopen(file, o.path.c_str(), H5P_DEFAULT);
  if (owner < 0) return;
  if (op == 0 || op == 1 || op == 3 || op == 4 || op == 2) H5Adelete(owner, o.name.c_str());
  if (op != 0) {
    hid_t space = H5Screate(H5S_SCALAR);
    if (op == 3 || op == 2) { // an array where a scalar was
      const hsize_t n = op == 2 ? (p % 2 ? 0 : 1000) : 3;
      H5Sclose(space);
      space = H5Screate_simple(1, &n, nullptr);
    }
    const int cls = op == 1 ? p % 3 : (op == 4 ? 0 : 2);
    const hid_t type = cls == 0   ? H5Tcopy(H5T_NATIVE_DOUBLE)
                       : cls == 1 ? H5Tcopy(H5T_NATIVE_INT64)
                                  : text_type(p % 2 ? 1 : 4096);
    const hid_t attr = H5Acreate2(owner, o.name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    if (attr >= 0) {
      std::vector<unsigned char> bytes(std::max<std::size_t>(1, H5Tget_size(type)) * 1000, 0);
      static const double doubles[] = {std::nan(""), HUGE_VAL, -1e308, -1.0,
                                       1e15,         -0.0,     1e-300, 3.0};
      if (cls == 0)
        for (std::size_t i = 0; i + 8 <= bytes.size(); i += 8)
          std::memcpy(&bytes[i], &doubles[p % 8], 8);
      if (cls == 1)
        for (std::size_t i = 0; i + 8 <= bytes.size(); i += 8) {
          const std::int64_t v = p % 2 ? -1 : (std::int64_t(1) << 40);
          std::memcpy(&bytes[i], &v, 8);
        }
      if (cls == 2)
        for (std::size_t i = 0; i + 1 < bytes.size(); ++i)
          bytes[i] = static_cast<unsigned char>(p % 2 ? 0xff : 'x');
      H5Awrite(attr, type, bytes.data());
      H5Aclose(attr);
    }
    H5Tclose(type);
    H5Sclose(space);
  }
  H5Oclose(owner);
}

} // namespace detail

// Every dataset, group and attribute of an open file, in path order.
inline std::vector<H5Object> list_objects(hid_t file) {
  std::vector<H5Object> objects;
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, detail::collect, &objects,
            H5O_INFO_BASIC); // HDF5 1.10 (Debian 12)
  std::vector<H5Object> with_attributes;
  std::vector<std::string> owners{"/"};
  for (const auto& o : objects)
    owners.push_back(o.path);
  for (const auto& owner : owners) {
    const hid_t id = H5Oopen(file, owner.c_str(), H5P_DEFAULT);
    if (id < 0) continue;
    std::pair<std::string, std::vector<H5Object>*> context{owner, &with_attributes};
    H5Aiterate2(id, H5_INDEX_NAME, H5_ITER_INC, nullptr, detail::collect_attribute, &context);
    H5Oclose(id);
  }
  objects.insert(objects.end(), with_attributes.begin(), with_attributes.end());
  std::sort(objects.begin(), objects.end(), [](const H5Object& a, const H5Object& b) {
    return a.path != b.path ? a.path < b.path : a.name < b.name;
  });
  return objects;
}

// Copies the template the program names into `target` and applies the program's edits to it.
// Returns the kind of file made.
inline H5Kind apply_program(const std::filesystem::path& templates,
                            const std::filesystem::path& target, const std::uint8_t* data,
                            std::size_t size) {
  const auto kind = static_cast<H5Kind>(size ? data[0] % 4 : 0);
  std::filesystem::copy_file(templates / kH5Templates[static_cast<int>(kind)], target,
                             std::filesystem::copy_options::overwrite_existing);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(target.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) return kind;
  const std::vector<H5Object> objects = list_objects(file);
  for (std::size_t i = 1; i + 2 < size && !objects.empty() && i < 1 + 3 * 16; i += 3) {
    const int op = data[i] % 8;
    const H5Object& o = objects[data[i + 1] % objects.size()];
    const std::uint8_t p = data[i + 2];
    if (op >= 6) continue;
    if (!o.name.empty()) { // an attribute
      detail::rewrite_attribute(file, o, op == 5 ? 2 : op, p);
      continue;
    }
    if (H5Lexists(file, o.path.c_str(), H5P_DEFAULT) <= 0) continue; // removed by an earlier edit
    if (o.group) {
      if (op == 0 || op == 5) {
        H5Ldelete(file, o.path.c_str(), H5P_DEFAULT);
        if (op == 5) detail::write_dataset(file, o.path, p % 3, {hsize_t(p % 5)});
      }
      continue;
    }
    int type_class = 0;
    const std::vector<hsize_t> dims = detail::dataset_dims(file, o.path, type_class);
    const hsize_t n = dims.empty() ? 1 : dims[0];
    if (op == 4) {
      detail::poison_dataset(file, o.path, p);
      continue;
    }
    H5Ldelete(file, o.path.c_str(), H5P_DEFAULT);
    if (op == 0) continue;
    if (op == 5) {
      H5Gclose(H5Gcreate2(file, o.path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      continue;
    }
    std::vector<hsize_t> new_dims = dims;
    if (op == 1) type_class = (type_class + 1 + p % 2) % 3;
    if (op == 2) {
      const hsize_t lengths[] = {0, 1, n / 2, n + 1, 2 * n + 3, hsize_t(1) << 20, hsize_t(1) << 36};
      if (new_dims.empty()) new_dims = {1};
      new_dims[0] = lengths[p % 7];
    }
    if (op == 3) {
      const std::vector<hsize_t> shapes[] = {{n, 3}, {3, n}, {n, 1, 2}, {}};
      new_dims = shapes[p % 4];
    }
    detail::write_dataset(file, o.path, type_class, new_dims);
  }
  H5Fclose(file);
  return kind;
}

} // namespace perigran::fuzz
