// A Simulation prepares what the Scene declares (wall lattice, contact law, integrator, initial
// placement) and runs the step loop, calling the attached observers on their schedules.
#pragma once
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "neighbor/cell_list.h"
#include "run/observer.h"
#include "scene/scene.h"
#include "state/particle_state.h"
#include "wall/wall_lattice.h"

namespace perigran {

class Simulation {
public:
  // Places the spheres as the scene says (setup/placement.h).
  explicit Simulation(const Scene& scene);
  // Starts from the given state instead (tests, scripted motion); time and step are taken from it.
  Simulation(const Scene& scene, ParticleState initial);

  void attach(std::shared_ptr<Observer> observer, Schedule schedule);

  // Runs `steps` steps. progress(state) is called about every `progress_every` steps; if it returns
  // false the run stops early. Observers see step 0 on the first call.
  void run(std::int64_t steps, const std::function<bool(const ParticleState&)>& progress = {},
           std::int64_t progress_every = 1000);
  void step();
  void flush_observers();
  void finish_observers();

  const Scene& scene() const { return scene_; }
  const ParticleState& state() const { return state_; }
  const WallLattice& wall() const { return wall_; }
  const ContactStats& contact_stats() const { return stats_; }
  Snapshot snapshot() const { return {scene_, state_, wall_, stats_}; }
  // Notes from setup (e.g. relaxation that stopped before reaching its tolerance).
  const std::vector<std::string>& setup_notes() const { return setup_notes_; }

private:
  void prepare();
  void evaluate_forces(ParticleState& s);
  void wrap(ParticleState& s) const;
  void notify(bool initial);

  Scene scene_;
  WallLattice wall_;
  SlabCellList cells_;
  ParticleState state_;
  ContactStats stats_;
  std::function<void()> step_impl_; // integrator × law, chosen once in prepare()
  std::vector<std::pair<std::shared_ptr<Observer>, Schedule>> observers_;
  std::vector<std::string> setup_notes_;
  bool observed_initial_ = false;
  std::chrono::steady_clock::time_point last_flush_;
};

} // namespace perigran
