// Each optional effect against an analytic expectation: free fall, contact with the smooth wall at
// the analytic surface point, a sphere on a frictional incline, polydisperse collisions.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/contact/pair_geometry.h"
#include "sim/observe/diagnostics.h"
#include "sim/run/simulation.h"
#include "sim/setup/placement.h"
#include "sim/wall/smooth_wall.h"
#include "test_scenes.h"

using namespace perigran;
using perigran::testing::straight_tube;

TEST(Gravity, FreeFallIsExact) {
  const double g = -0.01;
  for (const char* integrator : {"semi_implicit_euler", "velocity_verlet"}) {
    Scene scene = straight_tube(1, {"effects.gravity=[0, 0, " + std::to_string(g) + "]",
                                    std::string("run.integrator=") + integrator});
    ParticleState s(1);
    s.position.col(0) << 0, 0, 40.0;
    Simulation sim(scene, s);
    const int n = 400;
    sim.run(n);
    const double dt = scene.run.dt, t = n * dt;
    const double z = sim.state().position(2, 0) + 50.0 * sim.state().image[0];
    EXPECT_NEAR(sim.state().velocity(2, 0), g * t, 1e-12) << integrator;
    // Semi-implicit Euler: z_n = z_0 + g dt² n(n+1)/2; velocity Verlet: z_0 + g t²/2 exactly.
    const double expected = std::string(integrator) == "velocity_verlet"
                                ? 40.0 + 0.5 * g * t * t
                                : 40.0 + g * dt * dt * n * (n + 1) / 2;
    EXPECT_NEAR(z, expected, 1e-9) << integrator;
    EXPECT_EQ(sim.state().velocity(0, 0), 0.0); // nothing else acts
  }
}

TEST(Gravity, OffMeansNoBodyForce) {
  Scene scene = straight_tube(1);
  EXPECT_FALSE(scene.effects.has_gravity());
  ParticleState s(1);
  s.position.col(0) << 0, 0, 10.0;
  Simulation sim(scene, s);
  sim.run(100);
  EXPECT_EQ(sim.state().velocity.norm(), 0.0);
}

TEST(SmoothWall, ContactIsAtTheNearestSurfacePoint) {
  const Scene scene = perigran::testing::paper_scene({"effects.wall=smooth", "control.w=1.6"});
  SmoothWall wall(scene);
  wall.update(1.7);
  const double b = scene.derived.b, k = 2 * M_PI / 10.0,
               phase = k * std::fmod(scene.derived.c * 1.7, 10.0);
  auto S = [&](double z) { return 1.5 + b * std::sin(phase + k * z); };
  int contacts = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double z = 0.25 * trial, theta = 0.7 * trial;
    const double r = S(z) - 0.45 + 0.3 * std::sin(1.3 * trial); // some touch, some do not
    const double x = r * std::cos(theta), y = r * std::sin(theta);
    // Brute force: the nearest point of the meridian curve r = S(z') by dense sampling.
    double best = 1e9;
    for (int m = -40000; m <= 40000; ++m) {
      const double zp = z + m * 2.5e-5;
      best = std::min(best, std::hypot(r - S(zp), z - zp));
    }
    wall.for_each_contact(
        x, y, z, 1.0,
        [&](std::int64_t, const double dx[3], double r2, double sigma, const double v[3]) {
          ++contacts;
          // Measured from the wall centres' surface S + d_w/2 (d_w = 1), as the lattice's are.
          const double d = std::sqrt(r2);
          EXPECT_NEAR(d, best + 0.5, 1e-6); // the distance to the nearest point, plus d_w/2
          EXPECT_DOUBLE_EQ(sigma, 1.0);     // (d_i + d_w)/2
          EXPECT_LT(d, sigma);
          // The nearest point of S, P = C − dx + (d_w/2) dx/|dx|, lies on the surface.
          const double P[3] = {x - dx[0] * (1 - 0.5 / d), y - dx[1] * (1 - 0.5 / d),
                               z - dx[2] * (1 - 0.5 / d)};
          EXPECT_NEAR(std::hypot(P[0], P[1]), S(P[2]), 1e-9);
          // dx is normal to the surface: orthogonal to the meridian tangent.
          const double dS = b * k * std::cos(phase + k * P[2]);
          const double tangent[3] = {dS * std::cos(theta), dS * std::sin(theta), 1.0};
          EXPECT_NEAR(dx[0] * tangent[0] + dx[1] * tangent[1] + dx[2] * tangent[2], 0.0, 1e-9);
          EXPECT_DOUBLE_EQ(v[2], 0.0); // the wall moves radially only
        });
  }
  EXPECT_GT(contacts, 50);
  EXPECT_LT(contacts, 200);
}

