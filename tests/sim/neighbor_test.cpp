// The neighbour search (slab cells for mobile pairs, direct lattice indexing for the wall) must
// find exactly the contacts a brute-force search over all pairs finds.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "sim/contact/contact_forces.h"
#include "sim/contact/spring_dashpot.h"
#include "sim/run/simulation.h"
#include "sim/setup/random.h"
#include "sim/simd/padding.h"
#include "sim/wall/smooth_wall.h"
#include "sim/wall/wall_lattice.h"
#include "test_scenes.h"

using namespace perigran;

namespace {

// O(N² + N N_w) reference: every pair, minimum image along z.
void brute_force(const Scene& scene, const WallLattice& wall, const ParticleState& s,
                 const SpringDashpot& law, Eigen::Matrix3Xd& F, std::int64_t& contacts) {
  const double L = scene.tube.length;
  F = Eigen::Matrix3Xd::Zero(3, s.size());
  contacts = 0;
  auto add = [&](std::int64_t i, Eigen::Vector3d dx, const Eigen::Vector3d& dv, std::int64_t j) {
    dx.z() = std::remainder(dx.z(), L);
    const double r2 = dx.squaredNorm();
    if (r2 >= 1.0) return;
    PairGeometry g;
    pair_geometry<SpringDashpot>(g, dx.data(), r2, 1.0, dv.data(), 0.5, 0.5, nullptr, nullptr);
    const ContactResult c = law.evaluate(g);
    F.col(i) += Eigen::Vector3d(c.force[0], c.force[1], c.force[2]);
    if (j >= 0) F.col(j) -= Eigen::Vector3d(c.force[0], c.force[1], c.force[2]);
    ++contacts;
  };
  for (std::int64_t i = 0; i < s.size(); ++i) {
    for (std::int64_t j = i + 1; j < s.size(); ++j)
      add(i, s.position.col(i) - s.position.col(j), s.velocity.col(i) - s.velocity.col(j), j);
    for (std::int64_t w = 0; w < wall.size(); ++w)
      add(i, s.position.col(i) - wall.position(w), s.velocity.col(i) - wall.velocity(w), -1);
  }
}

} // namespace

TEST(NeighbourSearch, FindsExactlyTheBruteForceContacts) {
  for (double w : {2.0, 1.2, 2.8}) {
    const Scene scene =
        perigran::testing::paper_scene({"control.w=" + std::to_string(w), "control.N=300"});
    WallLattice wall(scene);
    wall.update(3.21);
    SplitMix64 rng(99);
    ParticleState s(scene.derived.N);
    for (std::int64_t i = 0; i < s.size(); ++i) {
      // Anywhere from the axis to beyond the wall's centres (escaped spheres must still be seen),
      // including the periodic seam.
      const double z = 50.0 * rng.uniform();
      const double r = (wall.radius_formula(3.21, z) + 0.6) * std::sqrt(rng.uniform());
      const double th = 2 * M_PI * rng.uniform();
      s.position.col(i) << r * std::cos(th), r * std::sin(th), z;
      s.velocity.col(i) << rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5;
    }
    SpringDashpot law{1.0, 5.48e-3};
    NeighborScratch neighbors(50.0, 1.0);
    ContactStats stats;
    compute_contact_forces(s, wall, neighbors, law, UniformSizes{1.0}, 50.0, stats);
    Eigen::Matrix3Xd F;
    std::int64_t contacts = 0;
    brute_force(scene, wall, s, law, F, contacts);
    EXPECT_GT(contacts, 1000);
    EXPECT_EQ(stats.contacts, contacts) << "w = " << w;
    EXPECT_LT((s.force - F).cwiseAbs().maxCoeff(), 1e-11) << "w = " << w;
  }
}

TEST(NeighbourSearch, ApproximateAzimuthIsWithinItsSlack) {
  double worst = 0;
  for (int k = 0; k < 100000; ++k) {
    const double th = -M_PI + 2 * M_PI * (k + 0.5) / 100000;
    for (double r : {1e-6, 0.3, 2.0}) {
      const double err =
          std::remainder(approximate_atan2(r * std::sin(th), r * std::cos(th)) - th, 2 * M_PI);
      worst = std::max(worst, std::fabs(err));
    }
  }
  EXPECT_LT(worst, 2.1e-4);
  EXPECT_LT(worst, kAzimuthSlack / 4);
}
