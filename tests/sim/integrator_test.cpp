// The integrators on their own: rotation follows the same scheme as translation, so velocity Verlet
// integrates the spin to second order (a separate Euler kick after the step would make it first
// order), and the Euler schemes to first order.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/integrate/integrators.h"

using namespace perigran;

namespace {

// One sphere whose spin is damped by a torque τ = −c ω: ω(t) = ω0 exp(−c t / I), I = m d²/10.
template <class Step> double spin_error(double dt) {
  ParticleState s(1);
  s.angular_velocity = Eigen::Matrix3Xd::Zero(3, 1);
  s.torque = Eigen::Matrix3Xd::Zero(3, 1);
  s.angular_velocity(2, 0) = 1.0;
  const double c = 0.05, inertia = moment_of_inertia(1.0, 1.0);
  auto torque = [c](ParticleState& st) {
    st.force.setZero();
    st.torque = -c * st.angular_velocity;
  };
  torque(s); // Verlet needs the torque at entry
  Step step;
  const double t_end = 2.0;
  const auto steps = static_cast<int>(std::lround(t_end / dt));
  for (int n = 0; n < steps; ++n)
    step(s, dt, torque);
  return std::fabs(s.angular_velocity(2, 0) - std::exp(-c * t_end / inertia));
}

} // namespace

TEST(Integrators, VelocityVerletIntegratesRotationToSecondOrder) {
  const double coarse = spin_error<VelocityVerletStep>(0.02),
               fine = spin_error<VelocityVerletStep>(0.01);
  EXPECT_GT(coarse / fine, 3.6); // halving dt quarters the error
  EXPECT_LT(coarse / fine, 4.4);
}

TEST(Integrators, EulerSchemesIntegrateRotationToFirstOrder) {
  const double coarse = spin_error<SemiImplicitEulerStep>(0.02),
               fine = spin_error<SemiImplicitEulerStep>(0.01);
  EXPECT_GT(coarse / fine, 1.8);
  EXPECT_LT(coarse / fine, 2.2);
}

TEST(Integrators, MomentOfInertiaIsASolidSpheres) {
  EXPECT_DOUBLE_EQ(moment_of_inertia(2.0, 3.0), 0.1 * 2.0 * 9.0); // I = m d²/10 = (2/5) m r²
}