// The paper's scene with the smooth wall, 100,000 steps from rest and from the comoving start:
// the escape guard (every 10 steps, a centre beyond the wall spheres' centres S + d_w/2, as for
// the lattice) and the overlap guard never trip, and the flow jams as the lattice's does at w = 2.
// (With one spring k per contact, 750–780 of 800 spheres had gone through the surface.)
TEST(SmoothWall, HoldsThePapersSpheresFor100000StepsFromRestAndComoving) {
  for (const char* initial : {"rest", "comoving"}) {
    const Scene scene = perigran::testing::paper_scene(
        {"effects.wall=smooth", std::string("run.initial=") + initial});
    Simulation sim(scene);
    const GuardTrip trip = sim.run(100000);
    EXPECT_FALSE(trip) << initial << ": " << trip.what;
    EXPECT_EQ(sim.state().step, 100000);
    EXPECT_NEAR(flux(scene, sim.state()) / scene.derived.J_tilde, 1.0, 0.05)
        << initial << ": jammed flow rides the wave";
    // And no centre is beyond the surface S itself at the end (deeper than d_i/2 into the wall).
    SmoothWall wall(scene);
    wall.update(sim.state().time);
    int beyond = 0;
    for (std::int64_t i = 0; i < sim.state().size(); ++i)
      beyond += std::hypot(sim.state().position(0, i), sim.state().position(1, i)) >
                wall.surface(sim.state().position(2, i));
    EXPECT_EQ(beyond, 0) << initial;
  }
}

namespace {

// A sphere resting on the inside of a wide, straight smooth tube (a = 20: locally a flat incline)
// with gravity tilted by α from the wall's normal. Returns the acceleration down the slope and the
// sliding speed of the contact point at the end.
std::pair<double, double> incline(double alpha, double mu) {
  const double G = 0.01;
  // A tangential dashpot damps the spring's stick oscillation, so that rolling shows as no slip.
  Scene scene = straight_tube(1, {"tube.a=20", "control.w=39.999", "effects.wall=smooth",
                                  "effects.friction=true", "contact.mu=" + std::to_string(mu),
                                  "contact.eta_t=0.3",
                                  "effects.gravity=[" + std::to_string(G * std::cos(alpha)) +
                                      ", 0, " + std::to_string(-G * std::sin(alpha)) + "]"});
  // Resting at its static overlap: where the smooth wall's law F(ξ) (matched to the lattice,
  // sim/wall/smooth_wall.h) balances the normal load G cos α; found by bisection.
  const SmoothWall wall(scene);
  auto normal_force = [&](double xi) {
    double f = 0;
    const double x = 20.0 - 0.5 + xi;
    wall.for_each_contact(
        x, 0, 25.0, 1.0,
        [&](std::int64_t, const double dx[3], double r2, double sigma, const double*) {
          PairGeometry g;
          g.r = std::sqrt(r2), g.xi = sigma - g.r, g.sigma = sigma;
          for (int c = 0; c < 3; ++c)
            g.dx[c] = dx[c];
          wall.weigh(g, x, 0);
          f = g.spring_weight * scene.contact.k * g.xi;
        });
    return f;
  };
  double lo = 0, hi = 0.5;
  for (int i = 0; i < 60; ++i)
    (normal_force(0.5 * (lo + hi)) < G * std::cos(alpha) ? lo : hi) = 0.5 * (lo + hi);
  ParticleState s(1);
  s.position.col(0) << 20.0 - 0.5 + 0.5 * (lo + hi), 0, 25.0;
  Simulation sim(scene, s);
  sim.run(1500); // settle
  const double t1 = sim.state().time, v1 = sim.state().velocity(2, 0);
  sim.run(1500);
  const double t2 = sim.state().time, v2 = sim.state().velocity(2, 0);
  // Contact point velocity: v + ω × (a n_out), n_out = +x (toward the wall), a = 1/2.
  const auto& w = sim.state().angular_velocity;
  // z-component of v + ω × (a x̂) is v_z − a ω_y.
  const double slip_z = v2 - 0.5 * w(1, 0);
  return {-(v2 - v1) / (t2 - t1), std::fabs(slip_z)};
}

} // namespace

