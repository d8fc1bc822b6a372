// The Hertz–Kuwabara–Kono normal contact law, a pure evaluator (contact.law = "hertz"):
//
//   f_ij = [k ξ^{3/2} − η ξ^{1/2} (v_ij · n)] Θ(ξ) n,   ξ = σ_ij − |r_ij|,  n = r_ij / |r_ij|,
//
// with r_ij, v_ij and σ_ij as for the paper's law (spring_dashpot.h). The elastic part is Hertz's
// force between elastic spheres (k = (4/3) E* √R*); the dashpot grows with the contact's radius
// (Kuwabara & Kono 1987), so that, unlike the linear law's, the restitution depends on the impact
// speed: it falls slowly as the speed grows. tests/sim/hertz_test.cpp compares the engine's with
// a direct integration of (m/2) ξ'' = −k ξ^{3/2} − η ξ^{1/2} ξ' for two free spheres of mass m.
// Elastic energy U = (2/5) k ξ^{5/2}, so f · n = −dU/d|r| = k ξ^{3/2} for η = 0.
// The smooth wall's weights (SmoothWall::weigh) are derived for the linear law, so this law runs
// against the lattice wall only (kMatchedToSmoothWall).
#pragma once
#include <cmath>

#include "sim/contact/pair_geometry.h"

namespace perigran {

struct Hertz {
  double k = 1.0;
  double eta = 5.48e-3;
  double wall_velocity_share = 1.0; // as SpringDashpot's (contact.wall_damping)

  static constexpr bool kTangential = false;
  static constexpr bool kHistory = false;
  static constexpr bool kMatchedToSmoothWall = false;

  ContactResult evaluate(const PairGeometry& g) const {
    ContactResult out;
    const double root = std::sqrt(g.xi);
    const double magnitude =
        g.spring_weight * k * g.xi * root - g.dashpot_weight * eta * root * g.v_n;
    const double scale = magnitude * g.inv_r;
    out.force[0] = scale * g.dx[0];
    out.force[1] = scale * g.dx[1];
    out.force[2] = scale * g.dx[2];
    out.normal_force = magnitude;
    return out;
  }
  // U = (2/5) k ξ^{5/2}.
  double energy(const PairGeometry& g) const {
    return 0.4 * g.energy_weight * k * g.xi * g.xi * std::sqrt(g.xi);
  }
};

} // namespace perigran
