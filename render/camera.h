// Camera model and the view presets of the paper's figures. Header-only and GL-free so the
// tests check the maths directly.
//
// Frame convention: the tube axis is z, z in [0, L). The paper's wall wave
// sin(2π(ct + z)/λ) travels toward −z, so the side view uses up = −z: the wave then travels
// upward on screen, as in Fig. 1(b) of the paper.
#pragma once
#include "render/vec_math.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace perigran::render {

enum class Projection { orthographic, perspective };

struct Camera {
  Vec3 eye{1, 0, 0};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 0, 1};
  Projection projection = Projection::orthographic;
  double ortho_height = 1.0;   // world units spanned by the image height (orthographic)
  double fov_y_degrees = 30.0; // vertical field of view (perspective)
  double near_plane = 0.1;
  double far_plane = 100.0;
};

// The axis-aligned box holding everything drawn (tube wall plus transported spheres).
struct SceneBounds {
  Vec3 lower{-2.5, -2.5, 0.0};
  Vec3 upper{2.5, 2.5, 50.0};

  Vec3 centre() const { return 0.5 * (lower + upper); }
  double bounding_radius() const { return 0.5 * length(upper - lower); }
};

// The tube of the paper: wall sphere centres at radius ≤ wall_radius, axis z in [0, length).
inline SceneBounds tube_bounds(double wall_radius, double length, double sphere_radius) {
  const double r = wall_radius + sphere_radius;
  return {{-r, -r, -sphere_radius}, {r, r, length + sphere_radius}};
}

enum class ViewPreset { side, end_on, oblique };

inline std::optional<ViewPreset> parse_view_preset(std::string_view name) {
  if (name == "side") return ViewPreset::side;
  if (name == "end" || name == "end-on" || name == "end_on") return ViewPreset::end_on;
  if (name == "oblique") return ViewPreset::oblique;
  return std::nullopt;
}

inline Vec3 forward_direction(const Camera& camera) {
  return normalized(camera.target - camera.eye);
}

// Orthonormal camera basis: right, true up, and backward (the view-space +z axis).
struct CameraBasis {
  Vec3 right, up, back;
};

inline CameraBasis camera_basis(const Camera& camera) {
  const Vec3 forward = forward_direction(camera);
  Vec3 right = cross(forward, camera.up);
  if (length(right) < 1e-12)
    throw std::invalid_argument("camera up vector is parallel to the view");
  right = normalized(right);
  return {right, cross(right, forward), -forward};
}

inline Mat4 view_matrix(const Camera& camera) {
  const CameraBasis b = camera_basis(camera);
  Mat4 v = Mat4::identity();
  const Vec3 rows[3] = {b.right, b.up, b.back};
  for (int r = 0; r < 3; ++r) {
    v.at(r, 0) = rows[r].x;
    v.at(r, 1) = rows[r].y;
    v.at(r, 2) = rows[r].z;
    v.at(r, 3) = -dot(rows[r], camera.eye);
  }
  return v;
}

inline Mat4 projection_matrix(const Camera& camera, double aspect) {
  Mat4 p;
  const double n = camera.near_plane, f = camera.far_plane;
  if (camera.projection == Projection::orthographic) {
    const double half_h = 0.5 * camera.ortho_height, half_w = half_h * aspect;
    p.at(0, 0) = 1.0 / half_w;
    p.at(1, 1) = 1.0 / half_h;
    p.at(2, 2) = -2.0 / (f - n);
    p.at(2, 3) = -(f + n) / (f - n);
    p.at(3, 3) = 1.0;
  } else {
    const double t = 1.0 / std::tan(0.5 * camera.fov_y_degrees * M_PI / 180.0);
    p.at(0, 0) = t / aspect;
    p.at(1, 1) = t;
    p.at(2, 2) = -(f + n) / (f - n);
    p.at(2, 3) = -2.0 * f * n / (f - n);
    p.at(3, 2) = -1.0;
  }
  return p;
}

// Where a world point lands in an image of width × height pixels: x to the right, y down
// from the top row (the row order of the PNGs), depth in [0, 1].
struct PixelPosition {
  double x, y, depth;
};

inline PixelPosition project_to_pixel(const Camera& camera, Vec3 world, int width, int height) {
  const Mat4 clip_from_world =
      projection_matrix(camera, double(width) / double(height)) * view_matrix(camera);
  const Vec4 c = clip_from_world * Vec4{world.x, world.y, world.z, 1.0};
  const double nx = c.x / c.w, ny = c.y / c.w, nz = c.z / c.w;
  return {0.5 * (nx + 1.0) * width, 0.5 * (1.0 - ny) * height, 0.5 * (nz + 1.0)};
}

