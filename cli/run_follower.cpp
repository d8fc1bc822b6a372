#include "cli/run_follower.h"

#include <hdf5.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "sim/hdf5/file_diagnosis.h"
#include "sim/io/run_file.h"
#include "sim/number_text.h"

namespace perigran::cli {

namespace {

// The last value of a 1-D dataset after a refresh (SWMR readers see a writer's flushes only after
// H5Drefresh), and its length.
template <class T> bool last_value(hid_t ds, hid_t mem_type, hsize_t& length, T& value) {
  if (H5Drefresh(ds) < 0) return false;
  const hid_t space = H5Dget_space(ds);
  hsize_t n = 0;
  const bool rank_one = H5Sget_simple_extent_ndims(space) == 1;
  if (rank_one) H5Sget_simple_extent_dims(space, &n, nullptr);
  length = n;
  if (!rank_one || n == 0) {
    H5Sclose(space);
    return rank_one;
  }
  const hsize_t start = n - 1, one = 1;
  H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &one, nullptr);
  const hid_t memory = H5Screate_simple(1, &one, nullptr);
  const herr_t status = H5Dread(ds, mem_type, memory, space, H5P_DEFAULT, &value);
  H5Sclose(memory);
  H5Sclose(space);
  return status >= 0;
}

struct LogKind {
  double t;
  std::int64_t step;
  char kind[16];
  char message[240];
};

} // namespace

int follow_run(const std::string& path, double idle_seconds) {
  // A run that has just created run.h5 opens it to SWMR readers only once its datasets exist
  // (H5Fstart_swmr_write): until then, try again.
  hid_t file = open_run_file_for_reading(path);
  for (int tries = 0; file < 0 && tries < 10 * idle_seconds; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    file = open_run_file_for_reading(path);
  }
  if (file < 0) {
    std::cerr << "perigran info: " << path << ": " << why_hdf5_unreadable(path) << "\n";
    return 2;
  }
  const RunFileContents start = read_run_file(path);
  long long total = 0;
  try {
    total = std::stoll(start.attribute("run.steps"));
  } catch (const std::exception&) {
  }
  const hid_t step_ds = H5Dopen2(file, "/timeseries/step", H5P_DEFAULT);
  const hid_t t_ds = H5Dopen2(file, "/timeseries/t", H5P_DEFAULT);
  const hid_t jn_ds = H5Dopen2(file, "/timeseries/J_over_Jtilde", H5P_DEFAULT);
  const hid_t log_ds = H5Dopen2(file, "/events/log", H5P_DEFAULT);
  if (step_ds < 0 || t_ds < 0 || jn_ds < 0 || log_ds < 0) {
    std::cerr << "perigran info: " << path
              << ": no /timeseries/{step, t, J_over_Jtilde} or /events/log to follow\n";
    H5Fclose(file);
    return 2;
  }
  const hid_t log_type = H5Tcreate(H5T_COMPOUND, sizeof(LogKind));
  const hid_t kind_type = H5Tcopy(H5T_C_S1);
  H5Tset_size(kind_type, sizeof(LogKind::kind));
  H5Tinsert(log_type, "kind", HOFFSET(LogKind, kind), kind_type);
  H5Tinsert(log_type, "step", HOFFSET(LogKind, step), H5T_NATIVE_INT64);
  std::printf("following %s (%lld steps planned; a line per flush, until the run ends)\n",
              path.c_str(), total);
  std::fflush(stdout);
  using clock = std::chrono::steady_clock;
  hsize_t rows_seen = 0, logs_seen = 0;
  std::int64_t previous_step = -1;
  auto previous_time = clock::now(), last_growth = clock::now();
  int status = 1;
  for (;;) {
    hsize_t rows = 0, logs = 0;
    std::int64_t step = 0;
    double t = 0, jn = 0;
    LogKind last_log{};
    const bool ok = last_value(step_ds, H5T_NATIVE_INT64, rows, step) &&
                    last_value(t_ds, H5T_NATIVE_DOUBLE, rows, t) &&
                    last_value(jn_ds, H5T_NATIVE_DOUBLE, rows, jn) &&
                    last_value(log_ds, log_type, logs, last_log);
    if (!ok) {
      std::cerr << "perigran info: " << path << ": cannot read the time series while following\n";
      status = 2;
      break;
    }
    const auto now = clock::now();
    if (rows > rows_seen) {
      const double seconds = std::chrono::duration<double>(now - previous_time).count();
      const double rate = previous_step >= 0 && seconds > 0 ? (step - previous_step) / seconds : 0;
      std::printf("step %lld/%lld  t = %.1f  J/J~ = %+.3f  %s steps/s  ETA %s\n",
                  static_cast<long long>(step), total, t, jn,
                  rate > 0 ? std::to_string(static_cast<long long>(rate)).c_str() : "-",
                  rate > 0 ? clock_text((total - step) / rate).c_str() : "?");
      std::fflush(stdout);
      rows_seen = rows, previous_step = step, previous_time = now, last_growth = now;
    }
    if (logs > logs_seen) {
      logs_seen = logs, last_growth = now;
      const std::string kind(last_log.kind, strnlen(last_log.kind, sizeof last_log.kind));
      if (kind == "end" || kind == "error") {
        std::printf("the run logged its %s at step %lld\n",
                    kind == "end" ? "end" : "error (a guard)",
                    static_cast<long long>(last_log.step));
        status = 0;
        break;
      }
    }
    if (std::chrono::duration<double>(now - last_growth).count() > idle_seconds) {
      std::cerr
          << "perigran info: " << path << ": nothing flushed for " << idle_seconds
          << " s and no end logged: the run was killed or is stalled (--idle sets the wait)\n";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  H5Tclose(kind_type);
  H5Tclose(log_type);
  for (hid_t ds : {step_ds, t_ds, jn_ds, log_ds})
    H5Dclose(ds);
  H5Fclose(file);
  return status;
}

} // namespace perigran::cli
