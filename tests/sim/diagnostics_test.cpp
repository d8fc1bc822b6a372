// The diagnostics' sums (sim/observe/diagnostics.h): J and the kinetic energy in 8 partial sums
// agree with sums in long double to within the rounding such sums can make, flux() and
// kinetic_energy() are the one-pass function's values bit for bit, and with friction the
// rotational energy is added.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sim/observe/diagnostics.h"
#include "test_scenes.h"

namespace perigran {
namespace {

TEST(Diagnostics, FluxAndKineticEnergyAgreeWithLongDoubleSumsToTheirRounding) {
  const Scene scene = testing::paper_scene();
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal;
  const double eps = std::numeric_limits<double>::epsilon();
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 257; // every remainder mod 8, and more than one block
    ParticleState s(n);
    if (trial % 3 == 0) s.angular_velocity = Eigen::Matrix3Xd::Zero(3, n);
    long double p = 0, e = 0;
    double p_scale = 0, e_scale = 0;
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        s.velocity(c, i) = normal(random) * (i % 5 == 0 ? 1e3 : 1.0);
        if (s.rotates()) s.angular_velocity(c, i) = normal(random);
      }
      s.mass[i] = trial % 2 ? 1.0 : 0.5 + std::abs(normal(random));
      s.diameter[i] = 0.8 + 0.1 * std::abs(normal(random));
      const long double vz = s.velocity(2, i), m = s.mass[i];
      p += vz * m;
      e += (static_cast<long double>(s.velocity.col(i).squaredNorm())) * m;
      p_scale += std::fabs(s.velocity(2, i) * s.mass[i]);
      e_scale += s.velocity.col(i).squaredNorm() * s.mass[i];
    }
    // Partial sums of n/8 terms, then three levels: each term's rounding is bounded by
    // (n/8 + 4) eps of the sum of magnitudes (with the squares' own rounding: + 3 eps).
    const double bound = (n / 8.0 + 8) * eps;
    const FluxAndEnergy both = flux_and_kinetic_energy(scene, s);
    const double J = static_cast<double>(kWaveDirection * p / scene.tube.length);
    EXPECT_NEAR(both.J, J, bound * p_scale / scene.tube.length) << "n = " << n;
    const double rotational = s.rotates() ? rotational_kinetic_energy(s) : 0.0;
    EXPECT_NEAR(both.kinetic_energy - rotational, static_cast<double>(0.5L * e),
                bound * 0.5 * e_scale + 4 * eps * rotational)
        << "n = " << n;
    if (s.rotates()) {
      EXPECT_GT(rotational, 0) << "n = " << n;
    }
    ASSERT_EQ(flux(scene, s), both.J) << "n = " << n;
    ASSERT_EQ(kinetic_energy(scene, s), both.kinetic_energy) << "n = " << n;
  }
}

} // namespace
} // namespace perigran
