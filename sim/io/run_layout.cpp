#include "sim/io/run_layout.h"

#include <cstddef>

namespace perigran::run_layout {

static_assert(std::size(kLogKindNames) == static_cast<std::size_t>(LogKind::end) + 1,
              "a name for every LogKind");

std::optional<LogKind> log_kind(std::string_view text) {
  for (std::size_t k = 0; k < std::size(kLogKindNames); ++k)
    if (kLogKindNames[k] == text) return static_cast<LogKind>(k);
  return std::nullopt;
}

std::string column_path(const SeriesTable& table, std::size_t column) {
  return "/" + std::string(table.group) + "/" + table.columns[column].name;
}

namespace {
h5::Handle fixed_string(std::size_t size) {
  h5::Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t, size);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}
} // namespace

h5::Handle crossing_type() {
  h5::Handle type(H5Tcreate(H5T_COMPOUND, sizeof(CrossingRecord)));
  H5Tinsert(type, "t", HOFFSET(CrossingRecord, t), H5T_NATIVE_DOUBLE);
  H5Tinsert(type, "particle", HOFFSET(CrossingRecord, particle), H5T_NATIVE_INT64);
  H5Tinsert(type, "direction", HOFFSET(CrossingRecord, direction), H5T_NATIVE_INT8);
  return type;
}

h5::Handle log_type() {
  h5::Handle type(H5Tcreate(H5T_COMPOUND, sizeof(LogRecord)));
  const h5::Handle kind = fixed_string(sizeof(LogRecord::kind));
  const h5::Handle message = fixed_string(sizeof(LogRecord::message));
  H5Tinsert(type, "t", HOFFSET(LogRecord, t), H5T_NATIVE_DOUBLE);
  H5Tinsert(type, "step", HOFFSET(LogRecord, step), H5T_NATIVE_INT64);
  H5Tinsert(type, "kind", HOFFSET(LogRecord, kind), kind);
  H5Tinsert(type, "message", HOFFSET(LogRecord, message), message);
  return type;
}

bool is_run_file(hid_t file) {
  return H5Lexists(file, kScene, H5P_DEFAULT) > 0;
}

} // namespace perigran::run_layout
