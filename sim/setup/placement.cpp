#include "setup/placement.h"

#include <algorithm>
#include <cmath>

#include "contact/contact_forces.h"
#include "contact/spring_dashpot.h"
#include "neighbor/cell_list.h"
#include "setup/random.h"

namespace perigran {

namespace {

void wrap_z(ParticleState& s, double L) {
  for (std::int64_t i = 0; i < s.size(); ++i) {
    double& z = s.position(2, i);
    while (z >= L) z -= L, ++s.image[i];
    while (z < 0) z += L, --s.image[i];
  }
}

} // namespace

void reset_velocities(const Scene& scene, ParticleState& state) {
  state.velocity.setZero();
  // The wave sin(2π(ct + z)/λ) travels toward −z.
  if (scene.run.initial == InitialCondition::Comoving) state.velocity.row(2).setConstant(-scene.derived.c);
}

Placement place_spheres(const Scene& scene) {
  const double L = scene.tube.length, d = scene.particles.diameter;
  WallLattice wall(scene); // frozen at t = 0
  Placement out{ParticleState(scene.derived.N)};
  ParticleState& s = out.state;
  SplitMix64 rng(scene.run.seed);

  const double r_free_max = wall.mean_radius() + std::fabs(wall.amplitude()) - d;
  for (std::int64_t i = 0; i < s.size(); ++i) {
    double z = 0, r_free = 0;
    // Rejection sampling of z with weight r_free(z)²; r_free_max > 0 because w > 0 keeps part of
    // the tube wider than a sphere.
    for (int attempt = 0;; ++attempt) {
      z = L * rng.uniform();
      r_free = wall.radius_formula(0.0, z) - d;
      if (r_free > 0 && rng.uniform() * r_free_max * r_free_max < r_free * r_free) break;
      if (attempt > 100000) { r_free = 0; break; } // cannot happen for a valid scene; stay on axis
    }
    const double radius = r_free * std::sqrt(rng.uniform());
    const double theta = 2 * M_PI * rng.uniform();
    s.position.col(i) << radius * std::cos(theta), radius * std::sin(theta), z;
  }

  SpringDashpot elastic{scene.contact.k, 0.0, d};
  SlabCellList cells(L, d);
  ContactStats stats;
  const double alpha = 0.1, max_move = 0.05 * d;
  int it = 0;
  for (;; ++it) {
    compute_contact_forces(s, wall, cells, elastic, L, stats);
    if (stats.max_overlap < scene.setup.relax_tolerance) { out.converged = true; break; }
    if (it >= scene.setup.relax_iterations) break;
    for (std::int64_t i = 0; i < s.size(); ++i) {
      Eigen::Vector3d move = alpha * s.force.col(i);
      const double len = move.norm();
      if (len > max_move) move *= max_move / len;
      s.position.col(i) += move;
    }
    wrap_z(s, L);
  }
  out.iterations = it;
  out.max_overlap = stats.max_overlap;
  s.force.setZero();
  reset_velocities(scene, s);
  return out;
}

} // namespace perigran
