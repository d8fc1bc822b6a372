// Watches J/J̃ for run.stop_when = "jammed": the run may end once J/J̃, averaged over one wave
// period, has stayed at or above run.jammed_level for run.stop_hold_periods periods. It samples
// J every `stride` steps (kSamplesPerPeriod samples per period T = λ/c), keeps the last period's
// samples in a ring, and asks the step loop to stop; it only reads state. Its memory goes into
// checkpoints, so a resumed run stops at the same step as an uninterrupted one.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/hdf5/checkpoint_group.h"
#include "sim/observe/diagnostics.h"
#include "sim/run/observer.h"

namespace perigran {

class JamWatch : public Observer, public Checkpointed {
public:
  static constexpr int kSamplesPerPeriod = 20;

  struct Memory {
    std::vector<double> window; // the last period's J/J̃ samples (a ring)
    std::int64_t seen = 0;      // samples taken so far
    std::int64_t held = 0;      // consecutive samples whose period mean was >= the level
    double stopped_time = NAN;  // when the hold was complete (NaN: not yet)
  };

  explicit JamWatch(const Scene& scene)
      : level_(scene.run.jammed_level),
        hold_samples_(
            static_cast<std::int64_t>(std::ceil(scene.run.stop_hold_periods * kSamplesPerPeriod))) {
    memory_.window.assign(kSamplesPerPeriod, 0.0);
  }

  // Steps between samples: one period T/dt split into kSamplesPerPeriod (at least one step).
  static std::int64_t stride(const Scene& scene) {
    return std::max<std::int64_t>(
        1, std::llround(scene.derived.period / scene.run.dt / kSamplesPerPeriod));
  }

  void observe(const Snapshot& snap) override {
    if (std::isfinite(memory_.stopped_time)) return;
    const double Jt = snap.scene.derived.J_tilde;
    memory_.window[static_cast<std::size_t>(memory_.seen % kSamplesPerPeriod)] =
        Jt > 0 ? flux(snap.scene, snap.state) / Jt : 0.0;
    ++memory_.seen;
    if (memory_.seen < kSamplesPerPeriod) return; // the first period is not yet a full window
    double sum = 0;
    for (double v : memory_.window)
      sum += v;
    memory_.held = sum / kSamplesPerPeriod >= level_ ? memory_.held + 1 : 0;
    if (memory_.held >= hold_samples_) memory_.stopped_time = snap.state.time;
  }

  bool may_stop() const override { return true; }
  bool stop_requested() const override { return std::isfinite(memory_.stopped_time); }
  std::string stop_reason() const override {
    if (!std::isfinite(memory_.stopped_time)) return {};
    std::ostringstream why; // shortest form of the numbers: 0.8, not 0.800000
    why << "jammed: J/J~ over one period stayed >= " << level_ << " for "
        << static_cast<double>(hold_samples_) / kSamplesPerPeriod << " periods";
    return why.str();
  }

  const Memory& memory() const { return memory_; }
  void save_checkpoint(CheckpointGroup& g) const override {
    g.put("window", memory_.window.data(), memory_.window.size());
    g.put("seen", memory_.seen);
    g.put("held", memory_.held);
    g.put("stopped_time", memory_.stopped_time);
  }
  void restore_checkpoint(const CheckpointGroup& g) override {
    Memory m;
    m.window = g.get_doubles("window", kSamplesPerPeriod);
    m.seen = g.get_int("seen");
    m.held = g.get_int("held");
    m.stopped_time = g.get_double("stopped_time");
    memory_ = m;
  }

private:
  double level_;
  std::int64_t hold_samples_;
  Memory memory_;
};

} // namespace perigran
