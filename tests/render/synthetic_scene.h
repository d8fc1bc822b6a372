// Synthetic frames for the render tests and the benchmark, independent of the physics so the
// golden images change only when the renderer does. Deterministic on every platform (own
// generator, no std distributions).
#pragma once
#include "render/particle_frame.h"

#include <cmath>
#include <cstdint>

namespace perigran::render::fixtures {

// SplitMix64: a tiny generator with a fixed, portable output sequence.
class PortableRandom {
public:
  explicit PortableRandom(std::uint64_t seed) : state_(seed) {}
  double uniform() { // in [0, 1)
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }

private:
  std::uint64_t state_;
};

struct TubeShape {
  double mean_radius = 2.0; // R0 + d/2 of the paper
  double amplitude = 0.5;   // b
  double wavelength = 10.0; // λ
  double length = 50.0;     // L
  double phase_time = 0.0;  // c t
  double sphere_radius = 0.5;

  double wall_radius(double z) const {
    return mean_radius + amplitude * std::sin(2.0 * M_PI / wavelength * (phase_time + z));
  }
};

// Wall spheres on a staggered lattice: rings × per_ring spheres (the paper's 9984 = 192 × 52).
inline SphereSet make_wall(const TubeShape& tube, int rings, int per_ring) {
  SphereSet wall;
  for (int k = 0; k < rings; ++k) {
    const double z = (k + 0.5) * tube.length / rings;
    for (int m = 0; m < per_ring; ++m) {
      const double theta = 2.0 * M_PI * (m + 0.5 * (k % 2)) / per_ring;
      const double r = tube.wall_radius(z);
      wall.centres.push_back({r * std::cos(theta), r * std::sin(theta), z});
      wall.radii.push_back(tube.sphere_radius);
      wall.ids.push_back(std::int64_t(wall.centres.size() - 1) + 1000000);
      wall.velocities.push_back({0, 0, 0});
    }
  }
  return wall;
}

// n transported spheres at random inside radius `max_axis_distance` of the axis, with random
// velocities whose z component grows with z (so colour maps show a gradient).
inline SphereSet make_transported(const TubeShape& tube, int n, double max_axis_distance,
                                  std::uint64_t seed) {
  PortableRandom random(seed);
  SphereSet s;
  for (int i = 0; i < n; ++i) {
    const double rho = max_axis_distance * std::sqrt(random.uniform());
    const double theta = 2.0 * M_PI * random.uniform();
    const double z = tube.length * random.uniform();
    s.centres.push_back({rho * std::cos(theta), rho * std::sin(theta), z});
    s.radii.push_back(tube.sphere_radius);
    s.ids.push_back(i);
    s.velocities.push_back(
        {0.1 * (random.uniform() - 0.5), 0.1 * (random.uniform() - 0.5), -0.5 + z / tube.length});
  }
  return s;
}

// The paper's scene size: 9984 wall spheres and 200 transported ones.
inline ParticleFrame make_paper_like_frame(std::uint64_t seed = 7) {
  TubeShape tube;
  ParticleFrame frame;
  frame.wall = make_wall(tube, 192, 52);
  frame.transported = make_transported(tube, 200, 0.9, seed);
  frame.time = 123.5;
  frame.step = 2254;
  frame.j_over_jtilde = 0.4321;
  frame.has_j_over_jtilde = true;
  return frame;
}

} // namespace perigran::render::fixtures
