// run.h5, written while the run goes. Layout (format_version 1):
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
// Every dataset is chunked and extendible. Rows are buffered and written at flush(), which ends
// with H5Fflush. The file is written in HDF5's single-writer/multiple-reader (SWMR) mode: a reader
// that opens it with H5F_ACC_SWMR_READ (h5py: swmr=True) follows it while it is written, without
// any environment variable, and its on-disk state is consistent after every flush, so a run
// killed with SIGKILL leaves a file that opens (in SWMR-read mode, as every perigran reader opens
// it) and holds everything up to the last flush.
#pragma once
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/hdf5/checkpoint_group.h"
#include "sim/observe/section_crossings.h"
#include "sim/observe/tube_fields.h"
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
    std::int64_t rows = 0, crossings = 0, logs = 0, fields = 0;
  };
  // scene: the run's (it says whether /fields is written; a file from before /fields gets it).
  RunFile(const std::string& path, const Lengths& keep, const Scene& scene);
  ~RunFile();
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;

  static constexpr std::size_t kRowsPerWrite = 4096; // a chunk's rows of /timeseries
  // A table's chunk rows, and whether its chunks go to the file as they are (no filter).
  struct TableChunks {
    hsize_t rows = 0;
    bool unfiltered = false;
  };
  void append(const TimeseriesRow& row) {
    rows_.push_back(row);
    // Written when the rows complete a chunk, so that after a flush's partial chunk the writes
    // fall on chunk boundaries again and go out as whole chunks.
    if ((static_cast<hsize_t>(rows_total_) + rows_.size()) %
            std::max<hsize_t>(1, series_chunks_.rows) ==
        0)
      write_rows();
  }
  void append(const CrossingEvent& event) { crossings_.push_back(event); }
  void append(const TubeFields& row); // only when the scene writes /fields
  // kind: "start", "setup", "warning", "error", "end", …; message is cut to 239 bytes.
  void log(double t, std::int64_t step, const std::string& kind, const std::string& message);
  void flush();
  void close();
  // fsync(2) of run.h5 (after flush()): what the file holds survives a power cut.
  void sync();

  // False only for a continued file begun by a perigran before SWMR (readers cannot follow it).
  bool followable() const { return swmr_; }
  Lengths lengths() const { return {rows_total_, crossings_total_, logs_total_, fields_total_}; }
  // Its slice of a checkpoint: the lengths of its datasets (flushed first, so they are on disk).
  void save_checkpoint(CheckpointGroup& group);
  static Lengths checkpointed_lengths(const CheckpointGroup& group);

private:
  void write_all(); // what flush() writes; flush() marks the file failed if it throws
  void create(const std::string& path, const Scene& scene);
  void reopen(const std::string& path, const Lengths& keep, const Scene& scene);
  void release(); // closes whatever is open, without a flush
  // Every dataset handle with its path in the file (-1: not open, or not part of this run).
  std::array<std::pair<hid_t*, const char*>, 12> datasets();
  void make_types();
  void create_fields(const Scene& scene);
  void write_fields(); // the buffered /fields rows, without a flush
  // The buffered /timeseries rows, without a flush. A chunk's worth goes out at once, so the buffer
  // never grows past it (a flush interval of rows would be megabytes, built anew each interval).
  void write_rows();
  void set_field_chunks(); // the /fields tables' chunk rows and filters, once they are open
  TableChunks count_chunks_, vz_chunks_; // rows are buffered until they complete a chunk
  TableChunks series_chunks_;            // the same for /timeseries (each column alike)
  void start_swmr(const std::string& path);
  hid_t file_ = -1;
  bool failed_ = false; // a write failed: the file is abandoned, not closed (release())
  hid_t crossing_type_ = -1, log_type_ = -1;
  hid_t t_ = -1, step_ = -1, J_ = -1, Jn_ = -1, ke_ = -1, overlap_ = -1, contacts_ = -1;
  hid_t crossings_ds_ = -1, log_ds_ = -1;
  hid_t fields_t_ = -1, fields_count_ = -1, fields_vz_ = -1;
  std::int64_t field_bins_ = 0;
  bool swmr_ = true;
  std::vector<double> field_t_; // buffered rows, row-major
  std::vector<float> field_vz_;
  std::vector<std::int32_t> field_count_;
  std::vector<TimeseriesRow> rows_;
  std::vector<double> column_;         // one column of rows_, as it is written
  std::vector<std::int64_t> integers_; // the same for integer columns
  std::vector<CrossingEvent> crossings_;
  struct LogRecord {
    double t;
    std::int64_t step;
    char kind[16];
    char message[240];
  };
  std::vector<LogRecord> logs_;
  std::int64_t rows_total_ = 0, crossings_total_ = 0, logs_total_ = 0, fields_total_ = 0;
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

// /fields, rows with t in [t_from, t_to] (perigran kymograph). Throws std::runtime_error naming
// the file when it has no /fields (a run with output.fields_every = 0, or from before /fields) or
// when the group's shapes disagree.
struct RunFields {
  std::vector<double> z_edges, t;
  std::int64_t bins = 0;
  std::vector<std::int32_t> count; // t.size() × bins, row-major
  std::vector<double> mean_vz;     // t.size() × bins, row-major
};
RunFields read_run_fields(const std::string& path, double t_from = -HUGE_VAL,
                          double t_to = HUGE_VAL);

// Opens a run file for reading as it may still be written: in SWMR-read mode (a file of
// perigran's from before SWMR is opened the ordinary way). Returns a negative id on failure.
hid_t open_run_file_for_reading(const std::string& path);

} // namespace perigran
