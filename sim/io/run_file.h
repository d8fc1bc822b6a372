// run.h5, written while the run goes (its layout: sim/io/run_layout.h). Every dataset is chunked
// and extendible. Rows are buffered and written at flush(), which ends with H5Fflush. The file is
// written in HDF5's single-writer/multiple-reader (SWMR) mode: a reader that opens it with
// H5F_ACC_SWMR_READ (h5py: swmr=True) follows it while it is written, without any environment
// variable, and its on-disk state is consistent after every flush, so a run killed with SIGKILL
// leaves a file that opens (in SWMR-read mode, as every perigran reader opens it) and holds
// everything up to the last flush.
#pragma once
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/hdf5/checkpoint_group.h"
#include "sim/hdf5/handle.h"
#include "sim/io/run_layout.h"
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
  // One value of a series table's row: f64 or i64, as its column says.
  union Value {
    double f;
    std::int64_t i;
    constexpr Value(double v) : f(v) {}
    constexpr Value(std::int64_t v) : i(v) {}
  };
  // A registered series table of this file (run_layout::SeriesTable), to append rows to.
  class Series;

  // Creates (truncates) path, with /timeseries and the series tables the run's observers declare
  // (extra; SWMR allows no new object once the file is being written). Throws OutputError naming
  // the path on failure.
  RunFile(const std::string& path, const Scene& scene,
          std::span<const run_layout::SeriesTable* const> extra = {});
  // Reopens an existing run file to continue it (--resume): every dataset is cut back to the
  // lengths a checkpoint recorded, so the continued run rewrites exactly what followed.
  struct Lengths {
    std::int64_t crossings = 0, logs = 0, fields = 0;
    // Every series table's rows, by its checkpoint_key ("rows" for /timeseries).
    std::vector<std::pair<std::string, std::int64_t>> series;
    std::int64_t of(const std::string& key) const; // 0 for a table the checkpoint does not know
  };
  // scene: the run's (it says whether /fields is written; a file from before /fields gets it). A
  // table of extra that the file lacks (a run begun before its observer) starts empty here.
  RunFile(const std::string& path, const Lengths& keep, const Scene& scene,
          std::span<const run_layout::SeriesTable* const> extra = {});
  ~RunFile();
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;

  static constexpr std::size_t kRowsPerWrite = 4096; // a chunk's rows of a series table
  // A table's chunk rows, and whether its chunks go to the file as they are (no filter).
  struct TableChunks {
    hsize_t rows = 0;
    bool unfiltered = false;
  };
  void append(const TimeseriesRow& row);
  void append(const CrossingEvent& event) { crossings_.push_back(event); }
  void append(const TubeFields& row); // only when the scene writes /fields
  // The table registered as `table` (the same object passed to the constructor).
  Series& series(const run_layout::SeriesTable& table);
  // message is cut to 239 bytes.
  void log(double t, std::int64_t step, run_layout::LogKind kind, const std::string& message);
  void flush();
  void close();
  // fsync(2) of run.h5 (after flush()): what the file holds survives a power cut.
  void sync();

  // False only for a continued file begun by a perigran before SWMR (readers cannot follow it).
  bool followable() const { return swmr_; }
  Lengths lengths() const;
  // Its slice of a checkpoint: the lengths of its datasets (flushed first, so they are on disk).
  void save_checkpoint(CheckpointGroup& group);
  // tables: the checkpoint's series tables (/timeseries and the observers' of the run).
  static Lengths checkpointed_lengths(const CheckpointGroup& group,
                                      std::span<const run_layout::SeriesTable* const> extra = {});

private:
  void write_all(); // what flush() writes; flush() marks the file failed if it throws
  void register_tables(std::span<const run_layout::SeriesTable* const> extra); // /timeseries first
  void create(const std::string& path, const Scene& scene);
  void reopen(const std::string& path, const Lengths& keep, const Scene& scene);
  void release(); // closes whatever is open, without a flush
  // Every dataset with its path in the file (an invalid handle: not part of this run).
  std::vector<std::pair<h5::Handle*, std::string>> datasets();
  void make_types();
  void create_fields(const Scene& scene);
  void write_fields();     // the buffered /fields rows, without a flush
  void set_field_chunks(); // the /fields tables' chunk rows and filters, once they are open
  TableChunks count_chunks_, vz_chunks_; // rows are buffered until they complete a chunk
  void start_swmr(const std::string& path);
  h5::Handle file_;
  bool failed_ = false; // a write failed: the file is abandoned, not closed (release())
  h5::Handle crossing_type_, log_type_;
  std::vector<std::unique_ptr<Series>> series_; // /timeseries first, then the observers' tables
  Series* timeseries_ = nullptr;
  h5::Handle crossings_ds_, log_ds_;
  h5::Handle fields_t_, fields_count_, fields_vz_;
  std::int64_t field_bins_ = 0;
  bool swmr_ = true;
  std::vector<double> field_t_; // buffered rows, row-major
  std::vector<float> field_vz_;
  std::vector<std::int32_t> field_count_;
  std::vector<CrossingEvent> crossings_;
  std::vector<run_layout::LogRecord> logs_;
  std::int64_t crossings_total_ = 0, logs_total_ = 0, fields_total_ = 0;
};

// One series table being written: its columns' datasets, the rows buffered since the last write,
// and how many rows the file holds.
class RunFile::Series {
public:
  explicit Series(const run_layout::SeriesTable& table) : table_(table) {}
  const run_layout::SeriesTable& table() const { return table_; }
  // One row, a value per column in the table's order. Rows are written when they complete a
  // chunk, so that after a flush's partial chunk the writes fall on chunk boundaries again and go
  // out as whole chunks.
  void append(std::span<const Value> row);
  std::int64_t rows() const { return total_; }

private:
  friend class RunFile;
  void create(hid_t file);                                           // the group and its columns
  void open(hid_t file, const std::string& path, std::int64_t keep); // cut back to keep rows
  void write();                                                      // the buffered rows
  const run_layout::SeriesTable& table_;
  std::vector<h5::Handle> columns_;
  std::vector<std::string> paths_; // the columns' paths: /group/column
  TableChunks chunks_;
  std::vector<Value> buffer_; // buffered rows, row-major
  std::vector<Value> column_; // one column of buffer_, as it is written
  std::int64_t total_ = 0;
};

inline void RunFile::append(const TimeseriesRow& row) {
  const Value values[] = {
      row.t, row.step, row.J, row.J_over_Jtilde, row.kinetic_energy, row.max_overlap, row.contacts};
  timeseries_->append(values);
}

// Reading back (perigran info, tests).
struct RunFileContents {
  std::vector<std::pair<std::string, std::string>> scene; // attribute name → printed value
  std::vector<double> t, J, J_over_Jtilde, kinetic_energy, max_overlap;
  std::vector<std::int64_t> step, contacts;
  std::vector<CrossingEvent> crossings;
  struct Log {
    double t;
    std::int64_t step;
    std::string kind, message; // kind: a run_layout::LogKind's name
    bool is(run_layout::LogKind k) const { return kind == run_layout::name(k); }
  };
  std::vector<Log> log;
  std::string attribute(const std::string& name) const; // "" if absent
};

RunFileContents read_run_file(const std::string& path);

// A series table's columns (i64 columns as doubles), with as many rows as every column holds;
// nothing when the file has no such table (a run without its observer). Throws naming the file
// when it cannot be read.
std::optional<std::vector<std::vector<double>>>
read_series_table(const std::string& path, const run_layout::SeriesTable& table);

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
