// One saved state as the renderer sees it: the transported spheres and the wall spheres with
// the time and flow-rate labels, in the paper's frame (tube axis z).
#pragma once
#include "render/vec_math.h"

#include <cstdint>
#include <vector>

namespace perigran::render {

struct SphereSet {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  std::vector<std::int64_t> ids;
  std::vector<Vec3> velocities; // empty if the file carries none

  std::size_t size() const { return centres.size(); }
};

struct ParticleFrame {
  SphereSet transported;
  SphereSet wall;
  double time = 0.0;
  std::int64_t step = 0;
  double j_over_jtilde = 0.0;
  bool has_j_over_jtilde = false;
  // wall.pvd holds a surface (a smooth-wall run), not spheres: `wall` is empty, and the renderer,
  // which draws spheres only, leaves the wall out.
  bool wall_is_surface = false;
};

} // namespace perigran::render
