#include "sim/setup/placement.h"

#include <algorithm>
#include <cmath>

#include "sim/contact/contact_forces.h"
#include "sim/contact/spring_dashpot.h"
#include "sim/neighbor/cell_list.h"
#include "sim/setup/random.h"
#include "sim/wall/wall_model.h"

namespace perigran {

void reset_velocities(const Scene& scene, ParticleState& state) {
  state.velocity.setZero();
  if (state.rotates()) state.angular_velocity.setZero();
  // The wave sin(2π(ct + z)/λ) travels toward −z.
  if (scene.run.initial == InitialCondition::Comoving)
    state.velocity.row(2).setConstant(-scene.derived.c);
}

namespace {

// Steepest descent on the elastic energy (η = 0, velocities zero) with the wall frozen at t = 0.
template <class Sizes, class Wall>
void relax(const Scene& scene, const Wall& wall, Sizes sizes, Placement& out) {
  ParticleState& s = out.state;
  const double L = scene.tube.length, d = scene.particles.diameter;
  SpringDashpot elastic{scene.contact.k, 0.0};
  NeighborScratch neighbors(L, scene.derived.max_diameter);
  ContactStats stats;
  const double alpha = 0.1, max_move = 0.05 * d;
  int it = 0;
  for (;; ++it) {
    compute_contact_forces(s, wall, neighbors, elastic, sizes, L, stats);
    if (stats.max_overlap < scene.setup.relax_tolerance) {
      out.converged = true;
      break;
    }
    if (it >= scene.setup.relax_iterations) break;
    for (std::int64_t i = 0; i < s.size(); ++i) {
      Eigen::Vector3d move = alpha * s.force.col(i);
      const double len = move.norm();
      if (len > max_move) move *= max_move / len;
      s.position.col(i) += move;
    }
    wrap_periodic(s, L);
  }
  out.iterations = it;
  out.max_overlap = stats.max_overlap;
}

} // namespace

Placement place_spheres(const Scene& scene) {
  const double L = scene.tube.length, d = scene.particles.diameter;
  Placement out{ParticleState(scene.derived.N)};
  ParticleState& s = out.state;
  SplitMix64 rng(scene.run.seed);
  const bool poly = scene.particles.distribution == SizeDistribution::Uniform;
  if (poly) {
    // Diameters first, from the same seed: d_i uniform in [d_min, d_max], m_i = m (d_i/d)³.
    const double d0 = scene.particles.diameter_min, d1 = scene.particles.diameter_max;
    for (std::int64_t i = 0; i < s.size(); ++i) {
      s.diameter[i] = d0 + (d1 - d0) * rng.uniform();
      s.mass[i] = scene.particles.mass * std::pow(s.diameter[i] / d, 3);
    }
  }

  // The envelope of the wall at t = 0, whatever the wall model (Scene::wall_centre_radius).
  const double r_free_max =
      (scene.tube.a + scene.tube.wall_diameter / 2) + std::fabs(scene.derived.b) - 0.5 * d;
  for (std::int64_t i = 0; i < s.size(); ++i) {
    // r_free(z) = r(0; z) − (d_i + d)/2: the largest distance from the axis that clears the wall
    // spheres. z is drawn with weight r_free(z)² by rejection; w > 0 keeps part of the tube wider
    // than a sphere.
    const double clearance = 0.5 * (s.diameter[i] + scene.tube.wall_diameter);
    double z = 0, r_free = 0;
    for (int attempt = 0;; ++attempt) {
      z = L * rng.uniform();
      r_free = scene.wall_centre_radius(0.0, z) - clearance;
      if (r_free > 0 && rng.uniform() * r_free_max * r_free_max < r_free * r_free) break;
      if (attempt > 100000) {
        r_free = 0; // cannot happen for a valid scene; stay on the axis
        break;
      }
    }
    const double radius = r_free * std::sqrt(rng.uniform());
    const double theta = 2 * M_PI * rng.uniform();
    s.position.col(i) << radius * std::cos(theta), radius * std::sin(theta), z;
  }

  Wall wall = make_wall(scene); // frozen at t = 0
  visit_wall(wall, [&](auto& model) {
    model.update(0.0);
    if (poly)
      relax(scene, model, PerSphereSizes{}, out);
    else
      relax(scene, model, UniformSizes{d}, out);
  });
  s.force.setZero();
  reset_velocities(scene, s);
  return out;
}

} // namespace perigran
