// Two-body results of the spring–dashpot law, through the real engine (a straight tube whose
// wall the spheres on the axis never reach).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/contact/contact_forces.h"
#include "sim/contact/spring_dashpot.h"
#include "sim/run/simulation.h"
#include "test_scenes.h"

using namespace perigran;
using perigran::testing::straight_tube;

namespace {

// Two spheres on the axis approaching head-on with speeds ±v; the first is offset by `phase`
// (a fraction of the distance covered per step) so that contact starts at a different point
// within a step. Returns the restitution −(v1' − v2')/(v1 − v2).
double head_on_restitution(const std::string& integrator, double phase, double v = 0.05) {
  Scene scene = straight_tube(2, {"run.integrator=" + integrator});
  ParticleState s(2);
  const double gap = 0.3 + phase * 2 * v * scene.run.dt;
  s.position.col(0) << 0, 0, 20.0 - 0.5 - gap / 2;
  s.position.col(1) << 0, 0, 20.0 + 0.5 + gap / 2;
  s.velocity.col(0) << 0, 0, +v;
  s.velocity.col(1) << 0, 0, -v;
  Simulation sim(scene, s);
  // Approach, contact (duration π/√(2 − η²) ≈ 2.22) and separation.
  const auto steps = static_cast<std::int64_t>((gap / (2 * v) + 2.22 + 2.0) / scene.run.dt);
  sim.run(steps);
  const auto& vel = sim.state().velocity;
  EXPECT_EQ(sim.contact_stats().contacts, 0) << "still in contact";
  return (vel(2, 1) - vel(2, 0)) / (2 * v);
}

double expected_restitution() {
  const double eta = 5.48e-3;
  return std::exp(-M_PI * eta / std::sqrt(2 - eta * eta));
}

} // namespace

TEST(SpringDashpot, ForceIsTheFormula) {
  SpringDashpot law{1.0, 0.1};
  const double dx[3] = {0.6, 0.0, 0.0};  // ξ = 0.4, n = x̂
  const double dv[3] = {-0.5, 0.3, 0.0}; // approaching at 0.5
  PairGeometry g;
  pair_geometry<SpringDashpot>(g, dx, 0.36, 1.0, dv, 0.5, 0.5, nullptr, nullptr);
  const ContactResult c = law.evaluate(g);
  EXPECT_DOUBLE_EQ(g.xi, 0.4);
  EXPECT_NEAR(c.force[0], 1.0 * 0.4 + 0.1 * 0.5, 1e-15); // k ξ − η (v·n)
  EXPECT_NEAR(c.force[1], 0.0, 1e-15);                   // no tangential force
  EXPECT_NEAR(c.force[2], 0.0, 1e-15);
}

TEST(Restitution, DefaultIntegratorGivesThePapersRestitution) {
  // A head-on collision at the paper's time step.
  const double e = head_on_restitution("semi_implicit_euler", 0.0);
  EXPECT_NEAR(e, expected_restitution(), 1e-3);
  EXPECT_NEAR(expected_restitution(), 0.98790, 1e-5);
}

TEST(Restitution, ErrorStaysSmallForEveryContactPhase) {
  // The error depends on where within a step the contact begins (see docs/accuracy notes):
  // its extremes are ±1.02e-3 at dt = 5.48e-2, and it averages out over phases.
  for (const char* integrator : {"semi_implicit_euler", "velocity_verlet"}) {
    double worst = 0, sum = 0;
    const int phases = 24;
    for (int p = 0; p < phases; ++p) {
      const double err =
          head_on_restitution(integrator, p / double(phases)) - expected_restitution();
      worst = std::max(worst, std::fabs(err));
      sum += err;
    }
    EXPECT_LT(worst, 1.1e-3) << integrator;
    EXPECT_LT(std::fabs(sum / phases), 2e-4) << integrator;
  }
}

TEST(Restitution, ExplicitEulerIsSuperElasticAtThisStep) {
  const double e = head_on_restitution("explicit_euler", 0.0);
  EXPECT_GT(e, 1.05); // energy is created: the reason it is not the default
}

TEST(Restitution, ConvergesAsTheStepShrinks) {
  Scene scene = straight_tube(2);
  double previous_error = 1, first_error = 0;
  for (double dt : {5.48e-2, 5.48e-2 / 4, 5.48e-2 / 16}) {
    double worst = 0;
    for (int p = 0; p < 8; ++p) {
      ParticleState s(2);
      const double v = 0.05, gap = 0.3 + (p / 8.0) * 2 * v * dt;
      s.position.col(0) << 0, 0, 20.0 - 0.5 - gap / 2;
      s.position.col(1) << 0, 0, 20.0 + 0.5 + gap / 2;
      s.velocity.col(0) << 0, 0, +v;
      s.velocity.col(1) << 0, 0, -v;
      Scene sc = straight_tube(2, {"run.dt=" + std::to_string(dt)});
      Simulation sim(sc, s);
      sim.run(static_cast<std::int64_t>((gap / (2 * v) + 4.3) / dt));
      const double e = (sim.state().velocity(2, 1) - sim.state().velocity(2, 0)) / (2 * v);
      worst = std::max(worst, std::fabs(e - expected_restitution()));
    }
    EXPECT_LT(worst, previous_error);
    if (first_error == 0) first_error = worst;
    previous_error = worst;
  }
  // The worst phase converges at least linearly: a 16× smaller step, a > 16× smaller error.
  EXPECT_GT(first_error / previous_error, 16.0);
  EXPECT_LT(previous_error, 1e-4);
}

TEST(Conservation, TotalMomentumIsConservedWithoutTheWall) {
  // 40 spheres near the axis with random velocities: many pair contacts, no wall contact.
  const std::int64_t n = 40;
  Scene scene = straight_tube(n, {"tube.a=6.0", "control.w=11.99"});
  ParticleState s(n);
  std::uint64_t x = 12345;
  auto uniform = [&x] {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return (x >> 11) * 0x1.0p-53;
  };
  for (std::int64_t i = 0; i < n; ++i) {
    s.position.col(i) << 0.8 * (uniform() - 0.5), 0.8 * (uniform() - 0.5), 1.05 * i;
    s.velocity.col(i) << 0.02 * (uniform() - 0.5), 0.02 * (uniform() - 0.5),
        0.3 * (uniform() - 0.5);
  }
  const Eigen::Vector3d p0 = s.velocity.rowwise().sum();
  Simulation sim(scene, s);
  std::int64_t contact_steps = 0;
  for (int k = 0; k < 700; ++k) { // short enough that no sphere reaches the wall
    sim.step();
    contact_steps += sim.contact_stats().contacts > 0;
    const auto& pos = sim.state().position;
    for (std::int64_t i = 0; i < n; ++i)
      ASSERT_LT(std::hypot(pos(0, i), pos(1, i)), 5.45); // wall contact starts at 5.495
  }
  const Eigen::Vector3d p1 = sim.state().velocity.rowwise().sum();
  EXPECT_GT(contact_steps, 100); // the test is not vacuous
  EXPECT_NEAR((p1 - p0).norm(), 0.0, 1e-12);
}
