#include "render/occlusion_cull.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace perigran::render {

namespace {

struct Projected {
  double x = 0, y = 0;         // centre in pixels (x right, y up; only the grid uses them)
  double outer = 0, inner = 0; // a radius in pixels that bounds the silhouette, and one inside it
  double near_depth = 0;       // distance of the sphere's nearest point along the view axis
  double cover_depth = 0;      // no pixel of the inscribed square shows anything deeper
  bool cullable = false;       // wholly in front of the eye (else always drawn)
};

} // namespace

std::vector<SphereInstance> cull_hidden(const std::vector<SphereInstance>& instances,
                                        const Camera& camera, int width, int height) {
  if (instances.size() < 2 || width < 1 || height < 1) return instances;
  const Mat4 view = view_matrix(camera);
  const bool perspective = camera.projection == Projection::perspective;
  const double aspect = double(width) / double(height);
  const double half_h = 0.5 * camera.ortho_height, half_w = half_h * aspect;
  const double pixels_per_unit = height / camera.ortho_height; // orthographic
  const double focal = 0.5 * height / std::tan(0.5 * camera.fov_y_degrees * M_PI / 180.0);
  // Off-axis spheres project to ellipses stretched by at most 1/cos²(half the diagonal field).
  const double half_diagonal = std::atan(std::hypot(0.5 * width, 0.5 * height) / focal);
  const double stretch = 1.0 / std::pow(std::cos(half_diagonal), 2);

  std::vector<Projected> p(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const SphereInstance& s = instances[i];
    const Vec4 v = view * Vec4{s.centre[0], s.centre[1], s.centre[2], 1.0};
    const double depth = -v.z, r = s.radius;
    Projected& q = p[i];
    if (!perspective) {
      q.x = (v.x + half_w) * pixels_per_unit, q.y = (v.y + half_h) * pixels_per_unit;
      q.outer = r * pixels_per_unit + 1.5, q.inner = r * pixels_per_unit - 1.5;
      q.near_depth = depth - r, q.cover_depth = depth;
      q.cullable = true;
    } else if (depth - r > camera.near_plane) {
      q.x = 0.5 * width + focal * v.x / depth, q.y = 0.5 * height + focal * v.y / depth;
      q.outer = stretch * focal * r / (depth - r) + 1.5;
      q.inner = focal * r / (depth + r) - 1.5;
      q.near_depth = depth - r, q.cover_depth = depth + r;
      q.cullable = true;
    }
  }
  std::vector<std::size_t> order(instances.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return p[a].near_depth < p[b].near_depth; });

  const int cols = (width + kCellPixels - 1) / kCellPixels,
            rows = (height + kCellPixels - 1) / kCellPixels;
  std::vector<float> covered(std::size_t(cols) * rows, std::numeric_limits<float>::infinity());
  std::vector<char> keep(instances.size(), 1);
  for (std::size_t i : order) {
    const Projected& q = p[i];
    if (!q.cullable) continue;
    const int c0 = std::max(0, int(std::floor((q.x - q.outer) / kCellPixels))),
              c1 = std::min(cols - 1, int(std::floor((q.x + q.outer) / kCellPixels))),
              r0 = std::max(0, int(std::floor((q.y - q.outer) / kCellPixels))),
              r1 = std::min(rows - 1, int(std::floor((q.y + q.outer) / kCellPixels)));
    bool visible = false;
    for (int r = r0; r <= r1 && !visible; ++r)
      for (int c = c0; c <= c1; ++c)
        if (!(covered[std::size_t(r) * cols + c] < q.near_depth)) {
          visible = true;
          break;
        }
    if (!visible) { // every cell is covered nearer, or the sphere is off the image
      keep[i] = 0;
      continue;
    }
    // Cells wholly inside the inscribed square of the inner disc are now covered at cover_depth.
    const double half = q.inner / std::sqrt(2.0);
    if (half < kCellPixels) continue;
    const int d0 = std::max(0, int(std::ceil((q.x - half) / kCellPixels))),
              d1 = std::min(cols, int(std::floor((q.x + half) / kCellPixels))),
              e0 = std::max(0, int(std::ceil((q.y - half) / kCellPixels))),
              e1 = std::min(rows, int(std::floor((q.y + half) / kCellPixels)));
    for (int r = e0; r < e1; ++r)
      for (int c = d0; c < d1; ++c) {
        float& cell = covered[std::size_t(r) * cols + c];
        cell = std::min(cell, float(q.cover_depth));
      }
  }
  std::vector<SphereInstance> out;
  out.reserve(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i)
    if (keep[i]) out.push_back(instances[i]);
  return out;
}

} // namespace perigran::render