TEST(Friction, SphereOnAnInclineRollsBelowAndSlidesAboveTheLimit) {
  // A sphere cannot stick on an incline: friction makes it roll. Without slip (tan α < 7μ/2) it
  // accelerates at (5/7) G sin α; beyond, it slides at G (sin α − μ cos α).
  const double G = 0.01, mu = 0.2;
  {
    const double alpha = std::atan(0.3); // tan α = 0.3 < 0.7
    const auto [accel, slip] = incline(alpha, mu);
    EXPECT_NEAR(accel, 5.0 / 7.0 * G * std::sin(alpha), 0.03 * G * std::sin(alpha));
    EXPECT_LT(slip, 0.01 * accel * 164); // the contact point does not slide (v ≈ accel · 164)
  }
  {
    const double alpha = std::atan(1.5); // tan α = 1.5 > 0.7
    const auto [accel, slip] = incline(alpha, mu);
    EXPECT_NEAR(accel, G * (std::sin(alpha) - mu * std::cos(alpha)), 0.03 * G * std::sin(alpha));
    EXPECT_GT(slip, 0.01); // it slides
  }
  {
    // Without friction it slides freely at G sin α and never turns.
    const double alpha = std::atan(0.3);
    Scene scene = straight_tube(1, {"tube.a=20", "control.w=39.999", "effects.wall=smooth",
                                    "effects.gravity=[" + std::to_string(G * std::cos(alpha)) +
                                        ", 0, " + std::to_string(-G * std::sin(alpha)) + "]"});
    ParticleState s(1);
    s.position.col(0) << 20.0 - 0.5 + G * std::cos(alpha), 0, 25.0;
    Simulation sim(scene, s);
    sim.run(1500);
    const double t1 = sim.state().time, v1 = sim.state().velocity(2, 0);
    sim.run(1500);
    EXPECT_NEAR(-(sim.state().velocity(2, 0) - v1) / (sim.state().time - t1), G * std::sin(alpha),
                1e-3 * G);
    EXPECT_FALSE(sim.state().rotates());
  }
}

TEST(Polydisperse, HeadOnCollisionOfUnequalSpheres) {
  // d = 0.8 and 1.2 (m = 0.512, 1.728): contact at σ = 1.0; the overlap obeys
  // μ ξ'' + η ξ' + k ξ = 0 with μ = m1 m2/(m1 + m2): e = exp(−π γ/ω), γ = η/(2μ), ω = √(k/μ − γ²).
  Scene scene = straight_tube(2, {"particles.distribution=uniform", "particles.diameter_min=0.8",
                                  "particles.diameter_max=1.2"});
  ParticleState s(2);
  s.diameter << 0.8, 1.2;
  s.mass << 0.512, 1.728;
  const double v = 0.05;
  s.position.col(0) << 0, 0, 20.0 - 0.5 - 0.15;
  s.position.col(1) << 0, 0, 20.0 + 0.5 + 0.15;
  s.velocity.col(0) << 0, 0, +v;
  s.velocity.col(1) << 0, 0, -v;
  const double p0 = 0.512 * v - 1.728 * v;
  Simulation sim(scene, s);
  sim.run(200);
  const auto& vel = sim.state().velocity;
  const double mu = 0.512 * 1.728 / (0.512 + 1.728), gamma = 5.48e-3 / (2 * mu);
  const double e = std::exp(-M_PI * gamma / std::sqrt(1.0 / mu - gamma * gamma));
  EXPECT_NEAR((vel(2, 1) - vel(2, 0)) / (2 * v), e, 1.5e-3);
  EXPECT_NEAR(0.512 * vel(2, 0) + 1.728 * vel(2, 1), p0, 1e-14);
}

TEST(Polydisperse, PlacementDrawsSizesFromTheDistribution) {
  const Scene scene =
      perigran::testing::paper_scene({"particles.distribution=uniform",
                                      "particles.diameter_min=0.7", "particles.diameter_max=1.1"});
  const Placement p = place_spheres(scene);
  EXPECT_GE(p.state.diameter.minCoeff(), 0.7);
  EXPECT_LE(p.state.diameter.maxCoeff(), 1.1);
  EXPECT_NEAR(p.state.diameter.mean(), 0.9, 0.03); // 200 draws: σ of the mean 0.008
  for (std::int64_t i = 0; i < p.state.size(); ++i)
    EXPECT_DOUBLE_EQ(p.state.mass[i], std::pow(p.state.diameter[i], 3));
  EXPECT_TRUE(p.converged);
  Simulation sim(scene);
  const GuardTrip trip = sim.run(2000);
  EXPECT_FALSE(trip) << trip.what;
  EXPECT_TRUE(sim.state().position.allFinite());
}
