// Why an HDF5 file perigran was asked to read cannot be opened, in words that point the right
// way: missing, a folder, not HDF5 at all, being written by a running process, or damaged.
#pragma once
#include <string>

namespace perigran {

// A phrase to follow "PATH: ", e.g. "no such file". Call it after H5Fopen has failed.
std::string why_hdf5_unreadable(const std::string& path);

} // namespace perigran
