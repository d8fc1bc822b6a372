#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "sim/observe/diagnostics.h"
#include "sim/observe/section_crossings.h"
#include "sim/run/simulation.h"
#include "test_scenes.h"

using namespace perigran;
using perigran::testing::straight_tube;

namespace {

// Counts, by brute force, the copies z' + mL strictly between two unwrapped heights.
int copies_between(double from, double to, double section, double L) {
  int count = 0;
  for (int m = -100; m <= 100; ++m) {
    const double plane = section + m * L;
    if ((plane > std::min(from, to)) && (plane < std::max(from, to))) ++count;
  }
  return count;
}

} // namespace

TEST(SectionCrossings, SphereCarriedAcrossThePeriodicBoundary) {
  for (double section : {0.0, 12.5}) {
    for (double v : {-0.7, +0.45}) {
      Scene scene = straight_tube(1);
      ParticleState s(1);
      s.position.col(0) << 0, 0, 25.0;
      s.velocity.col(0) << 0, 0, v;
      Simulation sim(scene, s);
      std::vector<CrossingEvent> events;
      sim.attach(std::make_shared<SectionCrossings>(
                     section, 50.0, [&](const CrossingEvent& e) { events.push_back(e); }),
                 {1});
      const std::int64_t steps = 6000; // 6000 × 0.0548 × |v|: several lengths L
      sim.run(steps);
      const double z_end = sim.state().position(2, 0) + sim.state().image[0] * 50.0;
      // The sphere moved freely: its unwrapped displacement is v t.
      EXPECT_NEAR(z_end - 25.0, v * steps * scene.run.dt, 1e-8);
      int net = 0;
      for (const auto& e : events)
        net += e.direction;
      const int expected = copies_between(25.0, z_end, section, 50.0);
      ASSERT_GE(expected, 3);
      // Moving toward −z is moving with the wave: positive crossings.
      EXPECT_EQ(net, v < 0 ? expected : -expected);
      EXPECT_EQ(static_cast<int>(events.size()), expected); // no double counting at the seam
      // Crossing times are interpolated: the m-th crossing happens when z = z' + mL exactly.
      for (const auto& e : events) {
        const double z_at = 25.0 + v * e.t;
        const double r = std::remainder(z_at - section, 50.0);
        EXPECT_NEAR(r, 0.0, 1e-9);
      }
    }
  }
}

TEST(SectionCrossings, FluxFromCrossingsEqualsFluxFromMomenta) {
  // Scripted motion: spheres with different constant velocities, advanced by hand. J from momenta
  // is (1/L) Σ v_i (wave direction); J_z'(0, Δt) = ΔN/Δt from the crossings. Each sphere crosses
  // |v_i| Δt / L times give or take one, so |J_z' − J| ≤ N / Δt.
  Scene scene = straight_tube(30);
  const std::int64_t n = 30;
  ParticleState s(n);
  for (std::int64_t i = 0; i < n; ++i) {
    s.position.col(i) << 0, 0, std::fmod(17.3 * i + 0.37, 50.0);
    s.velocity.col(i) << 0, 0, -1.5 + 0.07 * i; // both directions, more toward −z
  }
  std::vector<CrossingEvent> events;
  SectionCrossings crossings(0.0, 50.0, [&](const CrossingEvent& e) { events.push_back(e); });
  Wall wall = make_wall(scene);
  const ContactStats stats;
  const double dt = 0.05;
  crossings.observe({scene, s, wall, stats});
  const double J = flux(scene, s);
  for (int k = 0; k < 40000; ++k) { // Δt = 2000
    s.position += dt * s.velocity;
    s.time += dt;
    ++s.step;
    wrap_periodic(s, 50.0);
    crossings.observe({scene, s, wall, stats});
  }
  int net = 0;
  for (const auto& e : events)
    net += e.direction;
  const double J_section = net / s.time;
  EXPECT_NEAR(J_section, J, n / s.time);
  EXPECT_GT(std::fabs(J), 0.1); // not a trivial zero
  // And exactly, per sphere: crossings = floor count of section copies passed.
  for (std::int64_t i = 0; i < n; ++i) {
    int mine = 0;
    for (const auto& e : events)
      if (e.particle == i) mine += e.direction;
    const double z0 = std::fmod(17.3 * i + 0.37, 50.0), z1 = z0 + s.velocity(2, i) * s.time;
    const int passed = copies_between(z0, z1, 0.0, 50.0);
    EXPECT_EQ(std::abs(mine), passed) << "sphere " << i;
  }
}

// The images' conversion in lanes (exact_double) is static_cast<double> to the bit for every
// |v| < 2^51, and beyond_exact marks every image outside, where the observer converts plainly.
TEST(SectionCrossings, ImagesConvertExactlyWhereTheLanesConvertThem) {
  const std::int64_t edge = std::int64_t{1} << 51;
  std::vector<std::int64_t> inside = {0,          1,        -1,    2,         -3,       1000003,
                                      -999999937, edge - 1, -edge, -edge + 1, edge / 3, -edge / 7};
  std::uint64_t x = 88172645463325252ull; // xorshift: images spread over the whole range
  for (int k = 0; k < 10000; ++k) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    inside.push_back(static_cast<std::int64_t>(x % (2 * static_cast<std::uint64_t>(edge))) - edge);
  }
  for (const std::int64_t v : inside) {
    const double expected = static_cast<double>(v), got = SectionCrossings::exact_double(v);
    EXPECT_EQ(std::memcmp(&expected, &got, sizeof got), 0) << v;
    EXPECT_EQ(SectionCrossings::beyond_exact(v), 0) << v;
  }
  for (const std::int64_t v : {edge, -edge - 1, 3 * edge, std::numeric_limits<std::int64_t>::max(),
                               std::numeric_limits<std::int64_t>::min()})
    EXPECT_NE(SectionCrossings::beyond_exact(v), 0) << v;
}
