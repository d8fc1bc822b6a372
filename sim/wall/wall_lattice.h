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
#include "sim/simd/padding.h"
#include "sim/wall/wall_contacts.h"
#include "sim/wall/wall_frame.h"

namespace perigran {

// atan2 to within 2.1e-4 rad (a 7th-order polynomial on [0, 1] and octant folding), about
// four times cheaper than std::atan2. It only places the azimuth window, which is widened by
// kAzimuthSlack; the contacts themselves use exact distances.
// The polynomial's coefficients, also used by the search's vector pass (wall_lattice-inl.h).
inline constexpr double kAtan2Poly[3] = {-0.0464964749, 0.15931422, 0.327622764};
inline double approximate_atan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  const double big = std::max(ax, ay), small = std::min(ax, ay);
  const double a = big > 0 ? small / big : 0.0;
  const double s = a * a;
  double r = ((kAtan2Poly[0] * s + kAtan2Poly[1]) * s - kAtan2Poly[2]) * s * a + a;
  if (ay > ax) r = M_PI_2 - r;
  if (x < 0) r = M_PI - r;
  return y < 0 ? -r : r;
}
inline constexpr double kAzimuthSlack = 1e-3; // rad, far above the approximation's error

class WallLattice {
public:
  struct Scratch; // write_contacts' working memory (below)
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
  // The same contacts for every sphere at once, in the same order (sphere by sphere, each as
  // for_each_contact visits them), written as rows (WallContactColumns: i, wall_key, dx, r2,
  // sigma, v_wall) for the centres in the columns of `position` (z in [0, L)) of diameters
  // diameter_of(i). reserve(most, out) is called once, with a bound on the rows, and points `out`
  // at where the first row goes (with room for simd::kPad rows past the bound); returns how many
  // rows it wrote. In stages, each a pass in vectors over arrays (the spheres within reach, their
  // live layers, the touching spheres of the layers' windows) that keeps the survivors of its
  // test without a branch: which layers and candidates survive is not predictable, and a
  // mispredicted branch per candidate stalls the search. The last pass writes the rows of the
  // touching spheres from the lanes that measured them. The passes run in Highway vectors of the
  // tag d's target (sim/simd/lanes.h).
  // scratch: the search's working memory (Scratch, below), the caller's, so that a const wall
  // can be shared.
  template <class D, class Diameter, class Reserve>
  [[gnu::always_inline]] inline std::int32_t
  write_contacts(D d, const Eigen::Matrix3Xd& position, Diameter&& diameter_of, Reserve&& reserve,
                 Scratch& scratch) const;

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
  double inv_angle_step_; // 1 / angle_step_, once: azimuth_window runs for every live layer
  double wall_diameter_;
  double arc_spacing_; // 2π (a + d/2) / N'_w, the lattice's spacing where a sphere touches it
  double time_ = 0;
  std::vector<double> phase_cos_, phase_sin_; // cos, sin of 2π z_k / λ
  std::vector<double> radius_, radial_velocity_;
  std::vector<double> cos_[2], sin_[2];
  // The same tables with a whole ring before and after: entry j + N'_w is sphere j mod N'_w, for
  // j in [−N'_w, 2N'_w) (every window the search places lies there).
  std::vector<double> padded_cos_[2], padded_sin_[2];
  // Where the wall's reach begins, per slab [z_s, z_s+1) between layers (set by update): a centre
  // at (r, z) is within σ of the centre (R_k, z_k) of layer k's spheres, in the (r, z) plane, only
  // if r ≥ R_k − √(σ² − (z − z_k)²). Over the slab the smallest such r is
  //   reach_[s] = min over o ≥ 0 of min(R_{s−o}, R_{s+1+o}) − lift_[o],  lift_[o] = √(σ² − (o
  //   l_z)²),
  // with σ the widest sphere's contact distance (and both σ and the slab widened by kReachSlack,
  // so that rounding cannot matter). A sphere with r below it touches no wall sphere, and its
  // search stops there: most spheres, once the flow has left the wall.
  static constexpr double kReachSlack = 1e-9;
  std::vector<double> lift_, reach_, padded_radius_;

  // The azimuths j_lo … j_hi a layer's search visits for a centre at azimuth theta whose
  // contacts need sin²(Δθ/2) < s2 (the header's window; the whole ring when s2 ≥ 1 or the window
  // covers it). for_each_contact_near places its windows here, and find_windows lane by lane with
  // the same operations, so both searches visit the same spheres.
  // A layer index k in [−N_l, 2N_l) and an azimuth index j in [−N'_w, 2N'_w), folded into one
  // ring (the searches' unwrapped indices: no division).
  int wrap_layer(int k) const { return k < 0 ? k + layers_ : (k >= layers_ ? k - layers_ : k); }
  int wrap_azimuth(int j) const {
    return j < 0 ? j + per_layer_ : (j >= per_layer_ ? j - per_layer_ : j);
  }
  void azimuth_window(double s2, double theta, int layer, int& j_lo, int& j_hi) const {
    j_lo = 0, j_hi = per_layer_ - 1;
    if (s2 >= 1.0) return;
    const double u = std::sqrt(s2), inv_step = inv_angle_step_;
    const double half_window = 2 * (u + (M_PI / 2 - 1) * u * u * u) + kAzimuthSlack;
    const double offset = layer_angle_offset(layer);
    const int a = static_cast<int>(std::ceil((theta - half_window - offset) * inv_step));
    const int c = static_cast<int>(std::floor((theta + half_window - offset) * inv_step));
    if (c - a + 1 < per_layer_) j_lo = a, j_hi = c;
  }

