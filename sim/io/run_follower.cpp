#include "sim/io/run_follower.h"

#include <hdf5.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "sim/hdf5/file_diagnosis.h"
#include "sim/hdf5/handle.h"
#include "sim/io/run_file.h"
#include "sim/io/run_layout.h"
#include "sim/number_text.h"

namespace perigran {

namespace {

// The last value of a 1-D dataset after a refresh (SWMR readers see a writer's flushes only after
// H5Drefresh), and its length.
template <class T> bool last_value(hid_t ds, hid_t mem_type, hsize_t& length, T& value) {
  if (H5Drefresh(ds) < 0) return false;
  const h5::Handle space(H5Dget_space(ds));
  hsize_t n = 0;
  const bool rank_one = H5Sget_simple_extent_ndims(space) == 1;
  if (rank_one) H5Sget_simple_extent_dims(space, &n, nullptr);
  length = n;
  if (!rank_one || n == 0) return rank_one;
  const hsize_t start = n - 1, one = 1;
  H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &one, nullptr);
  const h5::Handle memory(H5Screate_simple(1, &one, nullptr));
  return H5Dread(ds, mem_type, memory, space, H5P_DEFAULT, &value) >= 0;
}

std::string timeseries_path(run_layout::TimeseriesColumn column) {
  return run_layout::column_path(run_layout::kTimeseries, column);
}

} // namespace

int follow_run(const std::string& path, double idle_seconds, std::ostream& out, std::ostream& err) {
  using namespace run_layout;
  // A run that has just created run.h5 opens it to SWMR readers only once its datasets exist
  // (H5Fstart_swmr_write): until then, try again.
  h5::Handle file(open_run_file_for_reading(path));
  for (int tries = 0; !file.valid() && tries < 10 * idle_seconds; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    file = h5::Handle(open_run_file_for_reading(path));
  }
  if (!file.valid()) {
    err << "perigran info: " << path << ": " << why_hdf5_unreadable(path) << "\n";
    return 2;
  }
  const RunFileContents start = read_run_file(path);
  long long total = 0;
  try {
    total = std::stoll(start.attribute("run.steps"));
  } catch (const std::exception&) {
  }
  const h5::Handle step_ds(H5Dopen2(file, timeseries_path(kStep).c_str(), H5P_DEFAULT));
  const h5::Handle t_ds(H5Dopen2(file, timeseries_path(kT).c_str(), H5P_DEFAULT));
  const h5::Handle jn_ds(H5Dopen2(file, timeseries_path(kJOverJtilde).c_str(), H5P_DEFAULT));
  const h5::Handle log_ds(H5Dopen2(file, kLog, H5P_DEFAULT));
  if (!step_ds.valid() || !t_ds.valid() || !jn_ds.valid() || !log_ds.valid()) {
    err << "perigran info: " << path << ": no " << timeseries_path(kStep) << ", "
        << timeseries_path(kT) << ", " << timeseries_path(kJOverJtilde) << " or " << kLog
        << " to follow\n";
    return 2;
  }
  const h5::Handle record_type = log_type();
  char line[256];
  std::snprintf(line, sizeof line,
                "following %s (%lld steps planned; a line per flush, until the run ends)\n",
                path.c_str(), total);
  out << line << std::flush;
  using clock = std::chrono::steady_clock;
  hsize_t rows_seen = 0, logs_seen = 0;
  std::int64_t previous_step = -1;
  auto previous_time = clock::now(), last_growth = clock::now();
  int status = 1;
  for (;;) {
    hsize_t rows = 0, logs = 0;
    std::int64_t step = 0;
    double t = 0, jn = 0;
    LogRecord last_log{};
    const bool ok = last_value(step_ds, H5T_NATIVE_INT64, rows, step) &&
                    last_value(t_ds, H5T_NATIVE_DOUBLE, rows, t) &&
                    last_value(jn_ds, H5T_NATIVE_DOUBLE, rows, jn) &&
                    last_value(log_ds, record_type, logs, last_log);
    if (!ok) {
      err << "perigran info: " << path << ": cannot read the time series while following\n";
      status = 2;
      break;
    }
    const auto now = clock::now();
    if (rows > rows_seen) {
      const double seconds = std::chrono::duration<double>(now - previous_time).count();
      const double rate = previous_step >= 0 && seconds > 0 ? (step - previous_step) / seconds : 0;
      std::snprintf(line, sizeof line,
                    "step %lld/%lld  t = %.1f  J/J~ = %+.3f  %s steps/s  ETA %s\n",
                    static_cast<long long>(step), total, t, jn,
                    rate > 0 ? std::to_string(static_cast<long long>(rate)).c_str() : "-",
                    rate > 0 ? clock_text((total - step) / rate).c_str() : "?");
      out << line << std::flush;
      rows_seen = rows, previous_step = step, previous_time = now, last_growth = now;
    }
    if (logs > logs_seen) {
      logs_seen = logs, last_growth = now;
      const auto kind =
          log_kind(std::string_view(last_log.kind, strnlen(last_log.kind, sizeof last_log.kind)));
      if (kind == LogKind::end || kind == LogKind::error) {
        out << "the run logged its " << (kind == LogKind::end ? "end" : "error (a guard)")
            << " at step " << last_log.step << "\n";
        status = 0;
        break;
      }
    }
    if (std::chrono::duration<double>(now - last_growth).count() > idle_seconds) {
      err << "perigran info: " << path << ": nothing flushed for " << idle_seconds
          << " s and no end logged: the run was killed or is stalled (--idle sets the wait)\n";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  return status;
}

} // namespace perigran
