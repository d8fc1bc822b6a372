// What a frame shows of a wall model (wall.pvd): the spheres of the lattice, or the triangulated
// surface of a continuous wall. Single precision: 10^4 prescribed elements, where half the bytes
// matter more than digits beyond the 7th.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace perigran {

struct WallFrame {
  Eigen::Matrix3Xf points;             // sphere centres, or surface vertices
  Eigen::Matrix3Xf velocities;         // of the same points
  double sphere_diameter = 0;          // > 0: the points are spheres of this diameter
  std::vector<std::int64_t> triangles; // otherwise: a surface, three point indices per triangle
};

} // namespace perigran
