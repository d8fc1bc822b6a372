// Diagnostics read from the state. Fluxes are reported along the direction the wave travels:
// the paper's wall r(t; z) = (a + d/2) + b sin(2π(ct + z)/λ) moves toward −z, so
//   J(t) = (1/L) Σ_i p_i · ŝ,   ŝ = −ẑ   (Eq. flow rate, with m = 1),
// and a plug moving with the wall has J = J̃ = N c / L.
#pragma once
#include <cstdint>

#include "sim/scene/scene.h"
#include "sim/state/particle_state.h"
#include "sim/wave_direction.h"

namespace perigran {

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
// velocities, for the time series' row of every step and everything else that reads J. Each sum
// is kept in 8 partial sums, sphere i in sum i mod 8, added at the end as
// ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7)): the order is written out, so every build on
// every machine gives the same bits, and the partial sums are independent, so they run side by
// side (one running sum would wait for every addition before the next).
struct MomentumAndEnergySums {
  double p_z, m_v2; // Σ m_i v_z,i and Σ m_i |v_i|²
};
inline MomentumAndEnergySums momentum_and_energy_sums(const ParticleState& s) {
  constexpr int kLanes = 8;
  double p[kLanes] = {}, e[kLanes] = {};
  const double* v = s.velocity.data(); // (vx, vy, vz) of sphere i at v[3 i]
  const double* m = s.mass.data();
  const std::int64_t n = s.size();
  std::int64_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
#pragma omp simd
    for (int l = 0; l < kLanes; ++l) {
      const double* c = v + 3 * (i + l);
      const double v2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
      p[l] += c[2] * m[i + l];
      e[l] += v2 * m[i + l];
    }
  }
  for (int l = 0; i < n; ++i, ++l) {
    const double* c = v + 3 * i;
    const double v2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    p[l] += c[2] * m[i];
    e[l] += v2 * m[i];
  }
  auto total = [](const double* x) {
    return ((x[0] + x[1]) + (x[2] + x[3])) + ((x[4] + x[5]) + (x[6] + x[7]));
  };
  return {total(p), total(e)};
}

inline FluxAndEnergy flux_and_kinetic_energy(const Scene& scene, const ParticleState& s) {
  const MomentumAndEnergySums sums = momentum_and_energy_sums(s);
  double energy = 0.5 * sums.m_v2;
  if (s.rotates()) energy += rotational_kinetic_energy(s);
  return {kWaveDirection * sums.p_z / scene.tube.length, energy};
}

inline double flux(const Scene& scene, const ParticleState& s) {
  return kWaveDirection * momentum_and_energy_sums(s).p_z / scene.tube.length;
}

inline double kinetic_energy(const Scene& scene, const ParticleState& s) {
  return flux_and_kinetic_energy(scene, s).kinetic_energy;
}

} // namespace perigran
