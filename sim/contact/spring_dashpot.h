// The paper's normal contact law (Eqs. for f_el and f_vis), a stateless evaluator.
//
//   f_ij = k ξ Θ(ξ) n − η (v_ij · n) Θ(ξ) n,   ξ = σ_ij − |r_ij|,  n = r_ij / |r_ij|,
//   r_ij = r_i − r_j,  v_ij = v_i − v_j,  σ_ij = (d_i + d_j)/2  (= d for the paper's spheres),
//
// force on i from j. For two free spheres of mass m the overlap obeys ξ'' + (2η/m) ξ' + (2k/m) ξ = 0,
// whence the restitution e = exp(−πη / √(2mk − η²)) (m = k = 1: e ≈ 0.988 at η = 5.48e-3).
#pragma once
#include <cmath>
#include <cstdint>

#include "sim/state/particle_state.h"

namespace perigran {

// Normal spring–dashpot force along n for overlap xi and normal approach velocity vn = v_ij·n;
// writes the vector force (magnitude · dx/r) and returns the normal force magnitude.
inline double normal_force(double k, double eta, const double dx[3], double inv_r, double xi,
                           double vn, double f[3]) {
  const double magnitude = k * xi - eta * vn;
  const double scale = magnitude * inv_r;
  f[0] = scale * dx[0];
  f[1] = scale * dx[1];
  f[2] = scale * dx[2];
  return magnitude;
}

struct SpringDashpot {
  double k = 1.0;
  double eta = 5.48e-3;
  // contact.wall_damping: 1 ("relative", the paper's v_ij) damps the velocity relative to the
  // moving wall sphere; 0 ("sphere") damps the sphere's own velocity, as a code that forgot the
  // wall's motion would (a sensitivity study, docs/sensitivity.md).
  double wall_velocity_share = 1.0;
  const double* velocity = nullptr; // bound to the state before each evaluation

  void bind(ParticleState& s) { velocity = s.velocity.data(); }
  void end_evaluation() {}

  // Mobile pair (i, j): dx = r_i − r_j (minimum image), r2 = |dx|² < σ². Returns ξ.
  double mobile(std::int64_t i, std::int64_t j, const double dx[3], double r2, double sigma,
                double f[3]) const {
    const double* vi = velocity + 3 * i;
    const double* vj = velocity + 3 * j;
    const double dv[3] = {vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]};
    return evaluate(dx, dv, r2, sigma, f);
  }
  // Sphere i against a wall element moving with velocity v_wall.
  double wall(std::int64_t i, std::int64_t /*wall_key*/, const double dx[3], double r2, double sigma,
              const double v_wall[3], double f[3]) const {
    const double* vi = velocity + 3 * i;
    const double u = wall_velocity_share;
    const double dv[3] = {vi[0] - u * v_wall[0], vi[1] - u * v_wall[1], vi[2] - u * v_wall[2]};
    return evaluate(dx, dv, r2, sigma, f);
  }
  // The formula itself, for a given relative velocity.
  double evaluate(const double dx[3], const double dv[3], double r2, double sigma, double f[3]) const {
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double xi = sigma - r;
    const double vn = (dv[0] * dx[0] + dv[1] * dx[1] + dv[2] * dx[2]) * inv_r;
    normal_force(k, eta, dx, inv_r, xi, vn, f);
    return xi;
  }
};

} // namespace perigran
