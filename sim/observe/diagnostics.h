// Diagnostics read from the state. Fluxes are reported along the direction the wave travels:
// the paper's wall r(t; z) = (a + d/2) + b sin(2π(ct + z)/λ) moves toward −z, so
//   J(t) = (1/L) Σ_i p_i · ŝ,   ŝ = −ẑ   (Eq. flow rate, with m = 1),
// and a plug moving with the wall has J = J̃ = N c / L.
#pragma once
#include "sim/scene/scene.h"
#include "sim/state/particle_state.h"

namespace perigran {

// Unit vector of the wave's travel along z (−1: toward −z).
inline constexpr double kWaveDirection = -1.0;

inline double flux(const Scene& scene, const ParticleState& s) {
  return kWaveDirection * s.velocity.row(2).dot(s.mass.transpose()) / scene.tube.length;
}

// Translational plus, with friction, rotational kinetic energy (I = m d²/10).
inline double kinetic_energy(const Scene& scene, const ParticleState& s) {
  (void)scene;
  double energy = 0.5 * s.velocity.colwise().squaredNorm().dot(s.mass.transpose());
  if (s.rotates())
    energy += 0.5 *
              s.angular_velocity.colwise()
                  .squaredNorm()
                  .cwiseProduct(s.mass.transpose())
                  .cwiseProduct(s.diameter.cwiseAbs2().transpose())
                  .sum() *
              0.1;
  return energy;
}

} // namespace perigran
