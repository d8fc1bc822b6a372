// The Hertz law (sim/contact/hertz.h), on its own and through the engine: its force is minus the
// gradient of the energy it reports, and a head-on collision of two free spheres run by the
// Simulation comes out with the restitution a direct high-accuracy integration of the two-body
// equation gives, at two impact speeds (the law's restitution depends on the speed; the linear
// law's does not).
#include <gtest/gtest.h>

#include <cmath>

#include "law_checks.h"
#include "sim/contact/contact_forces.h"
#include "sim/contact/hertz.h"
#include "sim/run/simulation.h"
#include "test_scenes.h"

using namespace perigran;

namespace {

PairGeometry geometry(const double dx[3], const double dv[3], double sigma) {
  return perigran::testing::law_geometry<Hertz>(dx, dv, sigma);
}

// Restitution of two free spheres of mass m = 1 meeting at relative speed u, from the overlap's
// equation (m/2) ξ'' = −k ξ^{3/2} − η ξ^{1/2} ξ' with ξ(0) = 0, ξ'(0) = u, integrated by RK4 at a
// step far below the contact time, until ξ returns to 0 (found by linear interpolation).
double reference_restitution(double k, double eta, double u) {
  auto acceleration = [&](double xi, double v) {
    const double root = std::sqrt(std::max(xi, 0.0));
    return -2.0 * (k * xi * root + eta * root * v);
  };
  const double h = 1e-5;
  double xi = 0, v = u;
  for (int step = 0; step < 100000000; ++step) {
    const double k1x = v, k1v = acceleration(xi, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acceleration(xi + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acceleration(xi + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acceleration(xi + h * k3x, v + h * k3v);
    const double xi_next = xi + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double v_next = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (step > 0 && xi_next <= 0) {
      const double f = xi / (xi - xi_next);
      return -(v + f * (v_next - v)) / u;
    }
    xi = xi_next, v = v_next;
  }
  return NAN;
}

// The same collision run by the engine: two spheres on the axis of a straight tube, approaching
// at ±u/2, with contact.law = "hertz" (the scene's integrator: semi-implicit Euler).
double engine_restitution(double k, double eta, double u, double dt) {
  Scene scene = perigran::testing::straight_tube(
      2, {"contact.law=\"hertz\"", "contact.k=" + std::to_string(k),
          "contact.eta=" + std::to_string(eta), "run.dt=" + std::to_string(dt)});
  ParticleState s(2);
  s.position.col(0) << 0, 0, 0.5 * scene.tube.length - 0.65;
  s.position.col(1) << 0, 0, 0.5 * scene.tube.length + 0.65;
  s.velocity.col(0) << 0, 0, 0.5 * u;
  s.velocity.col(1) << 0, 0, -0.5 * u;
  Simulation sim(scene, s);
  sim.run(static_cast<std::int64_t>(std::ceil((0.3 / u + 3.0 / std::pow(u, 0.2)) / dt)));
  return (sim.state().velocity(2, 1) - sim.state().velocity(2, 0)) / u;
}

} // namespace

TEST(Hertz, ForceIsMinusTheEnergyGradient) {
  perigran::testing::expect_force_is_minus_energy_gradient(
      Hertz{2.5, 0.0}, [](double xi) { return 2.5 * std::pow(xi, 1.5); }); // k ξ^{3/2}
}

TEST(Hertz, DashpotGrowsWithTheRootOfTheOverlap) {
  const Hertz law{1.0, 0.2};
  const double approaching[3] = {0, 0, -0.5}, still[3] = {0, 0, 0};
  for (const double xi : {0.01, 0.09, 0.25}) {
    const double dx[3] = {0, 0, 1.0 - xi};
    const double damped = law.evaluate(geometry(dx, approaching, 1.0)).force[2] -
                          law.evaluate(geometry(dx, still, 1.0)).force[2];
    EXPECT_NEAR(damped, 0.2 * std::sqrt(xi) * 0.5, 1e-14) << "xi = " << xi; // −η ξ^{1/2} v_n
  }
}

TEST(Hertz, EnginesRestitutionIsTheTwoBodyEquationsAtTwoSpeeds) {
  const double k = 10, eta = 0.05, dt = 0.002;
  double e[2];
  int n = 0;
  for (const double u : {0.05, 0.4}) {
    const double reference = reference_restitution(k, eta, u);
    e[n++] = reference;
    ASSERT_TRUE(reference > 0.5 && reference < 1) << reference;
    EXPECT_NEAR(engine_restitution(k, eta, u, dt), reference, 2e-3) << "u = " << u;
  }
  // Kuwabara–Kono damping: the faster collision loses more (1 − e grows like u^{1/5}).
  EXPECT_LT(e[1], e[0] - 0.003); // 0.9842 against 0.9896 at k = 10, eta = 0.05
  EXPECT_NEAR((1 - e[1]) / (1 - e[0]), std::pow(0.4 / 0.05, 0.2), 0.05); // 1.51 against 1.516
}

TEST(Hertz, IsRefusedWhereItWasNotDerived) {
  EXPECT_THROW(perigran::testing::straight_tube(
                   2, {"contact.law=\"hertz\"", "contact.k=10", "effects.wall=\"smooth\""}),
               SceneError);
  EXPECT_THROW(perigran::testing::straight_tube(
                   2, {"contact.law=\"hertz\"", "contact.k=10", "effects.friction=true"}),
               SceneError);
  EXPECT_THROW(perigran::testing::straight_tube(2, {"contact.law=\"hooke\""}), SceneError);
  EXPECT_THROW(perigran::testing::straight_tube(2, {"contact.k=2"}), SceneError); // linear: k = 1
}
