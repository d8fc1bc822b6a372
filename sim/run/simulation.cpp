#include "run/simulation.h"

#include "contact/contact_forces.h"
#include "contact/spring_dashpot.h"
#include "integrate/integrators.h"
#include "setup/placement.h"

namespace perigran {

Simulation::Simulation(const Scene& scene)
    : scene_(scene), wall_(scene), cells_(scene.tube.length, scene.particles.diameter) {
  Placement placement = place_spheres(scene_);
  state_ = std::move(placement.state);
  if (!placement.converged)
    setup_notes_.push_back("relaxation stopped after " + std::to_string(placement.iterations) +
                           " iterations with largest overlap " +
                           std::to_string(placement.max_overlap) + " d (tolerance " +
                           std::to_string(scene_.setup.relax_tolerance) + ")");
  else
    setup_notes_.push_back("placed " + std::to_string(state_.size()) + " spheres; relaxation took " +
                           std::to_string(placement.iterations) + " iterations");
  prepare();
}

Simulation::Simulation(const Scene& scene, ParticleState initial)
    : scene_(scene), wall_(scene), cells_(scene.tube.length, scene.particles.diameter),
      state_(std::move(initial)) {
  prepare();
}

void Simulation::prepare() {
  const SpringDashpot law{scene_.contact.k, scene_.contact.eta, scene_.particles.diameter};
  const double dt = scene_.run.dt;
  // The integrator and the law are fixed here, once; the loop below them has no branches on them.
  auto bind = [this, law, dt](auto integrator) {
    step_impl_ = [this, law, dt, integrator]() {
      integrator(state_, dt, [this, &law](ParticleState& s) {
        wrap(s);
        wall_.update(s.time);
        compute_contact_forces(s, wall_, cells_, law, scene_.tube.length, stats_);
      });
      wrap(state_);
    };
  };
  switch (scene_.run.integrator) {
  case Integrator::ExplicitEuler: bind(ExplicitEulerStep{}); break;
  case Integrator::SemiImplicitEuler: bind(SemiImplicitEulerStep{}); break;
  case Integrator::VelocityVerlet: bind(VelocityVerletStep{}); break;
  }
  // Forces and diagnostics of the initial state (Verlet needs F(x0); observers see step 0).
  wrap(state_);
  wall_.update(state_.time);
  compute_contact_forces(state_, wall_, cells_, law, scene_.tube.length, stats_);
}

void Simulation::wrap(ParticleState& s) const {
  const double L = scene_.tube.length;
  for (std::int64_t i = 0; i < s.size(); ++i) {
    double& z = s.position(2, i);
    if (z >= L) z -= L, ++s.image[i];
    else if (z < 0) z += L, --s.image[i];
  }
}

void Simulation::attach(std::shared_ptr<Observer> observer, Schedule schedule) {
  observers_.emplace_back(std::move(observer), schedule);
}

void Simulation::notify(bool initial) {
  bool wall_current = false;
  for (auto& [observer, schedule] : observers_) {
    if (!initial && !schedule.due(state_.step)) continue;
    // The last force evaluation left the wall at its own time (the start of the step for the
    // Euler schemes); observers see it at the state's time. Done only when someone looks.
    if (!wall_current && observer->reads_wall()) wall_.update(state_.time), wall_current = true;
    observer->observe(snapshot());
  }
}

void Simulation::step() {
  if (!observed_initial_) {
    observed_initial_ = true;
    notify(true);
  }
  step_impl_();
  notify(false);
}

void Simulation::run(std::int64_t steps, const std::function<bool(const ParticleState&)>& progress,
                     std::int64_t progress_every) {
  if (!observed_initial_) {
    observed_initial_ = true;
    notify(true);
  }
  last_flush_ = std::chrono::steady_clock::now();
  const auto flush_interval = std::chrono::duration<double>(scene_.output.flush_seconds);
  for (std::int64_t n = 0; n < steps; ++n) {
    step_impl_();
    notify(false);
    if ((n + 1) % 256 == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_flush_ >= flush_interval) {
        flush_observers();
        last_flush_ = now;
      }
    }
    if (progress && (n + 1) % progress_every == 0 && !progress(state_)) break;
  }
}

void Simulation::flush_observers() {
  for (auto& entry : observers_) entry.first->flush();
}

void Simulation::finish_observers() {
  wall_.update(state_.time);
  const Snapshot snap = snapshot();
  for (auto& entry : observers_) entry.first->finish(snap);
}

} // namespace perigran
