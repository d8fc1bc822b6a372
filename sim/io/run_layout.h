// The layout of run.h5 (format_version 1), shared by every writer and reader of it: RunFile, the
// checkpoint's lengths, `perigran info` and `info --follow`, the ensemble reader. A path of run.h5
// is spelled here and nowhere else.
//   /scene                 attributes: every resolved parameter ("control.w", …) and the derived
//                          ones (N, N_wall, b, c, J_tilde, dt, seed, integrator, …, format_version,
//                          perigran_version)
//   /timeseries/{t, step, J, J_over_Jtilde, kinetic_energy, max_overlap, contacts}   1-D
//   /events/crossings      compound {t: f64, particle: i64, direction: i8}
//   /events/log            compound {t: f64, step: i64, kind: char[16], message: char[240]}
//   /fields/{t}            1-D, one row every output.fields_every steps (absent when 0)
//   /fields/z_edges        output.field_bins + 1 bin edges over [0, L)
//   /fields/count          i32, rows × bins: sphere centres per bin (each row sums to N)
//   /fields/mean_vz        f32, rows × bins: mean velocity along the wave (kWaveDirection · v_z),
//                          NaN where a bin is empty; count and mean_vz are shuffled and deflated
//   /<group>/<column>      an observer's own series table (a SeriesTable it declares, e.g.
//                          /wall_power of sim/observe/wall_power.h): 1-D columns of equal length,
//                          each with a "units" attribute
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "sim/hdf5/handle.h"

namespace perigran::run_layout {

inline constexpr const char* kScene = "scene";
inline constexpr const char* kEvents = "events";
inline constexpr const char* kCrossings = "/events/crossings";
inline constexpr const char* kLog = "/events/log";
inline constexpr const char* kFields = "fields";
inline constexpr const char* kFieldsT = "/fields/t";
inline constexpr const char* kFieldsZEdges = "/fields/z_edges";
inline constexpr const char* kFieldsCount = "/fields/count";
inline constexpr const char* kFieldsMeanVz = "/fields/mean_vz";

// A series table: equal-length 1-D columns under one group, one row per observation. Every value
// is 8 bytes on disk (f64 or i64).
enum class ColumnType { f64, i64 };
struct Column {
  const char* name;
  ColumnType type;
  const char* units; // in the paper's units (d, m, d/√(m/k)); "1" for a pure number
};
struct SeriesTable {
  const char* group; // the group under the root: "timeseries"
  std::span<const Column> columns;
  const char* checkpoint_key; // its row count's name in the checkpoint's run_file group
  // The columns' "units" attributes are written (a new table's); /timeseries has none, which
  // keeps its bytes those of every earlier run.h5.
  bool units_attributes = true;
};

// /timeseries: the time-series writer's rows (sim/io/timeseries_writer.h). Its column order is the
// order of TimeseriesRow and of the datasets in the file.
inline constexpr Column kTimeseriesColumns[] = {
    {"t", ColumnType::f64, "d/sqrt(m/k)"},        {"step", ColumnType::i64, "1"},
    {"J", ColumnType::f64, "1/(d/sqrt(m/k))"},    {"J_over_Jtilde", ColumnType::f64, "1"},
    {"kinetic_energy", ColumnType::f64, "k d^2"}, {"max_overlap", ColumnType::f64, "d"},
    {"contacts", ColumnType::i64, "1"},
};
inline constexpr SeriesTable kTimeseries{"timeseries", kTimeseriesColumns, "rows", false};
// A column's path in the file: "/timeseries/J".
std::string column_path(const SeriesTable& table, std::size_t column);
// The columns' indices, for readers that want one column.
enum TimeseriesColumn : std::size_t {
  kT,
  kStep,
  kJ,
  kJOverJtilde,
  kKineticEnergy,
  kMaxOverlap,
  kContacts
};

// One row of /events/crossings in memory; on disk the compound is packed (17 bytes a row), so the
// struct's padding never reaches the file and the same run writes the same bytes.
struct CrossingRecord {
  double t;
  std::int64_t particle;
  std::int8_t direction;
};

// One row of /events/log: kind is one of LogKind's names, message is cut to 239 bytes.
struct LogRecord {
  double t;
  std::int64_t step;
  char kind[16];
  char message[240];
};

// What a record of /events/log says. A run's log begins with start (or resume), may hold setup
// notes and warnings, and ends with end, or with error (a guard tripped; the message is its
// reason); stop marks where run.stop_when found its answer (the run's "end" follows).
enum class LogKind { start, setup, warning, resume, stop, error, end };
// The names, in LogKind's order.
inline constexpr std::string_view kLogKindNames[] = {"start", "setup", "warning", "resume",
                                                     "stop",  "error", "end"};
constexpr std::string_view name(LogKind kind) {
  return kLogKindNames[static_cast<int>(kind)];
}
// The kind a record's text names; nothing for a kind this perigran does not know.
std::optional<LogKind> log_kind(std::string_view text);

// The HDF5 memory types of the two records (the crossing's unpacked; pack a copy for the file).
h5::Handle crossing_type();
h5::Handle log_type();

// True when the file's root looks like a run.h5 (it holds /scene).
bool is_run_file(hid_t file);

} // namespace perigran::run_layout
