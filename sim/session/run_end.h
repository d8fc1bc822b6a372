// How a run's step loop ended, what is recorded for it in run.h5 and the checkpoint, and the exit
// status that says it: one definition shared by `perigran run`, `perigran.run` (Python) and the
// studies that read the statuses of their child runs.
//
//   ended by               log records        final checkpoint   exit status
//   its last step          end                yes                0
//   an observer (stop_when) stop, end         yes                0
//   a guard (NaN, overlap) error              no (the state tripped it)   3  kExitGuardStop
//   an interruption        end ("interrupted by WHY ...")  yes   128 + SIGINT or SIGTERM
// A write that fails (OutputError) is 4, kExitOutputError; a refused input 2, kExitRefused.
#pragma once
#include <csignal>
#include <string>

#include "sim/session/exit_status.h"
#include "sim/session/run_session.h"

namespace perigran {

enum class RunEndKind { finished, stopped, guard, interrupted };

struct RunEnd {
  RunEndKind kind = RunEndKind::finished;
  int exit_status = kExitFinished;
  std::string message; // for stderr: what happened and what to do next (no "perigran: " prefix)
};

// Records the end of the session's step loop (after session.finish()) and closes run.h5.
// `trip`: the guard that stopped the loop, if one did. `interrupted_by`: what interrupted it
// ("SIGINT", "SIGTERM", "the callback", ...; empty: nothing), and `signal` the exit status's
// signal.
RunEnd end_run(RunSession& session, const std::filesystem::path& dir, const GuardTrip& trip,
               const std::string& interrupted_by = {}, int signal = SIGINT);

} // namespace perigran
