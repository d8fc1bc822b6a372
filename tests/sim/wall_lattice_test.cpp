#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sim/contact/pair_geometry.h"
#include "sim/wall/smooth_wall.h"
#include "sim/wall/wall_lattice.h"
#include "test_scenes.h"

using namespace perigran;

TEST(WallLattice, CountsAndPositionsFollowTheAppendix) {
  for (double lattice_radius : {2.5, 2.0}) {
    const Scene s =
        load_scene_string("[tube]\nlattice_radius = " + std::to_string(lattice_radius) + "\n");
    WallLattice wall(s);
    const int per_layer = static_cast<int>(std::floor(2 * M_PI * lattice_radius / 0.3));
    EXPECT_EQ(wall.per_layer(), per_layer);
    EXPECT_EQ(wall.layers(), 2 * static_cast<int>(std::floor(50 / (std::sqrt(3.0) * 0.3))));
    EXPECT_EQ(wall.size(), static_cast<std::int64_t>(per_layer) * 192);
    const double dz = 50.0 / 192, dtheta = 2 * M_PI / per_layer;
    for (std::int64_t i = 0; i < wall.size(); i += 37) {
      const int k = static_cast<int>(i / per_layer), j = static_cast<int>(i % per_layer);
      const Eigen::Vector3d p = wall.position(i);
      EXPECT_NEAR(p.z(), k * dz, 1e-12);
      // Alternate layers are shifted by half the azimuthal step.
      double theta = std::atan2(p.y(), p.x());
      if (theta < -1e-12) theta += 2 * M_PI;
      EXPECT_NEAR(theta, (j + 0.5 * (k % 2)) * dtheta, 1e-9);
    }
  }
}

TEST(WallLattice, LatticeIsNearlyHexagonal) {
  // l' = (2√3/3) L / N_l, the oblique spacing, and l_θ = 2π(a + d/2)/N'_w are both close to l.
  const Scene s = perigran::testing::paper_scene();
  WallLattice wall(s);
  const double l_prime = 2 * std::sqrt(3.0) / 3 * 50.0 / wall.layers();
  EXPECT_NEAR(l_prime, 0.3, 0.01);
  const double l_theta = 2 * M_PI * 2.0 / wall.per_layer();
  EXPECT_NEAR(l_theta, 0.2417, 1e-3); // with R_lat = a + d the arc at the centres is below l
}

TEST(WallLattice, RadiusAndVelocityFollowTheSinusoidExactly) {
  const Scene s = perigran::testing::paper_scene({"control.w=1.7"});
  WallLattice wall(s);
  const double b = s.derived.b, c = s.derived.c;
  for (double t : {0.0, 0.1, 3.7, 1234.5, 2.0e5}) {
    wall.update(t);
    for (std::int64_t i = 0; i < wall.size(); i += 101) {
      const Eigen::Vector3d p = wall.position(i);
      const double z = p.z();
      const double expected = 2.0 + b * std::sin(2 * M_PI * (c * t + z) / 10.0);
      EXPECT_NEAR(std::hypot(p.x(), p.y()), expected, 1e-9 * (1 + t * 1e-3)) << "t=" << t;
      const double expected_rate =
          b * (2 * M_PI * c / 10.0) * std::cos(2 * M_PI * (c * t + z) / 10.0);
      const Eigen::Vector3d v = wall.velocity(i);
      EXPECT_NEAR(v.head<2>().dot(p.head<2>()) / p.head<2>().norm(), expected_rate,
                  1e-9 * (1 + t * 1e-3));
      EXPECT_DOUBLE_EQ(v.z(), 0.0); // θ and z never change
    }
  }
}

TEST(WallLattice, WaveTravelsTowardMinusZ) {
  const Scene s = perigran::testing::paper_scene();
  WallLattice wall(s);
  // The narrowest layer (r minimal) moves to smaller z as time goes on.
  auto narrowest_z = [&](double t) {
    wall.update(t);
    int best = 0;
    for (int k = 0; k < wall.layers(); ++k)
      if (wall.layer_radius(k) < wall.layer_radius(best)) best = k;
    return wall.layer_z(best);
  };
  const double z0 = narrowest_z(0.0), z1 = narrowest_z(0.5);
  const double shift = std::remainder(z1 - z0, 10.0); // the pattern repeats every λ = 10
  EXPECT_NEAR(shift, -s.derived.c * 0.5, 0.27);       // within one layer spacing
}

TEST(WallLattice, WallSphereDiameterSetsTheContactDistanceNotTheSurface) {
  // tube.wall_diameter = d_w: centres on a + d_w/2 + b sin(...), so the wall surface stays at a,
  // and a sphere of diameter 1 touches a wall sphere below the distance (1 + d_w)/2. Checked by
  // brute force over every wall sphere against for_each_contact, for d_w = 0.5 and the paper's 1.
  for (const double d_w : {0.5, 1.0}) {
    const Scene scene =
        perigran::testing::paper_scene({"tube.wall_diameter=" + std::to_string(d_w)});
    WallLattice wall(scene);
    wall.update(3.7);
    EXPECT_DOUBLE_EQ(wall.mean_radius(), scene.tube.a + d_w / 2);
    EXPECT_NEAR(wall.radius_formula(3.7, 1.0) - d_w / 2,
                scene.tube.a +
                    scene.derived.b * std::sin(2 * M_PI * (scene.derived.c * 3.7 + 1.0) / 10.0),
                1e-12);
    const double sigma = 0.5 * (1.0 + d_w);
    for (int trial = 0; trial < 50; ++trial) {
      const double z = 0.9 * trial + 0.3, theta = 0.41 * trial;
      const double r = wall.radius_formula(3.7, z) - sigma + 0.2 * std::sin(1.7 * trial);
      const double x = r * std::cos(theta), y = r * std::sin(theta);
      std::set<std::int64_t> expected, found;
      for (std::int64_t k = 0; k < wall.size(); ++k) {
        const Eigen::Vector3d p = wall.position(k);
        double dz = std::remainder(z - p.z(), scene.tube.length);
        if (std::hypot(x - p.x(), y - p.y(), dz) < sigma) expected.insert(k);
      }
      wall.for_each_contact_near(
          x, y, z, std::atan2(y, x), 1.0,
          [&](std::int64_t key, const double*, double, double s, const double*) {
            EXPECT_DOUBLE_EQ(s, sigma);
            found.insert(key);
          });
      EXPECT_EQ(found, expected) << "d_w = " << d_w << ", trial " << trial;
    }
  }
  EXPECT_THROW(perigran::testing::paper_scene({"tube.wall_diameter=0.5", "effects.wall=smooth"}),
               SceneError);
}

