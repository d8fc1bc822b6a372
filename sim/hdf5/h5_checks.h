// Checks every perigran reader of an HDF5 file makes before it allocates or reads: a dataset has
// the rank and type class the reader expects, and no more elements than its stored bytes could
// hold (deflate packs at most 1032 bytes into one); an attribute read as one value holds one.
// A damaged or foreign file then gives a std::runtime_error naming the dataset, never an
// allocation of what a corrupt extent claims (2^36 values in a 300 kB file) or a read past a
// buffer.
#pragma once
#include <hdf5.h>

#include <string>
#include <vector>

namespace perigran::h5check {

// The dataset's dimensions, checked: rank `rank`, type class `type_class` (H5T_NO_CLASS: any),
// and at most what its storage could hold at `element_size` bytes per element.
std::vector<hsize_t> extent(hid_t dataset, int rank, H5T_class_t type_class,
                            std::size_t element_size, const std::string& name);
// Throws unless `elements` values of `element_size` bytes fit in what the dataset's storage could
// hold (1100 × its stored bytes, the most deflate can pack, plus a little for tiny datasets).
void fits_storage(hid_t dataset, long double elements, std::size_t element_size,
                  const std::string& name);
// Throws unless the attribute holds exactly one value.
void single_value(hid_t attribute, const std::string& name);

} // namespace perigran::h5check
