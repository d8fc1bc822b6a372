// The cutaway of Fig. 1: wall spheres on the viewer's side of the tube are not drawn, so the
// transported spheres inside are visible. Decided per wall sphere, on upload, from its outward
// radial direction and the direction toward the viewer; GL-free so tests check it directly.
#pragma once
#include "render/camera.h"

#include <cmath>

namespace perigran::render {

struct Cutaway {
  // Half-angle of the removed wedge about the viewer's direction, in degrees: 90 removes the
  // viewer's half of the tube (the paper's figure), 0 removes nothing.
  double half_angle_degrees = 90.0;
};

// True when the wall sphere at `centre` faces the viewer within the cutaway wedge. The
// direction toward the viewer is projected onto the cross-section plane; looking straight
// down the axis nothing faces the viewer, so nothing is cut.
inline bool is_cut_away(const Cutaway& cutaway, const Camera& camera, Vec3 centre) {
  if (cutaway.half_angle_degrees <= 0.0) return false;
  const Vec3 radial{centre.x, centre.y, 0.0};
  const double radial_length = length(radial);
  if (radial_length < 1e-12) return false;
  const Vec3 view = toward_viewer(camera, centre);
  const Vec3 view_in_plane{view.x, view.y, 0.0};
  const double view_length = length(view_in_plane);
  if (view_length < 1e-9) return false;
  const double cosine = dot(radial, view_in_plane) / (radial_length * view_length);
  return cosine > std::cos(cutaway.half_angle_degrees * M_PI / 180.0) + 1e-12;
}

} // namespace perigran::render
