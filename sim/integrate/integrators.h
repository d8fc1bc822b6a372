// Time integrators, each a step function over a force callback force(state) that evaluates the
// contact forces (and, for rotating spheres, the torques) at the state's positions, velocities and
// time (the wall follows state.time).
//
//   explicit Euler        x' = x + dt v,         v' = v + dt F(x, v)/m        (super-elastic here)
//   semi-implicit Euler   v' = v + dt F(x, v)/m, x' = x + dt v'               (the default)
//   velocity Verlet       v½ = v + dt/2 F/m, x' = x + dt v½, F' = F(x', v½ + dt/2 F/m),
//                         v' = v½ + dt/2 F'/m   (the damping sees a predicted velocity)
//
// Rotation (only with friction, state.rotates()) follows the same scheme with ω, τ and the moment
// of inertia I = m d²/10 of a solid sphere: ω' = ω + dt τ/I after the translation for the Euler
// schemes, and half kicks around the force evaluation for velocity Verlet (second order in dt).
// state.force holds F/m already (the Simulation divides by the masses). Wrapping into the periodic
// cell is done by the caller.
#pragma once
#include "sim/state/particle_state.h"

namespace perigran {

// ω += h τ / I for every sphere.
inline void kick_rotation(ParticleState& s, double h) {
  for (std::int64_t i = 0; i < s.size(); ++i)
    s.angular_velocity.col(i) += h * s.torque.col(i) / moment_of_inertia(s.mass[i], s.diameter[i]);
}

// The two Euler schemes from F(x, v) at the start of the step: explicit Euler moves x with the old
// v (x += dt v, then v += dt F), semi-implicit (symplectic) Euler with the new one (v += dt F,
// then x += dt v).
template <bool kNewVelocityMovesX> struct EulerStep {
  template <class Force> void operator()(ParticleState& s, double dt, Force&& force) const {
    force(s);
    if constexpr (kNewVelocityMovesX) {
      s.velocity += dt * s.force;
      s.position += dt * s.velocity;
    } else {
      s.position += dt * s.velocity;
      s.velocity += dt * s.force;
    }
    s.time += dt;
    ++s.step;
    if (s.rotates()) kick_rotation(s, dt);
  }
};
using ExplicitEulerStep = EulerStep<false>;
using SemiImplicitEulerStep = EulerStep<true>;

// Velocity Verlet keeps the force of the previous step: state.force (and state.torque) must hold
// F(x, v) at entry (the Simulation evaluates it once before the first step).
struct VelocityVerletStep {
  template <class Force> void operator()(ParticleState& s, double dt, Force&& force) const {
    const bool rotates = s.rotates();
    s.velocity += (0.5 * dt) * s.force; // v½
    if (rotates) kick_rotation(s, 0.5 * dt);
    s.position += dt * s.velocity;
    s.time += dt;
    ++s.step;
    half_kick = (0.5 * dt) * s.force;
    s.velocity += half_kick; // predicted v' for the dashpot
    if (rotates) {
      spin_half = s.angular_velocity;
      kick_rotation(s, 0.5 * dt); // predicted ω' for the tangential dashpot
    }
    force(s);
    s.velocity -= half_kick;
    s.velocity += (0.5 * dt) * s.force;
    if (rotates) {
      s.angular_velocity = spin_half;
      kick_rotation(s, 0.5 * dt);
    }
  }
  mutable Eigen::Matrix3Xd half_kick; // scratch, kept to avoid an allocation per step
  mutable Eigen::Matrix3Xd spin_half;
};

} // namespace perigran
