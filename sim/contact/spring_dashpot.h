// The paper's normal contact law (Eqs. for f_el and f_vis), a stateless evaluator.
//
//   f_ij = k ξ Θ(ξ) n − η (v_ij · n) Θ(ξ) n,   ξ = d − |r_ij|,  n = r_ij / |r_ij|,
//   r_ij = r_i − r_j,  v_ij = v_i − v_j,
//
// force on i from j. For two free spheres of mass m the overlap obeys ξ'' + (2η/m) ξ' + (2k/m) ξ = 0,
// whence the restitution e = exp(−πη / √(2mk − η²)) (m = k = 1: e ≈ 0.988 at η = 5.48e-3).
#pragma once
#include <cmath>

namespace perigran {

struct SpringDashpot {
  double k = 1.0;
  double eta = 5.48e-3;
  double diameter = 1.0;

  double cutoff_squared() const { return diameter * diameter; }

  // dx = r_ij, dv = v_ij, r2 = |r_ij|² < d². Writes the force on i; returns the overlap ξ.
  double operator()(const double dx[3], const double dv[3], double r2, double f[3]) const {
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double xi = diameter - r;
    const double vn = (dv[0] * dx[0] + dv[1] * dx[1] + dv[2] * dx[2]) * inv_r;
    const double magnitude = (k * xi - eta * vn) * inv_r; // times r_ij gives the vector force
    f[0] = magnitude * dx[0];
    f[1] = magnitude * dx[1];
    f[2] = magnitude * dx[2];
    return xi;
  }
};

} // namespace perigran
