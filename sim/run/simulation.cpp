#include "sim/run/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/contact/contact_forces.h"
#include "sim/contact/spring_dashpot.h"
#include "sim/integrate/integrators.h"
#include "sim/setup/placement.h"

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
    setup_notes_.push_back("placed " + std::to_string(state_.size()) +
                           " spheres; relaxation took " + std::to_string(placement.iterations) +
                           " iterations");
  prepare();
}

Simulation::Simulation(const Scene& scene, ParticleState initial)
    : scene_(scene), wall_(scene), cells_(scene.tube.length, scene.particles.diameter),
      state_(std::move(initial)) {
  prepare();
}

template <class Integrator, class Law, class Sizes, class Wall, bool kGravity, bool kMasses>
void Simulation::bind_kernel(Integrator integrator, Law* law, Sizes sizes, Wall* wall) {
  const double dt = scene_.run.dt, L = scene_.tube.length;
  const Eigen::Vector3d g(scene_.effects.gravity[0], scene_.effects.gravity[1],
                          scene_.effects.gravity[2]);
  auto evaluate = [this, law, sizes, wall, L, g](ParticleState& s) {
    wrap_periodic(s, L);
    wall->update(s.time);
    compute_contact_forces(s, *wall, cells_, *law, sizes, L, stats_);
    if constexpr (kMasses) s.force.array().rowwise() /= s.mass.transpose().array();
    if constexpr (kGravity) s.force.colwise() += g;
  };
  const bool rotates = state_.rotates();
  step_impl_ = [this, integrator, evaluate, dt, rotates]() mutable {
    integrator(state_, dt, evaluate);
    if (rotates) {
      // ω' = ω + dt τ / I, I = m d²/10 for a solid sphere (only with friction).
      for (std::int64_t i = 0; i < state_.size(); ++i)
        state_.angular_velocity.col(i) +=
            dt * state_.torque.col(i) /
            (0.1 * state_.mass[i] * state_.diameter[i] * state_.diameter[i]);
    }
    wrap_periodic(state_, scene_.tube.length);
  };
  evaluate(state_); // forces of the initial state (Verlet needs F(x0); observers see step 0)
}

void Simulation::prepare() {
  const Scene& sc = scene_;
  const bool friction = sc.effects.friction;
  const bool poly = sc.particles.distribution == SizeDistribution::Uniform;
  if (friction && !state_.rotates()) {
    state_.angular_velocity = Eigen::Matrix3Xd::Zero(3, state_.size());
    state_.torque = Eigen::Matrix3Xd::Zero(3, state_.size());
  }
  cells_ = SlabCellList(sc.tube.length, sc.derived.max_diameter);
  if (sc.effects.wall == WallModel::Smooth) smooth_wall_ = std::make_unique<SmoothWall>(sc);
  if (friction)
    friction_ = std::make_unique<FrictionalSpringDashpot>(
        sc.contact.k, sc.contact.eta, sc.contact.k_t, sc.contact.eta_t, sc.contact.mu, sc.run.dt,
        state_.size() + wall_.size() + 1);
  else
    normal_ = std::make_unique<SpringDashpot>(
        SpringDashpot{sc.contact.k, sc.contact.eta,
                      sc.contact.wall_damping == WallDamping::Relative ? 1.0 : 0.0});

  // One instantiation of the loop per combination of the declared effects, chosen here once.
  auto with_integrator = [&](auto next) {
    switch (sc.run.integrator) {
    case Integrator::ExplicitEuler:
      next(ExplicitEulerStep{});
      break;
    case Integrator::SemiImplicitEuler:
      next(SemiImplicitEulerStep{});
      break;
    case Integrator::VelocityVerlet:
      next(VelocityVerletStep{});
      break;
    }
  };
  with_integrator([&](auto integrator) {
    auto with_law = [&](auto next) {
      if (friction_)
        next(friction_.get());
      else
        next(normal_.get());
    };
    with_law([&](auto* law) {
      auto with_wall = [&](auto next) {
        if (smooth_wall_)
          next(smooth_wall_.get());
        else
          next(&wall_);
      };
      with_wall([&](auto* wall) {
        const bool gravity = sc.effects.has_gravity();
        using I = decltype(integrator);
        using Law = std::remove_pointer_t<decltype(law)>;
        using Wall = std::remove_pointer_t<decltype(wall)>;
        if (poly) {
          if (gravity)
            bind_kernel<I, Law, PerSphereSizes, Wall, true, true>(integrator, law, {}, wall);
          else
            bind_kernel<I, Law, PerSphereSizes, Wall, false, true>(integrator, law, {}, wall);
        } else {
          const UniformSizes sizes{sc.particles.diameter};
          if (gravity)
            bind_kernel<I, Law, UniformSizes, Wall, true, false>(integrator, law, sizes, wall);
          else
            bind_kernel<I, Law, UniformSizes, Wall, false, false>(integrator, law, sizes, wall);
        }
      });
    });
  });
  wall_.update(state_.time);
}

