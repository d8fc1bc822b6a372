// Checks every normal contact law must pass, as a pure function of the pair geometry.
#pragma once
#include <gtest/gtest.h>

#include "sim/contact/contact_forces.h"

namespace perigran::testing {

template <class Law>
PairGeometry law_geometry(const double dx[3], const double dv[3], double sigma,
                          const double* omega_i = nullptr, const double* omega_j = nullptr) {
  PairGeometry g;
  const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
  pair_geometry<Law>(g, dx, r2, sigma, dv, 0.5, 0.5, omega_i, omega_j);
  return g;
}

// For an undamped law: F·n = −dU/d|r| (central finite differences of law.energy) at three
// separations of two unit spheres, and F·n = expected(ξ).
template <class Law, class Expected>
void expect_force_is_minus_energy_gradient(const Law& law, Expected expected) {
  const double dv[3] = {0, 0, 0};
  for (const double r : {0.55, 0.8, 0.97}) {
    const double dx[3] = {0.6 * r, -0.48 * r, 0.64 * r}; // |(0.6, −0.48, 0.64)| = 1
    const double h = 1e-6;
    const double dx_plus[3] = {dx[0] * (1 + h / r), dx[1] * (1 + h / r), dx[2] * (1 + h / r)};
    const double dx_minus[3] = {dx[0] * (1 - h / r), dx[1] * (1 - h / r), dx[2] * (1 - h / r)};
    const double dU_dr = (law.energy(law_geometry<Law>(dx_plus, dv, 1.0)) -
                          law.energy(law_geometry<Law>(dx_minus, dv, 1.0))) /
                         (2 * h);
    const ContactResult c = law.evaluate(law_geometry<Law>(dx, dv, 1.0));
    const double f_along_n = (c.force[0] * dx[0] + c.force[1] * dx[1] + c.force[2] * dx[2]) / r;
    EXPECT_NEAR(f_along_n, -dU_dr, 1e-7) << "r = " << r;
    EXPECT_NEAR(f_along_n, expected(1.0 - r), 1e-12) << "r = " << r;
  }
}

} // namespace perigran::testing
