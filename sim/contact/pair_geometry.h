// What the neighbour loop knows about one touching pair before any law is asked, computed once:
//
//   dx = r_i − r_j (minimum image; for a wall element r_j is its centre or the surface point),
//   r = |dx|,  n = dx / r,  ξ = σ − r > 0,
//   dv = v_i − v_j (for a wall element v_j is its velocity, times the law's wall_velocity_share),
//   v_n = dv · n, computed as (dv · dx)/r,
//   and, for laws with a tangential part, the relative velocity of the contact points
//   v_c = dv − (a_i ω_i + a_j ω_j) × n and its tangential part v_t = v_c − (v_c · n) n,
//   with the lever arms a = d/2 (0 for a wall element, which does not rotate).
//
// A contact law is a pure function of this struct (and, for friction, of its own spring, which
// the simulation owns and hands over): it returns the force on i and the torques (evaluate), and
// the elastic energy stored in the contact (energy).
#pragma once
#include <cstdint>

namespace perigran {

struct PairGeometry {
  double dx[3];
  double r, inv_r, xi, sigma;
  double n[3];
  double dv[3]; // only for laws with kTangential
  double v_n;
  double v_t[3];       // only for laws with kTangential
  double arm_i, arm_j; // lever arms d/2 (arm_j = 0 for a wall element)
  // How many of the law's springs and dashpots the contact stands for (1, except for a smooth
  // wall matched to the lattice it replaces: see SmoothWall::weigh), and the matching factor of
  // the spring's energy ½ k ξ².
  double spring_weight = 1, dashpot_weight = 1, energy_weight = 1;
};

// What a law returns for one contact: the force on i (−force on j) and its signed magnitude along
// n (friction's Coulomb cap reads it). Tangential laws (kTangential) also set the torques on i and
// j; central laws leave them unset, and the loop never reads them. The energy stored in a contact
// is the law's energy(g) (or energy(g, spring)), kept out of evaluate() so that the force loop,
// which never needs it, does not compute it.
struct ContactResult {
  double force[3];
  double normal_force;
  double torque_i[3];
  double torque_j[3];
};

} // namespace perigran
