// The tube wall: N_w = N'_w × N_l spheres of diameter d on the appendix's nearly hexagonal
// (θ, z) lattice. Layer k sits at z_k = k L / N_l; sphere j of layer k at θ = (j + (k mod
// 2)/2)·2π/N'_w. Each sphere's radial position follows Eq. (sinusoidal motion),
//   r(t; z) = (a + d/2) + b sin(2π (c t + z) / λ),
// and θ, z never change. The radius depends on the layer only, so update(t) costs one sincos plus
// N_l multiply-adds (an angle-addition table), not N_w trigonometric evaluations.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/scene/scene.h"
#include "sim/wall/wall_frame.h"

namespace perigran {

// atan2 to within 2.1e-4 rad (a 7th-order polynomial on [0, 1] and octant folding), about
// four times cheaper than std::atan2. It only places the azimuth window, which is widened by
// kAzimuthSlack; the contacts themselves use exact distances.
inline double approximate_atan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  const double big = std::max(ax, ay), small = std::min(ax, ay);
  const double a = big > 0 ? small / big : 0.0;
  const double s = a * a;
  double r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * a + a;
  if (ay > ax) r = M_PI_2 - r;
  if (x < 0) r = M_PI - r;
  return y < 0 ? -r : r;
}
inline constexpr double kAzimuthSlack = 1e-3; // rad, far above the approximation's error

class WallLattice {
public:
  explicit WallLattice(const Scene& scene);

  // Sets the layer radii and radial velocities for time t.
  void update(double t);

  // Eq. (sinusoidal motion) evaluated directly, for checks.
  double radius_formula(double t, double z) const;

  int layers() const { return layers_; }
  int per_layer() const { return per_layer_; }
  std::int64_t size() const { return static_cast<std::int64_t>(layers_) * per_layer_; }
  double layer_spacing() const { return layer_spacing_; }
  double mean_radius() const { return mean_radius_; }
  double wall_diameter() const { return wall_diameter_; }
  double amplitude() const { return amplitude_; }
  double time() const { return time_; }

  double layer_z(int layer) const { return layer * layer_spacing_; }
  double layer_radius(int layer) const { return radius_[layer]; }
  // Azimuth offset of a layer: alternate layers are shifted by half a step.
  double layer_angle_offset(int layer) const { return (layer & 1) ? 0.5 * angle_step_ : 0.0; }

  // Sphere index = layer * per_layer + j.
  Eigen::Vector3d position(std::int64_t index) const;
  Eigen::Vector3d velocity(std::int64_t index) const;
  // Calls visit(wall_key, dx, r2, sigma, v_wall) for every wall sphere overlapping a mobile sphere
  // of diameter d_i centred at (x, y, z) (z in [0, L)): dx = r_i − r_w (unwrapped along z),
  // σ = (d_i + d)/2. Only layers with |z − z_k| < σ are visited and, in each, the azimuths with
  //   |r_i − r_w|² = (R − r)² + 4 r R sin²(Δθ/2) + Δz²  <  σ²   ⇔   sin²(Δθ/2) < s2,
  // a window bounded by Δθ < 2 asin(√s2) ≤ 2(u + (π/2 − 1)u³), u = √s2 (no asin per layer).
  // The azimuth window is placed with approximate_atan2 (below); for_each_contact_near takes θ
  // of the centre from the caller (tests pass the exact one).
  template <class Visit>
  void for_each_contact(double x, double y, double z, double d_i, Visit&& visit) const;
  template <class Visit>
  void for_each_contact_near(double x, double y, double z, double theta, double d_i,
                             Visit&& visit) const;

  // The escape guard: a centre farther from the axis than the wall spheres' centres has left the
  // tube. The radius at z is interpolated between layers (to within b (2π/λ)² l_z²/8 ≈ 0.002 d):
  // no trigonometry. Below escape_free_radius() no centre can have left.
  double escape_radius(double z) const {
    const double u = z * (1.0 / layer_spacing_);
    const int k = std::clamp(static_cast<int>(std::floor(u)), 0, layers_ - 1);
    const int k1 = k + 1 == layers_ ? 0 : k + 1;
    const double f = u - k;
    return (1 - f) * radius_[k] + f * radius_[k1];
  }
  double escape_free_radius() const { return mean_radius_ - std::fabs(amplitude_); }

