// Small HDF5 helpers for the analysis files (ensemble.h5, sweep.h5): whole 1-D and 2-D datasets
// and scalar attributes. Object modification times are not recorded, so that the same numbers
// written in the same order give the same bytes (a sweep's sweep.h5 does not depend on when or
// how it ran).
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/hdf5/handle.h"

namespace perigran::analysis::h5 {

using perigran::h5::Handle; // sim/hdf5/handle.h

Handle create_file(const std::string& path);    // truncates; throws naming the path
Handle open_file_read(const std::string& path); // throws naming the path
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name); // throws if absent
bool exists(hid_t parent, const std::string& name);

void write(hid_t parent, const std::string& name, const std::vector<double>& values);
void write(hid_t parent, const std::string& name, const std::vector<std::int64_t>& values);
void write(hid_t parent, const std::string& name, const std::vector<std::string>& values);
// rows × columns, row-major; every row must have the same length.
void write(hid_t parent, const std::string& name, const std::vector<std::vector<double>>& rows);

std::vector<double> read_doubles(hid_t parent, const std::string& name);
std::vector<std::int64_t> read_int64s(hid_t parent, const std::string& name);
std::vector<std::string> read_strings(hid_t parent, const std::string& name);
std::vector<std::vector<double>> read_matrix(hid_t parent, const std::string& name);

void set_attribute(hid_t object, const std::string& name, double value);
void set_attribute(hid_t object, const std::string& name, std::int64_t value);
void set_attribute(hid_t object, const std::string& name, const std::string& value);
double double_attribute(hid_t object, const std::string& name);
std::int64_t int_attribute(hid_t object, const std::string& name);
std::string string_attribute(hid_t object, const std::string& name);
bool has_attribute(hid_t object, const std::string& name);

} // namespace perigran::analysis::h5