// Direction from a world point toward the viewer: constant for orthographic views, toward the
// eye for perspective ones. The cutaway uses it.
inline Vec3 toward_viewer(const Camera& camera, Vec3 world) {
  if (camera.projection == Projection::orthographic) return -forward_direction(camera);
  return normalized(camera.eye - world);
}

// Sets near/far planes and, for orthographic views, ortho_height so that the whole box is
// visible with a margin; perspective views get an eye distance that frames the box.
// zoom > 1 magnifies about the target.
inline void frame_bounds(Camera& camera, const SceneBounds& bounds, double aspect,
                         double zoom = 1.0, double margin = 1.04) {
  const Vec3 forward = forward_direction(camera);
  camera.eye = camera.target - forward; // unit distance while measuring extents
  const CameraBasis b = camera_basis(camera);
  double half_w = 0, half_h = 0, half_d = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p{(corner & 1) ? bounds.upper.x : bounds.lower.x,
                 (corner & 2) ? bounds.upper.y : bounds.lower.y,
                 (corner & 4) ? bounds.upper.z : bounds.lower.z};
    const Vec3 d = p - camera.target;
    half_w = std::max(half_w, std::abs(dot(d, b.right)));
    half_h = std::max(half_h, std::abs(dot(d, b.up)));
    half_d = std::max(half_d, std::abs(dot(d, b.back)));
  }
  const double visible_h = 2.0 * std::max(half_h, half_w / aspect) * margin / zoom;
  const double radius = std::max(bounds.bounding_radius(), length(bounds.centre() - camera.target) +
                                                               bounds.bounding_radius());
  if (camera.projection == Projection::orthographic) {
    camera.ortho_height = visible_h;
    const double distance = radius + 1.0;
    camera.eye = camera.target - distance * forward;
    camera.near_plane = 0.5;
    camera.far_plane = distance + radius + 1.0;
  } else {
    const double tan_half = std::tan(0.5 * camera.fov_y_degrees * M_PI / 180.0);
    const double distance = 0.5 * visible_h / tan_half + half_d;
    camera.eye = camera.target - distance * forward;
    camera.near_plane = std::max(1e-3, (distance - radius) * 0.5);
    camera.far_plane = distance + radius + 1.0;
  }
}

// The preset views. side: looking along −x at the tube, axis vertical, wave upward (up = −z).
// end_on: looking down the axis from z < 0, the side view's viewer at the bottom. oblique: the
// side view seen from 30° above and 25° to the side.
inline Camera preset_camera(ViewPreset preset, const SceneBounds& bounds, double aspect,
                            Projection projection = Projection::orthographic, double zoom = 1.0,
                            std::optional<Vec3> target = std::nullopt) {
  Camera camera;
  camera.projection = projection;
  camera.target = target.value_or(bounds.centre());
  Vec3 toward_eye;
  switch (preset) {
  case ViewPreset::side:
    toward_eye = {1, 0, 0};
    camera.up = {0, 0, -1};
    break;
  case ViewPreset::end_on:
    toward_eye = {0, 0, -1};
    camera.up = {-1, 0, 0};
    break;
  case ViewPreset::oblique: {
    const double elevation = 30.0 * M_PI / 180.0, azimuth = 25.0 * M_PI / 180.0;
    toward_eye = {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                  -std::sin(elevation)};
    camera.up = {0, 0, -1};
    break;
  }
  }
  camera.eye = camera.target + toward_eye;
  frame_bounds(camera, bounds, aspect, zoom);
  return camera;
}

} // namespace perigran::render

namespace perigran::render {

// A camera from explicit eye, target and up. Orthographic views are scaled to show the whole
// box (divided by zoom); perspective views keep the eye where it is.
inline Camera explicit_camera(Vec3 eye, Vec3 target, Vec3 up, Projection projection,
                              const SceneBounds& bounds, double aspect, double zoom = 1.0,
                              double fov_y_degrees = 30.0) {
  if (length(eye - target) < 1e-12) throw std::invalid_argument("camera eye and target coincide");
  Camera camera;
  camera.eye = eye;
  camera.target = target;
  camera.up = up;
  camera.projection = projection;
  camera.fov_y_degrees = fov_y_degrees;
  (void)camera_basis(camera); // rejects an up vector parallel to the view
  Camera fitted = camera;
  frame_bounds(fitted, bounds, aspect, zoom);
  camera.ortho_height = fitted.ortho_height;
  const double distance = length(eye - target);
  const double reach = length(bounds.centre() - eye) + bounds.bounding_radius();
  if (projection == Projection::orthographic) {
    camera.eye =
        fitted.eye; // same line of sight; moved back only so the box lies past the near plane
    camera.near_plane = fitted.near_plane;
    camera.far_plane = fitted.far_plane;
  } else {
    camera.near_plane = std::max(1e-3, 0.01 * distance);
    camera.far_plane = reach + 1.0;
  }
  return camera;
}

} // namespace perigran::render