TEST(WallLattice, PressedStiffnessIsWhatTheStabilityBoundAssumes) {
  // Scene::derived.dt_stable = 2/ω with ω² = (k_wall + 6 · 2k)/m and k_wall the lattice's
  // stiffness at a depth of 0.2 d (sim/scene/scene.cpp); the lattice computes the same k_wall.
  const Scene scene = perigran::testing::paper_scene();
  const WallLattice wall(scene);
  const double k = scene.contact.k;
  const double k_wall = wall.pressed_stiffness(k, 0.2);
  EXPECT_NEAR(scene.derived.dt_stable, 2.0 / std::sqrt((k_wall + 12 * k) / scene.particles.mass),
              1e-12);
  EXPECT_GT(k_wall, 17 * k); // about 18 springs at once: π(2δ − δ²) / A with A = 0.0629 d²
  EXPECT_LT(k_wall, 19 * k);
  // The smooth wall's matched law is as stiff as the lattice on average, dF/dξ = kπν(2σδ − 2δ²)
  // against the lattice's spring count kπν(2σδ − δ²): the lattice's bound covers it.
  const SmoothWall smooth(perigran::testing::paper_scene({"effects.wall=smooth"}));
  const double k_smooth = smooth.pressed_stiffness(k, 0.2);
  EXPECT_LT(k_smooth, k_wall);
  EXPECT_GT(k_smooth, 0.7 * k_wall);
}

// The smooth wall's one contact carries what the lattice's many springs do: a sphere pressed ξ
// into the lattice, averaged over where it sits between wall spheres (where the wall is widest,
// S' = 0), feels the force F(ξ) = kπν(σξ² − ⅔ξ³) the matched law gives, to within the share the
// flat-plane continuum leaves out (the tube's concave curvature brings more wall spheres within
// reach: the lattice is up to 40 % stronger at small ξ, and the two meet near ξ = 0.35).
TEST(SmoothWall, ItsMatchedLawCarriesTheLatticesMeanForce) {
  const Scene scene = perigran::testing::paper_scene();
  WallLattice lattice(scene);
  SmoothWall smooth(perigran::testing::paper_scene({"effects.wall=smooth"}));
  lattice.update(0);
  smooth.update(0);
  const double k = 2 * M_PI / scene.tube.wavelength, a = scene.tube.a, b = scene.derived.b;
  for (const double xi : {0.05, 0.1, 0.2, 0.3, 0.4}) {
    double lattice_force = 0;
    int samples = 0;
    double smooth_force = 0;
    for (int s = 0; s < 400; ++s) { // 20 × 20 positions over one lattice cell
      const double z = 2.5 + scene.tube.length / scene.derived.layers * (s % 20) / 20.0;
      const double theta = 0.3 + 2 * M_PI / scene.derived.per_layer * (s / 20) / 20.0;
      const double r = a + b * std::sin(k * z) - 0.5 + xi;
      const double x = r * std::cos(theta), y = r * std::sin(theta);
      double radial = 0;
      lattice.for_each_contact(
          x, y, z, 1.0,
          [&](std::int64_t, const double dx[3], double r2, double sigma, const double*) {
            const double d = std::sqrt(r2);
            radial += (sigma - d) * (-(dx[0] * std::cos(theta) + dx[1] * std::sin(theta)) / d);
          });
      lattice_force += radial;
      ++samples;
      if (s == 0)
        smooth.for_each_contact(
            x, y, z, 1.0,
            [&](std::int64_t, const double dx[3], double r2, double sigma, const double*) {
              PairGeometry g;
              g.r = std::sqrt(r2), g.xi = sigma - g.r, g.sigma = sigma;
              for (int c = 0; c < 3; ++c)
                g.dx[c] = dx[c];
              smooth.weigh(g, x, y);
              EXPECT_NEAR(g.xi, xi, 1e-9);
              smooth_force = g.spring_weight * g.xi; // k = 1
            });
    }
    lattice_force /= samples;
    // F(ξ) itself: πν at the wall centres' radius (S + d_w/2 = a + b + 1/2 here), σ = 1.
    const double pi_nu = M_PI * scene.derived.per_layer /
                         (2 * M_PI * (a + b + 0.5) * scene.tube.length / scene.derived.layers);
    EXPECT_NEAR(smooth_force, pi_nu * (xi * xi - 2.0 / 3.0 * xi * xi * xi), 1e-9) << xi;
    EXPECT_GT(smooth_force / lattice_force, 0.65) << "xi " << xi; // 0.72 at ξ = 0.05
    EXPECT_LT(smooth_force / lattice_force, 1.10) << "xi " << xi; // 1.06 at ξ = 0.4
  }
}
