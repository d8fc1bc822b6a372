// The exit statuses of `perigran run`, which ensembles and sweeps read back from their child
// runs, and `perigran.run` (Python) reports: one table (run_end.h says which end gives which).
#pragma once

namespace perigran {

inline constexpr int kExitFinished = 0;
inline constexpr int kExitFailed = 1;      // an unexpected error; the message says which
inline constexpr int kExitRefused = 2;     // bad input, an output folder that does not fit, ...
inline constexpr int kExitGuardStop = 3;   // a guard stopped the run; outputs up to it kept
inline constexpr int kExitOutputError = 4; // an output could not be written (a full disk, EIO)
// An interrupted run (SIGINT, SIGTERM, or a stand-in for one): 128 + the signal, as a shell
// reports a process the signal ended.
inline constexpr int interrupted_status(int signal) {
  return 128 + signal;
}

} // namespace perigran
