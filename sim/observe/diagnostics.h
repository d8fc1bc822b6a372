// Diagnostics read from the state. Fluxes are reported along the direction the wave travels:
// the paper's wall r(t; z) = (a + d/2) + b sin(2π(ct + z)/λ) moves toward −z, so
//   J(t) = (1/L) Σ_i p_i · ŝ,   ŝ = −ẑ   (Eq. flow rate, with m = 1),
// and a plug moving with the wall has J = J̃ = N c / L.
#pragma once
#include <cstdint>

#include "sim/scene/scene.h"
#include "sim/state/particle_state.h"

namespace perigran {

// Unit vector of the wave's travel along z (−1: toward −z).
inline constexpr double kWaveDirection = -1.0;

// The sums below run sphere by sphere in index order, one accumulator each (the order Eigen's
// reductions took for these strided rows, so the values are those of earlier versions, bit for
// bit).

inline double flux(const Scene& scene, const ParticleState& s) {
  double p = 0;
  for (std::int64_t i = 0; i < s.size(); ++i)
    p = i == 0 ? s.velocity(2, 0) * s.mass[0] : p + s.velocity(2, i) * s.mass[i];
  return kWaveDirection * p / scene.tube.length;
}

// Rotational kinetic energy, I = m d²/10.
inline double rotational_kinetic_energy(const ParticleState& s) {
  return 0.5 *
         s.angular_velocity.colwise()
             .squaredNorm()
             .cwiseProduct(s.mass.transpose())
             .cwiseProduct(s.diameter.cwiseAbs2().transpose())
             .sum() *
         0.1;
}

struct FluxAndEnergy {
  double J, kinetic_energy;
};

// J and the kinetic energy (translational plus, with friction, rotational) in one pass over the
// velocities: what flux() and kinetic_energy() give, for the time series' row of every step.
inline FluxAndEnergy flux_and_kinetic_energy(const Scene& scene, const ParticleState& s) {
  double p = 0, e = 0;
  for (std::int64_t i = 0; i < s.size(); ++i) {
    const double vx = s.velocity(0, i), vy = s.velocity(1, i), vz = s.velocity(2, i);
    const double m = s.mass[i], v2 = vx * vx + vy * vy + vz * vz;
    p = i == 0 ? vz * m : p + vz * m;
    e = i == 0 ? v2 * m : e + v2 * m;
  }
  double energy = 0.5 * e;
  if (s.rotates()) energy += rotational_kinetic_energy(s);
  return {kWaveDirection * p / scene.tube.length, energy};
}

inline double kinetic_energy(const Scene& scene, const ParticleState& s) {
  return flux_and_kinetic_energy(scene, s).kinetic_energy;
}

} // namespace perigran
