// The diagnostics' sums (sim/observe/diagnostics.h) against the same quantities written as Eigen
// expressions, as earlier versions computed them: equal bit for bit, with and without rotation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/observe/diagnostics.h"
#include "test_scenes.h"

namespace perigran {
namespace {

TEST(Diagnostics, FluxAndKineticEnergyInOnePassAreTheEigenSumsBitForBit) {
  const Scene scene = testing::paper_scene();
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 257;
    ParticleState s(n);
    if (trial % 3 == 0) s.angular_velocity = Eigen::Matrix3Xd::Zero(3, n);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        s.velocity(c, i) = normal(random);
        if (s.rotates()) s.angular_velocity(c, i) = normal(random);
      }
      s.mass[i] = trial % 2 ? 1.0 : 0.5 + std::abs(normal(random));
      s.diameter[i] = 0.8 + 0.1 * std::abs(normal(random));
    }
    const double J = kWaveDirection * s.velocity.row(2).dot(s.mass.transpose()) / scene.tube.length;
    double E = 0.5 * s.velocity.colwise().squaredNorm().dot(s.mass.transpose());
    if (s.rotates()) E += rotational_kinetic_energy(s); // the same expression as before
    const FluxAndEnergy both = flux_and_kinetic_energy(scene, s);
    ASSERT_EQ(both.J, J) << "n = " << n;
    ASSERT_EQ(flux(scene, s), J) << "n = " << n;
    ASSERT_EQ(both.kinetic_energy, E) << "n = " << n;
    ASSERT_EQ(kinetic_energy(scene, s), E) << "n = " << n;
  }
}

} // namespace
} // namespace perigran
