// A Simulation prepares what the Scene declares (wall model, contact law, integrator, initial
// placement) and runs the step loop, calling the attached observers on their schedules. The
// neighbour loop is instantiated once per law × sphere sizes × wall model, chosen in prepare();
// the integrator, gravity and per-sphere masses are O(N) per step and branch at run time.
#pragma once
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/contact/contact_history.h"
#include "sim/contact/contact_laws.h"
#include "sim/contact/friction.h"
#include "sim/contact/neighbor_scratch.h"
#include "sim/hdf5/checkpoint_group.h"
#include "sim/integrate/integrators.h"
#include "sim/neighbor/cell_list.h"
#include "sim/run/observer.h"
#include "sim/scene/scene.h"
#include "sim/state/particle_state.h"
#include "sim/wall/wall_model.h"

namespace perigran {

// Why a run stopped before its last step.
struct GuardTrip {
  std::int64_t step = -1;
  std::int64_t particle = -1;
  std::string what; // empty: no trip
  explicit operator bool() const { return !what.empty(); }
};

class Simulation : public Checkpointed {
public:
  // Places the spheres as the scene says (setup/placement.h).
  explicit Simulation(const Scene& scene);
  // Starts from the given state instead (tests, scripted motion); time and step are taken from it.
  Simulation(const Scene& scene, ParticleState initial);

  void attach(std::shared_ptr<Observer> observer, Schedule schedule);

  // Runs `steps` steps. progress(state) is called about every `progress_every` steps; if it returns
  // false the run stops early. Observers see step 0 on the first call.
  // Returns the guard that stopped the run, if one did (the state is then the one that tripped it).
  GuardTrip run(std::int64_t steps, const std::function<bool(const ParticleState&)>& progress = {},
                std::int64_t progress_every = 1000);
  void step();
  void flush_observers();
  void finish_observers();

  // Why an observer ended the run before its last step (empty: it did not).
  const std::string& stop_reason() const { return stop_reason_; }
  const Scene& scene() const { return scene_; }
  const ParticleState& state() const { return state_; }
  const Wall& wall() const { return wall_; }
  const ContactStats& contact_stats() const { return stats_; }
  Snapshot snapshot() { return {scene_, state_, wall_, stats_}; }
  // Notes from setup (e.g. relaxation that stopped before reaching its tolerance).
  const std::vector<std::string>& setup_notes() const { return setup_notes_; }
  // Checks the state against the scene's guards (NaN/Inf, overlap, escape); also used by run().
  GuardTrip check_guards(bool check_escape) const;
  // The friction springs, state of the simulation handed to the law (null without friction).
  ContactHistory* contact_history() { return history_.get(); }
  const ContactHistory* contact_history() const { return history_.get(); }
  // Its slice of a checkpoint: the state arrays, the contact statistics and the friction springs.
  void save_checkpoint(CheckpointGroup& group) const override;
  // The state a checkpoint holds, to construct the Simulation from (Simulation(scene, state)).
  static ParticleState checkpointed_state(const CheckpointGroup& group);
  // Continues from a checkpoint: the state's force and torque are those of the interrupted run
  // (velocity Verlet's force was evaluated at a predicted velocity), the springs and statistics
  // are restored, and step 0 is not observed again.
  void restore_checkpoint(const CheckpointGroup& group) override;

private:
  void prepare();
  template <class Law, class Sizes, class Model>
  void bind_kernel(const Law* law, Sizes sizes, Model* wall);
  void advance(); // one step of the scene's integrator
  void notify(bool initial);
  bool stop_requested(); // asks the stoppers; keeps the first one's reason

  Scene scene_;
  Wall wall_;
  NeighborScratch neighbors_;               // cell list and contact rows, kept between steps
  NormalLaw normal_;                        // contact.law's
  FrictionLaw friction_;                    // only with effects.friction
  std::unique_ptr<ContactHistory> history_; // only with friction
  ParticleState state_;
  ContactStats stats_;
  std::function<void(ParticleState&)> evaluate_; // forces at the state's time, law × sizes × wall
  VelocityVerletStep verlet_;                    // keeps its scratch between steps
  struct Attached {
    std::shared_ptr<Observer> observer;
    Schedule schedule;
    std::int64_t next_due = -1; // the schedule's next step (-1: to be found, e.g. after a restore)
  };
  std::vector<Attached> observers_;
  std::vector<std::string> setup_notes_;
  bool observed_initial_ = false;
  std::string stop_reason_;
  std::vector<const Observer*> stoppers_; // the observers that may end the run (may_stop())
  std::chrono::steady_clock::time_point last_flush_{}; // set by the first run()
};

} // namespace perigran
