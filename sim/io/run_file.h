// run.h5, written while the run goes. Layout (format_version 1):
//   /scene                 attributes: every resolved parameter ("control.w", …) and the derived
//                          ones (N, N_wall, b, c, J_tilde, dt, seed, integrator, …, format_version,
//                          perigran_version)
//   /timeseries/{t, step, J, J_over_Jtilde, kinetic_energy, max_overlap, contacts}   1-D
//   /events/crossings      compound {t: f64, particle: i64, direction: i8}
//   /events/log            compound {t: f64, step: i64, kind: char[16], message: char[240]}
// Every dataset is chunked and extendible. Rows are buffered and written at flush(), which ends
// with H5Fflush; the file is in SWMR-write mode, so its on-disk state is consistent after every
// flush: a run killed with SIGKILL leaves a file that opens and holds everything up to the last
// flush.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/hdf5/checkpoint_group.h"
#include "sim/observe/section_crossings.h"
#include "sim/scene/scene.h"

namespace perigran {

struct TimeseriesRow {
  double t;
  std::int64_t step;
  double J, J_over_Jtilde, kinetic_energy, max_overlap;
  std::int64_t contacts;
};

class RunFile {
public:
  // Creates (truncates) path. Throws std::runtime_error naming the path on failure.
  RunFile(const std::string& path, const Scene& scene);
  // Reopens an existing run file to continue it (--resume): every dataset is cut back to the
  // lengths a checkpoint recorded, so the continued run rewrites exactly what followed.
  struct Lengths {
    std::int64_t rows = 0, crossings = 0, logs = 0;
  };
  RunFile(const std::string& path, const Lengths& keep);
  ~RunFile();
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;

  void append(const TimeseriesRow& row) { rows_.push_back(row); }
  void append(const CrossingEvent& event) { crossings_.push_back(event); }
  // kind: "start", "setup", "warning", "error", "end", …; message is cut to 239 bytes.
  void log(double t, std::int64_t step, const std::string& kind, const std::string& message);
  void flush();
  void close();

  Lengths lengths() const { return {rows_total_, crossings_total_, logs_total_}; }
  // Its slice of a checkpoint: the lengths of its datasets (flushed first, so they are on disk).
  void save_checkpoint(CheckpointGroup& group);
  static Lengths checkpointed_lengths(const CheckpointGroup& group);

private:
  void make_types();
  hid_t file_ = -1;
  hid_t crossing_type_ = -1, log_type_ = -1;
  hid_t t_ = -1, step_ = -1, J_ = -1, Jn_ = -1, ke_ = -1, overlap_ = -1, contacts_ = -1;
  hid_t crossings_ds_ = -1, log_ds_ = -1;
  std::vector<TimeseriesRow> rows_;
  std::vector<CrossingEvent> crossings_;
  struct LogRecord {
    double t;
    std::int64_t step;
    char kind[16];
    char message[240];
  };
  std::vector<LogRecord> logs_;
  std::int64_t rows_total_ = 0, crossings_total_ = 0, logs_total_ = 0;
};

// Reading back (perigran info, tests).
struct RunFileContents {
  std::vector<std::pair<std::string, std::string>> scene; // attribute name → printed value
  std::vector<double> t, J, J_over_Jtilde, kinetic_energy, max_overlap;
  std::vector<std::int64_t> step, contacts;
  std::vector<CrossingEvent> crossings;
  struct Log {
    double t;
    std::int64_t step;
    std::string kind, message;
  };
  std::vector<Log> log;
  std::string attribute(const std::string& name) const; // "" if absent
};

RunFileContents read_run_file(const std::string& path);

} // namespace perigran
