// The paper's normal contact law (Eqs. for f_el and f_vis), a pure evaluator.
//
//   f_ij = k ξ Θ(ξ) n − η (v_ij · n) Θ(ξ) n,   ξ = σ_ij − |r_ij|,  n = r_ij / |r_ij|,
//   r_ij = r_i − r_j,  v_ij = v_i − v_j,  σ_ij = (d_i + d_j)/2  (= d for the paper's spheres),
//
// force on i from j; elastic energy U = k ξ²/2, so f · n = −dU/d|r| = k ξ for η = 0. For two free
// spheres of mass m the overlap obeys ξ'' + (2η/m) ξ' + (2k/m) ξ = 0, whence the restitution
// e = exp(−πη / √(2mk − η²)) (m = k = 1: e ≈ 0.988 at η = 5.48e-3). A contact that stands for
// several springs and dashpots (g.spring_weight, g.dashpot_weight: the smooth wall) scales each.
#pragma once
#include "sim/contact/pair_geometry.h"

namespace perigran {

struct SpringDashpot {
  double k = 1.0;
  double eta = 5.48e-3;
  // contact.wall_damping: 1 ("relative", the paper's v_ij) damps the velocity relative to the
  // moving wall element; 0 ("sphere") damps the sphere's own velocity, as a code that forgot the
  // wall's motion would (a sensitivity study, docs/sensitivity.md). The loop applies it to dv.
  double wall_velocity_share = 1.0;

  static constexpr bool kTangential = false;         // needs no v_t and no rotation
  static constexpr bool kHistory = false;            // keeps nothing between steps
  static constexpr bool kMatchedToSmoothWall = true; // SmoothWall::weigh is derived for it

  ContactResult evaluate(const PairGeometry& g) const {
    ContactResult out; // central: no torques
    const double magnitude = g.spring_weight * k * g.xi - g.dashpot_weight * eta * g.v_n;
    const double scale = magnitude * g.inv_r; // force = magnitude n = (magnitude / r) dx
    out.force[0] = scale * g.dx[0];
    out.force[1] = scale * g.dx[1];
    out.force[2] = scale * g.dx[2];
    out.normal_force = magnitude;
    return out;
  }
  // U = k ξ²/2 (the dashpot stores nothing).
  double energy(const PairGeometry& g) const { return 0.5 * g.energy_weight * k * g.xi * g.xi; }
};

} // namespace perigran
