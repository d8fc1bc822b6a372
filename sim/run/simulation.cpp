#include "sim/run/simulation.h"

#include <iterator>
#include <type_traits>
#include <variant>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/contact/contact_forces.h"
#include "sim/setup/placement.h"

namespace perigran {

Simulation::Simulation(const Scene& scene)
    : scene_(scene), wall_(make_wall(scene)),
      neighbors_(scene.tube.length, scene.particles.diameter) {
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
    : scene_(scene), wall_(make_wall(scene)),
      neighbors_(scene.tube.length, scene.particles.diameter), state_(std::move(initial)) {
  prepare();
}

template <class Law, class Sizes, class Model>
void Simulation::bind_kernel(const Law* law, Sizes sizes, Model* wall) {
  const double L = scene_.tube.length;
  const Eigen::Vector3d g(scene_.effects.gravity[0], scene_.effects.gravity[1],
                          scene_.effects.gravity[2]);
  const bool gravity = scene_.effects.has_gravity();
  const bool masses = scene_.particles.distribution == SizeDistribution::Uniform; // m_i ≠ m
  // The neighbour loop of the widest vector target this CPU runs, chosen once for the run.
  const ForceKernel<Law, Sizes, Model> forces = force_kernel<Law, Sizes, Model>();
  evaluate_ = [this, forces, law, sizes, wall, L, g, gravity, masses](ParticleState& s) {
    wrap_periodic(s, L);
    wall->update(s.time);
    forces(s, *wall, neighbors_, *law, sizes, L, stats_, history_.get());
    if (masses) s.force.array().rowwise() /= s.mass.transpose().array();
    if (gravity) s.force.colwise() += g;
  };
  evaluate_(state_); // forces of the initial state (Verlet needs F(x0); observers see step 0)
}

static_assert(std::variant_size_v<NormalLaw> == std::size(kContactLawNames),
              "one normal law per name in kContactLawNames, in the same order");

void Simulation::prepare() {
  const Scene& sc = scene_;
  const bool friction = sc.effects.friction;
  const bool poly = sc.particles.distribution == SizeDistribution::Uniform;
  if (friction && !state_.rotates()) {
    state_.angular_velocity = Eigen::Matrix3Xd::Zero(3, state_.size());
    state_.torque = Eigen::Matrix3Xd::Zero(3, state_.size());
  }
  neighbors_ = NeighborScratch(sc.tube.length, sc.derived.max_diameter);
  const double share = sc.contact.wall_damping == WallDamping::Relative ? 1.0 : 0.0;
  normal_ = make_normal_law(sc.contact.law, sc.contact.k, sc.contact.eta, share);
  if (friction) {
    friction_ = FrictionLaw{SpringDashpot{sc.contact.k, sc.contact.eta, share}, sc.contact.k_t,
                            sc.contact.eta_t, sc.contact.mu, sc.run.dt};
    history_ = std::make_unique<ContactHistory>(state_.size() + sc.derived.N_wall + 1);
  }
  // One instantiation of the neighbour loop per law × sizes × wall model, chosen here once.
  visit_wall(wall_, [&](auto& wall) {
    auto with_sizes = [&](const auto* law) {
      if (poly)
        bind_kernel(law, PerSphereSizes{}, &wall);
      else
        bind_kernel(law, UniformSizes{sc.particles.diameter}, &wall);
    };
    if (friction)
      with_sizes(&friction_);
    else
      std::visit(
          [&](const auto& law) {
            using Law = std::decay_t<decltype(law)>;
            using Model = std::decay_t<decltype(wall)>;
            // Scene validation refuses the combination; this keeps a caller who built a Scene by
            // hand from running a law against weights that were not derived for it.
            if constexpr (std::is_same_v<Model, SmoothWall> && !Law::kMatchedToSmoothWall)
              throw std::invalid_argument("contact.law = \"" +
                                          std::string(to_string(sc.contact.law)) +
                                          "\" cannot run against the smooth wall");
            else
              with_sizes(&law);
          },
          normal_);
  });
  visit_wall(wall_, [&](auto& wall) { wall.update(state_.time); });
}

void Simulation::advance() {
  const double dt = scene_.run.dt;
  switch (scene_.run.integrator) {
  case Integrator::ExplicitEuler:
    ExplicitEulerStep{}(state_, dt, evaluate_);
    break;
  case Integrator::SemiImplicitEuler:
    SemiImplicitEulerStep{}(state_, dt, evaluate_);
    break;
  case Integrator::VelocityVerlet:
    verlet_(state_, dt, evaluate_);
    break;
  }
  wrap_periodic(state_, scene_.tube.length);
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
    // Beyond the wall: the wall model says where a centre has left the tube (escape_radius).
    visit_wall(wall_, [&](const auto& wall) {
      const double r_min = wall.escape_free_radius();
      for (std::int64_t i = 0; i < s.size() && !trip; ++i) {
        const double r2 = s.position(0, i) * s.position(0, i) + s.position(1, i) * s.position(1, i);
        if (r2 < r_min * r_min) continue; // inside the narrowest point: the common case
        const double z = s.position(2, i);
        const double limit = wall.escape_radius(z);
        const double r = std::sqrt(r2);
        if (r > limit) {
          char buffer[200];
          std::snprintf(buffer, sizeof buffer,
                        "sphere %lld left the tube: its centre is %.4f from the axis at z = %.4f, "
                        "beyond the wall at %.4f",
                        static_cast<long long>(i), r, z, limit);
          trip = {s.step, i, buffer};
        }
      }
    });
  }
  return trip;
}

void Simulation::save_checkpoint(CheckpointGroup& g) const {
  const ParticleState& s = state_;
  const auto n = static_cast<std::size_t>(s.size());
  g.put("time", s.time);
  g.put("step", s.step);
  g.put("contacts", stats_.contacts);
  g.put("max_overlap", stats_.max_overlap);
  g.put("max_overlap_share", stats_.max_overlap_share);
  g.put("position", s.position.data(), n, 3);
  g.put("velocity", s.velocity.data(), n, 3);
  g.put("force", s.force.data(), n, 3);
  g.put("image", s.image.data(), n);
  g.put("diameter", s.diameter.data(), n);
  g.put("mass", s.mass.data(), n);
  if (s.rotates()) {
    g.put("angular_velocity", s.angular_velocity.data(), n, 3);
    g.put("torque", s.torque.data(), n, 3);
  }
  if (history_) {
    std::vector<std::int64_t> keys, touched;
    std::vector<double> zeta;
    for (const auto& [key, spring] : history_->sorted()) {
      keys.push_back(key);
      touched.push_back(spring.touched);
      zeta.insert(zeta.end(), spring.zeta, spring.zeta + 3);
    }
    g.put("friction_evaluation", history_->evaluation());
    g.put("spring_key", keys.data(), keys.size());
    g.put("spring_touched", touched.data(), touched.size());
    g.put("spring_zeta", zeta.data(), keys.size(), 3);
  }
}

ParticleState Simulation::checkpointed_state(const CheckpointGroup& g) {
  const std::int64_t values = g.extent("position");
  if (values % 3 != 0) throw std::runtime_error(g.name() + "/position: not 3-vectors");
  const std::vector<double> position = g.get_doubles("position", values);
  const std::int64_t n = values / 3;
  ParticleState s(n);
  auto copy = [](const std::vector<double>& from, double* to) {
    std::copy(from.begin(), from.end(), to);
  };
  copy(position, s.position.data());
  copy(g.get_doubles("velocity", 3 * n), s.velocity.data());
  copy(g.get_doubles("force", 3 * n), s.force.data());
  const std::vector<std::int64_t> image = g.get_ints("image", n);
  std::copy(image.begin(), image.end(), s.image.data());
  copy(g.get_doubles("diameter", n), s.diameter.data());
  copy(g.get_doubles("mass", n), s.mass.data());
  if (g.has("angular_velocity")) {
    s.angular_velocity = Eigen::Matrix3Xd::Zero(3, n);
    s.torque = Eigen::Matrix3Xd::Zero(3, n);
    copy(g.get_doubles("angular_velocity", 3 * n), s.angular_velocity.data());
    copy(g.get_doubles("torque", 3 * n), s.torque.data());
  }
  s.time = g.get_double("time");
  s.step = g.get_int("step");
  if (!s.position.allFinite() || !s.velocity.allFinite())
    throw std::runtime_error(g.name() + ": non-finite positions or velocities");
  return s;
}

void Simulation::restore_checkpoint(const CheckpointGroup& g) {
  const ParticleState saved = checkpointed_state(g);
  if (saved.size() != state_.size())
    throw std::runtime_error(g.name() + ": another number of spheres");
  state_.force = saved.force;
  if (state_.rotates() && saved.rotates()) state_.torque = saved.torque;
  stats_.contacts = g.get_int("contacts");
  stats_.max_overlap = g.get_double("max_overlap");
  stats_.max_overlap_share = g.get_double("max_overlap_share");
  if (history_) {
    const std::vector<std::int64_t> keys = g.get_ints("spring_key");
    const auto count = static_cast<std::int64_t>(keys.size());
    const std::vector<std::int64_t> touched = g.get_ints("spring_touched", count);
    const std::vector<double> zeta = g.get_doubles("spring_zeta", 3 * count);
    std::vector<std::pair<std::int64_t, TangentialSpring>> springs;
    for (std::int64_t k = 0; k < count; ++k) {
      TangentialSpring spring;
      std::copy(&zeta[3 * k], &zeta[3 * k] + 3, spring.zeta);
      spring.touched = touched[k];
      springs.emplace_back(keys[k], spring);
    }
    history_->restore(springs, g.get_int("friction_evaluation"));
  }
  observed_initial_ = true;
  for (Attached& a : observers_)
    a.next_due = -1; // found again from the restored step
  visit_wall(wall_, [&](auto& wall) { wall.update(state_.time); });
}

void Simulation::attach(std::shared_ptr<Observer> observer, Schedule schedule) {
  if (observer->may_stop()) stoppers_.push_back(observer.get());
  observers_.push_back({std::move(observer), schedule});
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
  for (Attached& a : observers_) {
    if (initial) {
      if (state_.step < a.schedule.from_step || a.schedule.never()) continue;
    } else {
      // The step moves on by one between calls; after a jump (a restored checkpoint) the next
      // due step is found again from here.
      if (a.next_due < state_.step) a.next_due = a.schedule.next_due(state_.step - 1);
      if (state_.step != a.next_due) continue;
      a.next_due = a.schedule.next_due(state_.step);
    }
    a.observer->observe(snapshot()); // Snapshot::wall() brings the wall to the state's time
  }
}

void Simulation::step() {
  if (!observed_initial_) {
    observed_initial_ = true;
    notify(true);
  }
  advance();
  notify(false);
}

GuardTrip Simulation::run(std::int64_t steps,
                          const std::function<bool(const ParticleState&)>& progress,
                          std::int64_t progress_every) {
  if (!observed_initial_) {
    observed_initial_ = true;
    notify(true);
  }
  // The flush interval runs across calls: a run made of many calls (bench's alternating blocks)
  // flushes as often as one call would.
  if (last_flush_ == std::chrono::steady_clock::time_point{})
    last_flush_ = std::chrono::steady_clock::now();
  const auto flush_interval = std::chrono::duration<double>(scene_.output.flush_seconds);
  for (std::int64_t n = 0; n < steps; ++n) {
    advance();
    const bool escape_due = state_.step % scene_.guards.escape_check_every == 0;
    if (escape_due)
      visit_wall(wall_, [&](auto& wall) { wall.update(state_.time); }); // for the guard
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
  for (Attached& a : observers_)
    a.observer->flush();
}

void Simulation::finish_observers() {
  const Snapshot snap = snapshot();
  for (Attached& a : observers_)
    a.observer->finish(snap);
}

} // namespace perigran
