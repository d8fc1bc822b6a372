#include "sim/hdf5/h5_checks.h"

#include <stdexcept>

namespace perigran::h5check {

std::vector<hsize_t> extent(hid_t dataset, int rank, H5T_class_t type_class,
                            std::size_t element_size, const std::string& name) {
  const hid_t space = H5Dget_space(dataset);
  if (space < 0) throw std::runtime_error(name + ": no dataspace");
  const int stored_rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(stored_rank > 0 ? stored_rank : 0);
  if (stored_rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  if (stored_rank != rank)
    throw std::runtime_error(name + ": a dataset of rank " + std::to_string(stored_rank) +
                             ", expected " + std::to_string(rank));
  if (type_class != H5T_NO_CLASS) {
    const hid_t type = H5Dget_type(dataset);
    const H5T_class_t stored = type < 0 ? H5T_NO_CLASS : H5Tget_class(type);
    if (type >= 0) H5Tclose(type);
    if (stored != type_class)
      throw std::runtime_error(name +
                               ": its values are of another type than perigran writes there");
  }
  long double elements = 1;
  for (hsize_t d : dims)
    elements *= static_cast<long double>(d);
  fits_storage(dataset, elements, element_size, name);
  return dims;
}

void fits_storage(hid_t dataset, long double elements, std::size_t element_size,
                  const std::string& name) {
  const long double stored_bytes = static_cast<long double>(H5Dget_storage_size(dataset));
  if (elements * element_size > 1100.0L * stored_bytes + 4096)
    throw std::runtime_error(name + ": claims " + std::to_string(static_cast<double>(elements)) +
                             " values, more than its " +
                             std::to_string(static_cast<long long>(stored_bytes)) +
                             " stored bytes could hold");
}

void single_value(hid_t attribute, const std::string& name) {
  const hid_t space = H5Aget_space(attribute);
  const hssize_t values = space < 0 ? -1 : H5Sget_simple_extent_npoints(space);
  if (space >= 0) H5Sclose(space);
  if (values != 1)
    throw std::runtime_error("attribute " + name + ": " + std::to_string(values) +
                             " values, expected one");
}

} // namespace perigran::h5check