  // The frame: every sphere at the current time, layer by layer.
  void frame(WallFrame& out) const;

  // For the stability bound (Scene::derived.dt_stable): the normal stiffness a sphere pressed a
  // depth δ into the lattice feels, k π(2δ − δ²)/A with A = l_θ l_z the area per wall sphere
  // (about 18 springs at once at δ = 0.2 d on the paper's lattice).
  double pressed_stiffness(double k, double depth) const;

private:
  int layers_, per_layer_;
  double length_, wavelength_, speed_, amplitude_, mean_radius_;
  double layer_spacing_, angle_step_;
  double wall_diameter_;
  double arc_spacing_; // 2π (a + d/2) / N'_w, the lattice's spacing where a sphere touches it
  double time_ = 0;
  std::vector<double> phase_cos_, phase_sin_; // cos, sin of 2π z_k / λ
  std::vector<double> radius_, radial_velocity_;
  std::vector<double> cos_[2], sin_[2];
};

template <class Visit>
void WallLattice::for_each_contact(double x, double y, double z, double d_i, Visit&& visit) const {
  for_each_contact_near(x, y, z, approximate_atan2(y, x), d_i, visit);
}

template <class Visit>
void WallLattice::for_each_contact_near(double x, double y, double z, double theta, double d_i,
                                        Visit&& visit) const {
  const double sigma = 0.5 * (d_i + wall_diameter_); // tube.wall_diameter (the paper's d = 1)
  const double cut2 = sigma * sigma;
  const double r = std::sqrt(x * x + y * y);
  const double dz = layer_spacing_, inv_step = 1.0 / angle_step_;
  const int k_lo = static_cast<int>(std::ceil((z - sigma) / dz));
  const int k_hi = static_cast<int>(std::floor((z + sigma) / dz));
  for (int kk = k_lo; kk <= k_hi; ++kk) {
    const int layer = kk < 0 ? kk + layers_ : (kk >= layers_ ? kk - layers_ : kk);
    const double delta_z = z - kk * dz; // unwrapped layer height: no minimum image needed
    const double R = radius_[layer];
    const double dr = R - r;
    const double remaining = cut2 - delta_z * delta_z - dr * dr;
    if (remaining <= 0) continue;
    int j_lo, j_hi;
    const double s2 = r > 1e-12 ? remaining / (4 * r * R) : 2.0;
    if (s2 >= 1.0) {
      j_lo = 0, j_hi = per_layer_ - 1;
    } else {
      const double u = std::sqrt(s2);
      const double half_window = 2 * (u + (M_PI / 2 - 1) * u * u * u) + kAzimuthSlack;
      const double offset = layer_angle_offset(layer);
      j_lo = static_cast<int>(std::ceil((theta - half_window - offset) * inv_step));
      j_hi = static_cast<int>(std::floor((theta + half_window - offset) * inv_step));
      if (j_hi - j_lo + 1 >= per_layer_) j_lo = 0, j_hi = per_layer_ - 1;
    }
    const int parity = layer & 1;
    const double Rdot = radial_velocity_[layer];
    const double* cos_table = cos_[parity].data();
    const double* sin_table = sin_[parity].data();
    for (int j = j_lo; j <= j_hi; ++j) {
      const int jj = j < 0 ? j + per_layer_ : (j >= per_layer_ ? j - per_layer_ : j);
      const double c = cos_table[jj], s = sin_table[jj];
      const double dx[3] = {x - R * c, y - R * s, delta_z};
      const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
      if (r2 >= cut2) continue;
      const double v_wall[3] = {Rdot * c, Rdot * s, 0.0};
      visit(static_cast<std::int64_t>(layer) * per_layer_ + jj, dx, r2, sigma, v_wall);
    }
  }
}

} // namespace perigran
