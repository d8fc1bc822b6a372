// Each contact law on its own, as a pure function of the pair geometry: the force is minus the
// gradient of the energy it reports (finite differences), and friction caps at Coulomb's limit and
// keeps its spring in the tangent plane as the normal turns.
#include <gtest/gtest.h>

#include <cmath>

#include "law_checks.h"
#include "sim/contact/contact_forces.h"
#include "sim/contact/friction.h"
#include "sim/contact/spring_dashpot.h"

using namespace perigran;

namespace {

template <class Law>
PairGeometry geometry(const double dx[3], const double dv[3], double sigma,
                      const double* omega_i = nullptr, const double* omega_j = nullptr) {
  return perigran::testing::law_geometry<Law>(dx, dv, sigma, omega_i, omega_j);
}

} // namespace

TEST(ContactLaws, SpringDashpotForceIsMinusTheEnergyGradient) {
  perigran::testing::expect_force_is_minus_energy_gradient(
      SpringDashpot{1.3, 0.0}, [](double xi) { return 1.3 * xi; }); // F·n = −dU/dr = k ξ
}

TEST(ContactLaws, SpringDashpotDampsOnlyTheNormalVelocity) {
  const SpringDashpot law{1.0, 0.2};
  const double dx[3] = {0, 0, 0.9};
  const double sliding[3] = {0.7, -0.3, 0.0}; // tangential only: no dashpot force
  const double approaching[3] = {0, 0, -0.5};
  EXPECT_NEAR(law.evaluate(geometry<SpringDashpot>(dx, sliding, 1.0)).force[0], 0.0, 1e-15);
  EXPECT_NEAR(law.evaluate(geometry<SpringDashpot>(dx, sliding, 1.0)).force[2], 0.1, 1e-15);
  EXPECT_NEAR(law.evaluate(geometry<SpringDashpot>(dx, approaching, 1.0)).force[2], 0.1 + 0.2 * 0.5,
              1e-15);
}

TEST(ContactLaws, FrictionSpringGrowsWithTheSlipAndIsCappedAtCoulomb) {
  const Friction<SpringDashpot> law{{1.0, 0.0}, 0.4, 0.0, 0.5, 0.01};
  const double dx[3] = {0, 0, 0.9}; // ξ = 0.1, F_n = 0.1, Coulomb limit μ F_n = 0.05
  const double dv[3] = {1.0, 0, 0}; // sliding along x
  TangentialSpring spring;
  // Sticking: ζ = v_t dt per evaluation, F_t = −k_t ζ, until |F_t| reaches μ |F_n|.
  ContactResult c = law.evaluate(geometry<Friction<SpringDashpot>>(dx, dv, 1.0), spring);
  EXPECT_NEAR(spring.zeta[0], 0.01, 1e-15);
  EXPECT_NEAR(c.force[0], -0.4 * 0.01, 1e-15);
  EXPECT_NEAR(law.energy(geometry<Friction<SpringDashpot>>(dx, dv, 1.0), spring),
              0.5 * 0.1 * 0.1 + 0.5 * 0.4 * 0.01 * 0.01, 1e-15);
  for (int k = 0; k < 40; ++k)
    c = law.evaluate(geometry<Friction<SpringDashpot>>(dx, dv, 1.0), spring);
  EXPECT_NEAR(c.force[0], -0.05, 1e-15);          // capped: |F_t| = μ F_n
  EXPECT_NEAR(spring.zeta[0], 0.05 / 0.4, 1e-15); // and the spring holds exactly that force
  EXPECT_NEAR(c.force[2], 0.1, 1e-15);            // the normal force is the normal law's
  // Torque on i: (−a_i n) × F_t with a_i = 1/2, n = ẑ, F_t = −0.05 x̂  →  (0, 0.025, 0).
  EXPECT_NEAR(c.torque_i[1], 0.025, 1e-15);
  EXPECT_NEAR(c.torque_i[0], 0.0, 1e-15);
}

TEST(ContactLaws, FrictionSpringIsRotatedIntoTheTangentPlane) {
  const Friction<SpringDashpot> law{{1.0, 0.0}, 0.4, 0.0, 10.0, 0.01}; // μ large: always sticking
  TangentialSpring spring;
  spring.zeta[0] = 0.02, spring.zeta[2] = 0.0;
  // The normal turns from ẑ to (sin α, 0, cos α): the part of ζ along the new normal is removed.
  const double alpha = 0.3;
  const double dx[3] = {0.9 * std::sin(alpha), 0, 0.9 * std::cos(alpha)};
  const double dv[3] = {0, 0, 0};
  law.evaluate(geometry<Friction<SpringDashpot>>(dx, dv, 1.0), spring);
  const double n[3] = {std::sin(alpha), 0, std::cos(alpha)};
  EXPECT_NEAR(spring.zeta[0] * n[0] + spring.zeta[1] * n[1] + spring.zeta[2] * n[2], 0.0, 1e-15);
  EXPECT_NEAR(spring.zeta[0], 0.02 * std::cos(alpha) * std::cos(alpha), 1e-15);
}

TEST(ContactLaws, RollingWithoutSlipGivesNoTangentialVelocity) {
  // Sphere i rolling on a resting wall element below it (n = ẑ): its contact point, at −a n from
  // its centre, moves with v + ω × (−a n) = (0.5, 0, 0) − 0.5 (ω_y, −ω_x, 0), which is zero for
  // ω = (0, 1, 0). Spinning the other way doubles the slip.
  const double dx[3] = {0, 0, 0.95}, dv[3] = {0.5, 0, 0}, rolling[3] = {0, 1.0, 0},
               skidding[3] = {0, -1.0, 0};
  PairGeometry g;
  pair_geometry<Friction<SpringDashpot>>(g, dx, 0.95 * 0.95, 1.0, dv, 0.5, 0.0, rolling, nullptr);
  EXPECT_NEAR(g.v_t[0], 0.0, 1e-15);
  EXPECT_NEAR(g.v_t[1], 0.0, 1e-15);
  pair_geometry<Friction<SpringDashpot>>(g, dx, 0.95 * 0.95, 1.0, dv, 0.5, 0.0, skidding, nullptr);
  EXPECT_NEAR(g.v_t[0], 1.0, 1e-15);
}
