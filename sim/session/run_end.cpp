#include "sim/session/run_end.h"

#include <sstream>

namespace perigran {

RunEnd end_run(RunSession& session, const std::filesystem::path& dir, const GuardTrip& trip,
               const std::string& interrupted_by, int signal) {
  Simulation& sim = session.simulation();
  RunFile& file = session.file();
  const ParticleState& s = sim.state();
  const std::int64_t total = sim.scene().run.steps;
  std::ostringstream message;
  RunEnd end;
  if (trip) {
    file.log(s.time, s.step, run_layout::LogKind::error,
             "stopped by a guard at step " + std::to_string(trip.step) + ": " + trip.what);
    session.close();
    message << "run stopped at step " << trip.step << " (t = " << s.time << "): " << trip.what
            << "\n  outputs in " << dir.string() << " hold everything up to that step";
    end.kind = RunEndKind::guard, end.exit_status = kExitGuardStop;
  } else if (!interrupted_by.empty()) {
    file.log(s.time, s.step, run_layout::LogKind::end,
             "interrupted by " + interrupted_by + " at step " + std::to_string(s.step) +
                 "; checkpoint written, continue with --resume");
    session.write_checkpoint();
    session.close();
    message << "interrupted at step " << s.step << "; checkpoint written. Continue with: "
            << "perigran run --resume " << dir.string();
    end.kind = RunEndKind::interrupted, end.exit_status = interrupted_status(signal);
  } else {
    if (!sim.stop_reason().empty()) {
      // The run's question is answered: recorded for the analysis, which treats the rest of the
      // planned run as jammed.
      file.log(s.time, s.step, run_layout::LogKind::stop,
               "stopped at step " + std::to_string(s.step) + " of " + std::to_string(total) + ": " +
                   sim.stop_reason());
      message << "stopped at step " << s.step << " (t = " << s.time << ") of " << total << ": "
              << sim.stop_reason();
      end.kind = RunEndKind::stopped;
    }
    // No wall-clock time in the record: the same run writes the same bytes.
    file.log(s.time, s.step, run_layout::LogKind::end,
             "finished " + std::to_string(s.step) + " steps");
    // A final checkpoint: `--resume DIR --set run.steps=M` then continues from the end, not from
    // the last periodic checkpoint (step 0 for a run shorter than output.checkpoint_every).
    session.write_checkpoint();
    session.close();
  }
  end.message = message.str();
  return end;
}

} // namespace perigran
