// The time-series writer: an observer that hands J, J/J̃, kinetic energy, largest overlap and
// contacts to the run file, one row per observation.
#pragma once
#include <limits>

#include "sim/io/run_file.h"
#include "sim/observe/diagnostics.h"
#include "sim/run/observer.h"

namespace perigran {

class TimeseriesRecorder : public Observer {
public:
  explicit TimeseriesRecorder(RunFile& file) : file_(file) {}
  void observe(const Snapshot& snap) override {
    const auto [J, energy] = flux_and_kinetic_energy(snap.scene, snap.state);
    const double Jt = snap.scene.derived.J_tilde;
    file_.append(TimeseriesRow{snap.state.time, snap.state.step, J,
                               Jt > 0 ? J / Jt : std::numeric_limits<double>::quiet_NaN(), energy,
                               snap.contacts.max_overlap, snap.contacts.contacts});
  }
  void flush() override { file_.flush(); }

private:
  RunFile& file_;
};

} // namespace perigran