  // write_contacts' stages (wall_lattice-inl.h), each a pass in Highway vectors that lists its
  // survivors without a branch: which spheres, layers and candidates survive is not predictable,
  // and a mispredicted branch per candidate stalls the search.
  //   find_near: the centres within reach (sphere), with r and θ (approximate_atan2); returns
  //     how many;
  //   find_windows: for each of those (with its σ in sigma) the layers k (unwrapped) with
  //     σ² − Δz² − (R_k − r)² > 0 (entry_*), and each such live layer's window j_lo … j_hi;
  //     returns a bound on the rows: the windows' lengths, each rounded up to whole vectors;
  //   write_hits: the spheres j of each window with |r_i − r_w|² < σ², as rows; returns how many.
  // Each in Highway vectors of D's target (one definition a target: wall_lattice-inl.h).
public:
  // write_contacts' working memory, kept by the caller from one search to the next.
  struct Scratch {
    std::vector<double> x, y, z, r_all, theta_all;       // every sphere, padded to whole vectors
    std::vector<std::int32_t> sphere;                    // the spheres within reach …
    std::vector<double> r, sigma, theta;                 // … and theirs
    std::vector<std::int32_t> entry_sphere, entry_layer; // live layers: (near index, k) …
    std::vector<double> entry_remaining, entry_R, entry_r, entry_theta; // … σ² − Δz² − Δr², R, r, θ
    std::vector<std::int32_t> entry_j_lo, entry_j_hi;                   // … and its window
    std::int32_t live = 0; // how many find_windows listed
  };

private:
  template <class D> std::int32_t find_near(D, const double* X, std::int32_t n, Scratch& b) const;
  template <class D>
  std::int32_t find_windows(D, const double* X, std::int32_t near, Scratch& b) const;
  template <class D>
  std::int32_t write_hits(D, const double* X, const WallContactColumns& out,
                          const Scratch& b) const;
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
  const double dz = layer_spacing_;
  const int k_lo = static_cast<int>(std::ceil((z - sigma) / dz));
  const int k_hi = static_cast<int>(std::floor((z + sigma) / dz));
  for (int kk = k_lo; kk <= k_hi; ++kk) {
    const int layer = wrap_layer(kk);
    const double delta_z = z - kk * dz; // unwrapped layer height: no minimum image needed
    const double R = radius_[layer];
    const double dr = R - r;
    const double remaining = cut2 - delta_z * delta_z - dr * dr;
    if (remaining <= 0) continue;
    int j_lo, j_hi;
    azimuth_window(r > 1e-12 ? remaining / (4 * r * R) : 2.0, theta, layer, j_lo, j_hi);
    const int parity = layer & 1;
    const double Rdot = radial_velocity_[layer];
    const double* cos_table = cos_[parity].data();
    const double* sin_table = sin_[parity].data();
    for (int j = j_lo; j <= j_hi; ++j) {
      const int jj = wrap_azimuth(j);
      const double c = cos_table[jj], s = sin_table[jj];
      const double dx[3] = {x - R * c, y - R * s, delta_z};
      const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
      if (r2 >= cut2) continue;
      const double v_wall[3] = {Rdot * c, Rdot * s, 0.0};
      visit(static_cast<std::int64_t>(layer) * per_layer_ + jj, dx, r2, sigma, v_wall);
    }
  }
}

template <class D, class Diameter, class Reserve>
std::int32_t WallLattice::write_contacts(D d, const Eigen::Matrix3Xd& position,
                                         Diameter&& diameter_of, Reserve&& reserve,
                                         Scratch& b) const {
  const auto n = static_cast<std::int32_t>(position.cols());
  const double* X = position.data();
  // 1. The spheres within the wall's reach, with their contact distances.
  const std::int32_t near = find_near(d, X, n, b);
  b.sigma.resize(near);
  for (std::int32_t s = 0; s < near; ++s)
    b.sigma[s] = 0.5 * (diameter_of(b.sphere[s]) + wall_diameter_);
  // 2. Their live layers and the layers' windows; 3. the touching spheres of the windows, in
  // order, as rows.
  WallContactColumns out;
  reserve(static_cast<std::size_t>(find_windows(d, X, near, b)), out);
  return write_hits(d, X, out, b);
}

} // namespace perigran
