// Observers attach to the step loop with a schedule and only read state (HOOMD's Analyzer +
// Trigger). Writers are observers too. An observer sees an immutable Snapshot.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "sim/scene/scene.h"
#include "sim/state/particle_state.h"
#include "sim/wall/wall_model.h"

namespace perigran {

class Snapshot {
public:
  Snapshot(const Scene& scene, const ParticleState& state, Wall& wall, const ContactStats& contacts)
      : scene(scene), state(state), contacts(contacts), wall_(wall) {}
  const Scene& scene;
  const ParticleState& state;
  const ContactStats& contacts; // of the force evaluation at state.time

  // The wall at state.time. The step loop leaves it at its last force evaluation's time (the
  // start of the step for the Euler schemes); it is brought to the state's time here, only for
  // the observers that look. update(t) depends on t alone, so this changes no bit of the run.
  const Wall& wall() const {
    visit_wall(wall_, [&](auto& model) { model.update(state.time); });
    return wall_;
  }

private:
  Wall& wall_;
};

class Observer {
public:
  virtual ~Observer() = default;
  // Called at step 0 (after setup) and after every step whose index is a multiple of the period;
  // never with a period of 0 (Schedule::never).
  virtual void observe(const Snapshot& snapshot) = 0;
  // Make everything observed so far durable (called on the wall-clock flush interval and at the
  // end).
  virtual void flush() {}
  // Observers that may end the run (e.g. run.stop_when = "jammed") say so once, at attach; only
  // they are asked, after each step they observed, whether the run's question is answered. The
  // step loop then ends after that step, and the run reports stop_reason().
  virtual bool may_stop() const { return false; }
  virtual bool stop_requested() const { return false; }
  virtual std::string stop_reason() const { return {}; }
  // Called once after the last step.
  virtual void finish(const Snapshot& snapshot) {
    (void)snapshot;
    flush();
  }
};

// Every `period` steps (period 0: never); or, with steps_apart > 0, at the steps nearest to
// k · steps_apart for k = 0, 1, 2, … (a schedule in time: output.frames_per_period gives
// steps_apart = T / (n dt), not a whole number). steps_apart must be at least 1, so that each k
// has its own step, and then round(step / steps_apart) is the only k that can round to step.
// Nothing is due before from_step (output.frames_from), not even the initial observation.
struct Schedule {
  std::int64_t period = 1;
  double steps_apart = 0;
  std::int64_t from_step = 0;
  bool due(std::int64_t step) const {
    if (step < from_step) return false;
    if (steps_apart > 0) {
      const double k = std::nearbyint(static_cast<double>(step) / steps_apart);
      return static_cast<std::int64_t>(std::nearbyint(k * steps_apart)) == step;
    }
    return period > 0 && step % period == 0;
  }
  // A schedule with neither a period nor a spacing in time (an output set to 0: none) is never
  // due, not even for the initial observation or the state that trips a guard.
  bool never() const { return period <= 0 && steps_apart <= 0; }
  // The first step after `step` that is due (INT64_MAX: none), so that the step loop compares one
  // integer an observer instead of dividing (due() stays the definition; tests check they agree).
  std::int64_t next_due(std::int64_t step) const {
    const std::int64_t first = std::max(step + 1, from_step);
    if (steps_apart > 0) { // the definition itself, from `first` on: one due() a step, amortised
      for (std::int64_t at = first;; ++at)
        if (due(at)) return at;
    }
    if (period <= 0) return std::numeric_limits<std::int64_t>::max();
    return (first + period - 1) / period * period;
  }
};

} // namespace perigran