GuardTrip Simulation::check_guards(bool check_escape) const {
  const ParticleState& s = state_;
  GuardTrip trip;
  // NaN or Inf anywhere shows in the sum (cheap: one pass over 6N numbers).
  if (!std::isfinite(s.position.sum() + s.velocity.sum())) {
    for (std::int64_t i = 0; i < s.size(); ++i)
      if (!s.position.col(i).allFinite() || !s.velocity.col(i).allFinite())
        return {s.step, i,
                "sphere " + std::to_string(i) + " has a non-finite position or velocity"};
  }
  if (stats_.max_overlap_share > scene_.guards.max_overlap) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer,
                  "an overlap of %.4f of the contact distance exceeds guards.max_overlap = %.4f",
                  stats_.max_overlap_share, scene_.guards.max_overlap);
    return {s.step, -1, buffer};
  }
  if (check_escape && scene_.guards.stop_on_escape) {
    // Beyond the wall: the centre is farther from the axis than the wall spheres' centres
    // (lattice) or than the surface (smooth, d/2 inside them). The wall radius at z is
    // interpolated between layers (to within b (2π/λ)² l_z²/8 ≈ 0.002 d): no trigonometry.
    const double inset = smooth_wall_ ? 0.5 * scene_.particles.diameter : 0.0;
    const double inv_dz = 1.0 / wall_.layer_spacing();
    const double r_min = wall_.mean_radius() - std::fabs(wall_.amplitude()) - inset;
    for (std::int64_t i = 0; i < s.size(); ++i) {
      const double r2 = s.position(0, i) * s.position(0, i) + s.position(1, i) * s.position(1, i);
      if (r2 < r_min * r_min) continue; // inside the narrowest point: the common case
      const double z = s.position(2, i);
      const double u = z * inv_dz;
      const int k = std::clamp(static_cast<int>(std::floor(u)), 0, wall_.layers() - 1);
      const int k1 = k + 1 == wall_.layers() ? 0 : k + 1;
      const double f = u - k;
      const double limit = (1 - f) * wall_.layer_radius(k) + f * wall_.layer_radius(k1) - inset;
      const double r = std::sqrt(r2);
      if (r > limit) {
        char buffer[200];
        std::snprintf(buffer, sizeof buffer,
                      "sphere %lld left the tube: its centre is %.4f from the axis at z = %.4f, "
                      "beyond the wall at %.4f",
                      static_cast<long long>(i), r, z, limit);
        return {s.step, i, buffer};
      }
    }
  }
  return trip;
}

void Simulation::resume_from(const ParticleState& saved, const ContactStats& stats) {
  state_.force = saved.force;
  if (state_.rotates() && saved.rotates()) state_.torque = saved.torque;
  stats_ = stats;
  observed_initial_ = true;
  wall_.update(state_.time);
}

void Simulation::attach(std::shared_ptr<Observer> observer, Schedule schedule) {
  if (observer->may_stop()) stoppers_.push_back(observer.get());
  observers_.emplace_back(std::move(observer), schedule);
}

bool Simulation::stop_requested() {
  for (const Observer* o : stoppers_)
    if (o->stop_requested()) {
      if (stop_reason_.empty()) stop_reason_ = o->stop_reason();
      return true;
    }
  return false;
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

GuardTrip Simulation::run(std::int64_t steps,
                          const std::function<bool(const ParticleState&)>& progress,
                          std::int64_t progress_every) {
  if (!observed_initial_) {
    observed_initial_ = true;
    notify(true);
  }
  last_flush_ = std::chrono::steady_clock::now();
  const auto flush_interval = std::chrono::duration<double>(scene_.output.flush_seconds);
  for (std::int64_t n = 0; n < steps; ++n) {
    step_impl_();
    const bool escape_due = state_.step % scene_.guards.escape_check_every == 0;
    if (escape_due) wall_.update(state_.time); // the guard reads the layer radii
    if (GuardTrip trip = check_guards(escape_due)) {
      notify(true); // observers record the state that tripped the guard
      return trip;
    }
    notify(false);
    if ((n + 1) % 256 == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_flush_ >= flush_interval) {
        flush_observers();
        last_flush_ = now;
      }
    }
    if (!stoppers_.empty() && stop_requested()) break; // an observer's question is answered
    if (progress && (n + 1) % progress_every == 0 && !progress(state_)) break;
  }
  return {};
}

void Simulation::flush_observers() {
  for (auto& entry : observers_)
    entry.first->flush();
}

void Simulation::finish_observers() {
  wall_.update(state_.time);
  const Snapshot snap = snapshot();
  for (auto& entry : observers_)
    entry.first->finish(snap);
}

} // namespace perigran
