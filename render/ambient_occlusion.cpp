#include "render/ambient_occlusion.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace perigran::render {

double occlusion_share(double receiver_radius, double occluder_radius, double distance) {
  if (distance <= 1e-12) return 0.0;
  const double gap = distance - receiver_radius - occluder_radius;
  const double fade = std::clamp(1.0 - gap / receiver_radius, 0.0, 1.0);
  const double s = std::min(1.0, occluder_radius / distance);
  return 0.5 * (1.0 - std::sqrt(1.0 - s * s)) * fade;
}

namespace {

// Uniform grid over a set of sphere centres, built by counting sort so each frame costs two
// passes and no per-cell allocation.
class CellGrid {
public:
  CellGrid(const std::vector<Vec3>& points, double cell_size) : cell_size_(cell_size) {
    if (points.empty()) return;
    lower_ = upper_ = points.front();
    for (const Vec3& p : points) {
      lower_ = {std::min(lower_.x, p.x), std::min(lower_.y, p.y), std::min(lower_.z, p.z)};
      upper_ = {std::max(upper_.x, p.x), std::max(upper_.y, p.y), std::max(upper_.z, p.z)};
    }
    for (int a = 0; a < 3; ++a) {
      const double extent = a == 0   ? upper_.x - lower_.x
                            : a == 1 ? upper_.y - lower_.y
                                     : upper_.z - lower_.z;
      counts_[a] = std::max(1, int(extent / cell_size_) + 1);
    }
    start_.assign(std::size_t(counts_[0]) * counts_[1] * counts_[2] + 1, 0);
    std::vector<int> cell_of(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      cell_of[i] = cell_index(cell_coordinates(points[i]));
      ++start_[cell_of[i] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c)
      start_[c] += start_[c - 1];
    order_.resize(points.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i)
      order_[fill[cell_of[i]]++] = int(i);
  }

  // Calls visit(index) for every point in the cells overlapping the cube of half-size
  // cell_size around p.
  template <class Visit> void for_each_near(Vec3 p, Visit&& visit) const {
    if (order_.empty()) return;
    const auto c = cell_coordinates(p);
    for (int i = c[0] - 1; i <= c[0] + 1; ++i)
      for (int j = c[1] - 1; j <= c[1] + 1; ++j)
        for (int k = c[2] - 1; k <= c[2] + 1; ++k) {
          if (i < 0 || j < 0 || k < 0 || i >= counts_[0] || j >= counts_[1] || k >= counts_[2])
            continue;
          const int cell = cell_index({i, j, k});
          for (int n = start_[cell]; n < start_[cell + 1]; ++n)
            visit(order_[n]);
        }
  }

private:
  std::array<int, 3> cell_coordinates(Vec3 p) const {
    return {int(std::floor((p.x - lower_.x) / cell_size_)),
            int(std::floor((p.y - lower_.y) / cell_size_)),
            int(std::floor((p.z - lower_.z) / cell_size_))};
  }
  int cell_index(std::array<int, 3> c) const {
    const int i = std::clamp(c[0], 0, counts_[0] - 1), j = std::clamp(c[1], 0, counts_[1] - 1),
              k = std::clamp(c[2], 0, counts_[2] - 1);
    return (k * counts_[1] + j) * counts_[0] + i;
  }

  double cell_size_;
  Vec3 lower_, upper_;
  std::array<int, 3> counts_{1, 1, 1};
  std::vector<int> start_, order_;
};

double largest_radius(const SphereSet& set) {
  double r = 0;
  for (double v : set.radii)
    r = std::max(r, v);
  return r;
}

} // namespace

OcclusionVectors estimate_occlusion(const ParticleFrame& frame) {
  const SphereSet& moving = frame.transported;
  const SphereSet& wall = frame.wall;
  OcclusionVectors out;
  out.transported.assign(moving.size(), Vec3{});
  out.wall.assign(wall.size(), Vec3{});
  if (moving.size() == 0) return out;
  const double r_max = std::max(largest_radius(moving), largest_radius(wall));
  // Shares fade out at a gap of one radius, so neighbours beyond 3 r_max never contribute.
  const double reach = std::max(3.0 * r_max, 1e-6);

  auto accumulate = [&](std::size_t i, const SphereSet& others, std::vector<Vec3>& others_out,
                        std::size_t j, bool symmetric) {
    const Vec3 d = others.centres[j] - moving.centres[i];
    const double distance = length(d);
    if (distance <= 1e-12 || distance > reach) return;
    const Vec3 unit = (1.0 / distance) * d;
    out.transported[i] =
        out.transported[i] + occlusion_share(moving.radii[i], others.radii[j], distance) * unit;
    if (symmetric)
      others_out[j] =
          others_out[j] - occlusion_share(others.radii[j], moving.radii[i], distance) * unit;
  };

  const CellGrid moving_grid(moving.centres, reach);
  for (std::size_t i = 0; i < moving.size(); ++i)
    moving_grid.for_each_near(moving.centres[i], [&](int j) {
      if (std::size_t(j) != i) accumulate(i, moving, out.transported, std::size_t(j), false);
    });
  const CellGrid wall_grid(wall.centres, reach);
  for (std::size_t i = 0; i < moving.size(); ++i)
    wall_grid.for_each_near(moving.centres[i],
                            [&](int j) { accumulate(i, wall, out.wall, std::size_t(j), true); });
  return out;
}

} // namespace perigran::render
