// Time integrators, each a step function over a force callback force(state) that evaluates the
// contact forces at the state's positions, velocities and time (the wall follows state.time).
//
//   explicit Euler        x' = x + dt v,         v' = v + dt F(x, v)/m        (super-elastic here)
//   semi-implicit Euler   v' = v + dt F(x, v)/m, x' = x + dt v'               (the default)
//   velocity Verlet       v½ = v + dt/2 F/m, x' = x + dt v½, F' = F(x', v½ + dt/2 F/m),
//                         v' = v½ + dt/2 F'/m   (the damping sees a predicted velocity)
//
// m = 1 (units of the sphere mass). Wrapping into the periodic cell is done by the caller.
#pragma once
#include "sim/state/particle_state.h"

namespace perigran {

struct ExplicitEulerStep {
  template <class Force> void operator()(ParticleState& s, double dt, Force&& force) const {
    force(s);
    s.position += dt * s.velocity;
    s.velocity += dt * s.force;
    s.time += dt;
    ++s.step;
  }
};

struct SemiImplicitEulerStep {
  template <class Force> void operator()(ParticleState& s, double dt, Force&& force) const {
    force(s);
    s.velocity += dt * s.force;
    s.position += dt * s.velocity;
    s.time += dt;
    ++s.step;
  }
};

// Velocity Verlet keeps the force of the previous step: state.force must hold F(x, v) at entry
// (the Simulation evaluates it once before the first step).
struct VelocityVerletStep {
  template <class Force> void operator()(ParticleState& s, double dt, Force&& force) const {
    s.velocity += (0.5 * dt) * s.force;  // v½
    s.position += dt * s.velocity;
    s.time += dt;
    ++s.step;
    half_kick = (0.5 * dt) * s.force;
    s.velocity += half_kick; // predicted v' for the dashpot
    force(s);
    s.velocity -= half_kick;
    s.velocity += (0.5 * dt) * s.force;
  }
  mutable Eigen::Matrix3Xd half_kick; // scratch, kept to avoid an allocation per step
};

} // namespace perigran
