// The smooth-wall variant: the tube's inner surface as the analytic surface of revolution
//   S(t, z) = a + b sin(2π(ct + z)/λ)
// (the envelope the lattice's spheres present to a sphere, r(t; z) − d/2), with contact at the
// nearest point of the surface. The cheaper approximation of the paper's wall: no lattice
// corrugation, one contact per sphere.
//
// Nearest point: in the meridian plane through the sphere's centre (r, z), minimise
// D(z') = (r − S(z'))² + (z − z')²; Newton on g(z') = −(r − S)S' − (z − z') with
// g' = 1 + S'² − (r − S)S'', from z' = z (|S'| ≤ 2πb/λ is small, so it converges in a few steps).
// Inward normal n = (−cos θ, −sin θ, S')/√(1 + S'²); signed distance δ = (centre − P)·n;
// overlap ξ = d_i/2 − δ. The surface point moves radially with Ṡ (θ and z of the wall's material
// never change).
//
// Contact law, matched to the lattice it replaces (weigh()): a sphere pressed ξ into the lattice
// meets the wall-sphere centres, areal density ν on the centre surface r = S + d_w/2, that lie
// within σ = (d_i + d_w)/2 of its centre. Treating them as a continuum on a plane at distance
// h = σ − ξ, each one at lateral distance ρ pushes with k(σ − √(ρ² + h²)), so
//   F(ξ) = k ν ∫₀^√(σ²−h²) 2πρ (σ − √(ρ² + h²)) dρ = k π ν (σ ξ² − ⅔ ξ³),
//   U(ξ) = ∫ F dξ = k π ν (σ ξ³/3 − ξ⁴/6),   n(ξ) = π ν (2σ ξ − ξ²) springs (and dashpots) at once,
// with ν = N'_w / (2π R Δz) at the contact's radius R = S + d_w/2 (N'_w spheres a layer, layers Δz
// apart). One spring k ξ would be too soft by a factor π ν σ ξ (≈ 8 at ξ = 0.2 on the paper's
// lattice), and the spheres it let through left the tube: the weights make the one contact carry
// the force, damping and energy of the n(ξ) it stands for. The corrugation of the lattice (the
// force's dependence on where the sphere sits between wall spheres) is what the surface leaves out.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/scene/scene.h"
#include "sim/simd/padding.h"
#include "sim/wall/wall_contacts.h"
#include "sim/wall/wall_frame.h"

namespace perigran {

class SmoothWall {
public:
  struct Scratch; // write_contacts' working memory (below)
  explicit SmoothWall(const Scene& scene)
      : a_(scene.tube.a), b_(scene.derived.b), c_(scene.derived.c), lambda_(scene.tube.wavelength),
        k_(2 * M_PI / scene.tube.wavelength), length_(scene.tube.length),
        wall_diameter_(scene.tube.wall_diameter),
        // π ν R: the areal density of wall centres times π, times the radius they sit at
        pi_nu_radius_(M_PI * scene.derived.per_layer /
                      (2 * M_PI * (scene.tube.length / scene.derived.layers))),
        spacing_(scene.tube.length / kTable), base_sin_(kTable + 1), base_cos_(kTable + 1),
        sin_(kTable + 1), cos_(kTable + 1) {
    for (int j = 0; j <= kTable; ++j) {
      base_sin_[j] = std::sin(k_ * j * spacing_);
      base_cos_[j] = std::cos(k_ * j * spacing_);
    }
    update(0.0);
  }

  // sin and cos of phase + k z on a grid along the tube, by angle addition: no trigonometry per
  // sphere (it rotates the nearest grid value by the small remaining angle, see rotate()).
  void update(double t) {
    time_ = t;
    phase_ = k_ * std::fmod(c_ * t, lambda_);
    const double sp = std::sin(phase_), cp = std::cos(phase_);
    for (int j = 0; j <= kTable; ++j) {
      sin_[j] = sp * base_cos_[j] + cp * base_sin_[j];
      cos_[j] = cp * base_cos_[j] - sp * base_sin_[j];
    }
  }
  double time() const { return time_; }
  double surface(double z) const { return a_ + b_ * std::sin(phase_ + k_ * z); }
  double mean_radius() const { return a_; }
  double amplitude() const { return b_; }

  // The escape guard: a centre beyond the surface has left the tube (one sine, only for the few
  // centres farther out than escape_free_radius()).
  // As for the lattice, a centre has left once it is beyond the wall spheres' centres, the
  // surface S + d_w/2 (the matched law holds up to there).
  double escape_radius(double z) const { return surface(z) + 0.5 * wall_diameter_; }
  double escape_free_radius() const { return a_ - std::fabs(b_) + 0.5 * wall_diameter_; }

  // The frame: the surface at the current time, triangulated on a grid of kFrameAround points
  // around by one ring per 0.25 d along the tube (the first ring repeated at z = L, so the tube is
  // closed in a picture), with the radial velocity Ṡ of each vertex.
  void frame(WallFrame& out) const {
    const int around = kFrameAround;
    const int rings = std::max(2, static_cast<int>(std::ceil(length_ / 0.25))) + 1;
    out.sphere_diameter = 0;
    out.points.resize(3, static_cast<std::int64_t>(around) * rings);
    out.velocities.resize(3, out.points.cols());
    out.triangles.clear();
    for (int k = 0; k < rings; ++k) {
      const double z = length_ * k / (rings - 1);
      const double S = surface(z), S_dot = b_ * k_ * c_ * std::cos(phase_ + k_ * z);
      for (int j = 0; j < around; ++j) {
        const double theta = 2 * M_PI * j / around;
        const std::int64_t p = static_cast<std::int64_t>(k) * around + j;
        out.points.col(p) << static_cast<float>(S * std::cos(theta)),
            static_cast<float>(S * std::sin(theta)), static_cast<float>(z);
        out.velocities.col(p) << static_cast<float>(S_dot * std::cos(theta)),
            static_cast<float>(S_dot * std::sin(theta)), 0.0f;
        if (k + 1 == rings) continue;
        const std::int64_t right = static_cast<std::int64_t>(k) * around + (j + 1) % around;
        out.triangles.insert(out.triangles.end(),
                             {p, right, p + around, right, right + around, p + around});
      }
    }
  }

  // For the stability bound: one spring per sphere, so a pressed sphere feels k itself.
  // dF/dξ of the matched law at the mean radius: k π ν (2σ δ − 2δ²) for a sphere of the paper's
  // size (σ = (1 + d_w)/2); at most the lattice's k π ν (2σδ − δ²), which bounds the time step.
  double pressed_stiffness(double k, double depth) const {
    const double sigma = 0.5 * (1 + wall_diameter_);
    const double pi_nu = pi_nu_radius_ / (a_ + 0.5 * wall_diameter_);
    return k * pi_nu * (2 * sigma * depth - 2 * depth * depth);
  }

  // The matched law's weights for a contact the loop has measured (g.xi, g.sigma = (d_i + d_w)/2,
  // g.dx from the point of S + d_w/2 to the centre (x, y, ·)): the n(ξ)-fold dashpot, and the
  // spring and energy factors that turn k ξ and k ξ²/2 into F(ξ) and U(ξ) above.
  template <class Geometry> void weigh(Geometry& g, double x, double y) const {
    const double radius = std::hypot(x - g.dx[0], y - g.dx[1]); // of the wall centres there
    const double pi_nu = pi_nu_radius_ / radius;
    const double sigma = g.sigma, xi = std::min(g.xi, sigma);
    g.spring_weight = pi_nu * xi * (sigma - 2.0 / 3.0 * xi);
    g.dashpot_weight = pi_nu * xi * (2 * sigma - xi);
    g.energy_weight = pi_nu * xi * (2.0 / 3.0 * sigma - xi / 3.0);
  }

  // (sin, cos) of angle + x for small x (|x| < 0.5: Taylor series, error below 1e-12). The
  // factors 1/((2m)(2m+1)) and 1/((2m−1)(2m)) are multiplied, not divided by: nine divisions in a
  // dependent chain, four times a sphere, were a third of the smooth wall's step.
  // Nested from the innermost factor: sin x = x (1 − x²/6 (1 − x²/20 (…))), cos x = 1 − x²/2 (…).
  static constexpr double kSinFactors[4] = {1.0 / 6, 1.0 / 20, 1.0 / 42, 1.0 / 72};
  static constexpr double kCosFactors[5] = {1.0 / 2, 1.0 / 12, 1.0 / 30, 1.0 / 56, 1.0 / 90};
  static void rotate(double& s, double& c, double x) {
    const double x2 = x * x;
    double sx = 1, cx = 1;
    for (int m = 3; m >= 0; --m)
      sx = 1 - x2 * kSinFactors[m] * sx;
    for (int m = 4; m >= 0; --m)
      cx = 1 - x2 * kCosFactors[m] * cx;
    sx *= x;
    const double s0 = s;
    s = s0 * cx + c * sx;
    c = c * cx - s0 * sx;
  }
  // sin and cos of phase + k z for z in [0, L] from the grid.
  void phase_at(double z, double& s, double& c) const {
    const int j = std::clamp(static_cast<int>(z / spacing_), 0, kTable);
    s = sin_[j];
    c = cos_[j];
    rotate(s, c, k_ * (z - j * spacing_));
  }

  // The nearest surface point's height z* = z + δ for a centre at (r, z). One sincos per sphere:
  // the iterations rotate (sin, cos) of A = phase + k z by the small angle kδ (|kδ| ≤ 2π σ/λ),
  // whose sine and cosine come from short Taylor series (error below 1e-12 for |kδ| < 0.5).
  struct Nearest {
    double z, s, c; // z*, sin and cos of phase + k z*
  };
  Nearest nearest(double r, double z, double sA, double cA) const {
    double delta = 0, s = sA, c = cA;
    for (int iteration = 0; iteration < 3; ++iteration) {
      const double S = a_ + b_ * s, dS = b_ * k_ * c, d2S = -b_ * k_ * k_ * s;
      const double g = -(r - S) * dS + delta; // −(r − S)S' − (z − z'), z' = z + δ
      const double dg = 1 + dS * dS - (r - S) * d2S;
      delta -= g / dg;
      s = sA, c = cA;
      rotate(s, c, k_ * delta);
    }
    return {z + delta, s, c};
  }

  // Every sphere's contact, sphere by sphere, as rows (WallContactColumns; key 0), as the
  // lattice's write_contacts writes them: reserve(most, out) once, then the rows; returns how many.
  // The spheres are measured several at a time (find_contacts, smooth_wall-inl.h: Highway vectors
  // of d's target, lane by lane the operations of for_each_contact in its order, so the same bits),
  // then written in order.
  template <class D, class Diameter, class Reserve>
  [[gnu::always_inline]] std::int32_t write_contacts(D d, const Eigen::Matrix3Xd& position,
                                                     Diameter&& diameter_of, Reserve&& reserve,
                                                     Scratch& b) const {
    const auto n = static_cast<std::int32_t>(position.cols());
    b.diameter.resize(static_cast<std::size_t>(n) + simd::kPad);
    for (std::int32_t i = 0; i < n; ++i)
      b.diameter[i] = diameter_of(i);
    const std::int32_t touching = find_contacts(d, position.data(), n, b);
    WallContactColumns out;
    reserve(static_cast<std::size_t>(touching), out);
    for (std::int32_t t = 0; t < touching; ++t) {
      const std::int32_t u = b.sphere[t], i = b.near[u]; // u: the place in find_contacts' list
      out.sphere[t] = i, out.key[t] = 0;
      out.dx[t] = b.dx[u], out.dy[t] = b.dy[u], out.dz[t] = b.dz[u], out.r2[t] = b.r2[u];
      out.sigma[t] = 0.5 * (b.diameter[i] + wall_diameter_);
      out.vx[t] = b.vx[u], out.vy[t] = b.vy[u], out.vz[t] = 0.0;
    }
    return touching;
  }

  // Calls visit(0, dx, r2, sigma, v_wall) if the sphere touches the surface. Measured, as the
  // lattice's contacts are, from the surface its wall spheres' centres span, S + d_w/2 (parallel
  // to S, same normal n): dx = (δ + d_w/2) n, σ = (d_i + d_w)/2, so the overlap ξ = σ − |dx| =
  // d_i/2 − δ is the sphere's depth below S, and the overlap share ξ/σ the guards read is the
  // lattice's. |dx| is clamped at 1e-9 for a centre beyond the wall centres (the escape guard
  // reports it).
  template <class Visit>
  void for_each_contact(double x, double y, double z, double d_i, Visit&& visit) const {
    const double reach = 0.5 * d_i; // a contact needs δ < d_i/2
    const double sigma = 0.5 * (d_i + wall_diameter_);
    const double r = std::sqrt(x * x + y * y);
    if (r + reach <= a_ - std::fabs(b_)) return; // cannot reach the narrowest point
    double sA, cA;
    phase_at(z, sA, cA);
    // A touching sphere lies within reach of the surface, at a point within reach of z, where the
    // surface's slope is at most m = min(|b| k, |S'(z)| + reach |b| k²) (|S''| ≤ |b| k²). Below
    // the surface by h = S(z) − r > 0, a centre is then at least h / √(1 + m²) from it (the
    // surface stays above the cone of slope m through (S(z), z)): no contact if h² ≥ reach² (1 +
    // m²) (kCone: a margin for the nearest point's iterations). (The bound S(z) − reach |b| k let
    // through about 120 of the paper's 200 spheres later, for about 38 contacts.)
    const double slope =
        std::min(std::fabs(b_) * k_, std::fabs(b_ * k_ * cA) + reach * std::fabs(b_) * k_ * k_);
    const double h = a_ + b_ * sA - r;
    if (h > 0 && h * h >= reach * reach * (1 + slope * slope) * kCone) return;
    const Nearest p = nearest(r, z, sA, cA);
    const double S = a_ + b_ * p.s, dS = b_ * k_ * p.c;
    const double cos_t = r > 1e-12 ? x / r : 1.0, sin_t = r > 1e-12 ? y / r : 0.0;
    const double norm = 1.0 / std::sqrt(1 + dS * dS);
    const double n[3] = {-cos_t * norm, -sin_t * norm, dS * norm};
    const double delta = (-(r - S) + (z - p.z) * dS) * norm; // (centre − P)·n
    if (delta >= reach) return;
    const double length = std::max(delta + 0.5 * wall_diameter_, 1e-9);
    const double dx[3] = {length * n[0], length * n[1], length * n[2]};
    const double S_dot = b_ * k_ * c_ * p.c; // ∂S/∂t at the contact point
    const double v_wall[3] = {S_dot * cos_t, S_dot * sin_t, 0.0};
    visit(std::int64_t{0}, dx, length * length, sigma, v_wall);
  }

  // write_contacts' working memory, kept by the caller from one search to the next (a const wall
  // can then be shared): find_contacts' work, from the centres (x, y, z) and diameters it is
  // given: the spheres the surface may reach (near, in order) and their inputs side by side
  // (near_*: centre, reach, r and (sin, cos) of phase + k z); per place u in that list the
  // contact's dx, r2 and the wall's velocity there; and the places of the touching ones, in order
  // (sphere).
  struct Scratch {
    std::vector<double> x, y, z, diameter;
    std::vector<double> near_x, near_y, near_z, near_reach, near_r, near_sA, near_cA;
    std::vector<double> dx, dy, dz, r2, vx, vy;
    std::vector<std::int32_t> near, sphere;
  };

private:
  static constexpr int kTable = 512; // grid points along L (spacing 0.1 d for L = 50)
  static constexpr int kGroup = 4;   // vectors find_contacts' nearest-point step takes together
  static constexpr double kCone = 1 + 1e-6; // for_each_contact's reach test: see there
  // In Highway vectors of D's target (one definition a target: smooth_wall-inl.h).
  template <class D>
  std::int32_t find_contacts(D, const double* X, std::int32_t n, Scratch& b) const;
  static constexpr int kFrameAround = 48;
  double a_, b_, c_, lambda_, k_, length_, wall_diameter_, pi_nu_radius_, spacing_;
  double time_ = 0, phase_ = 0;
  std::vector<double> base_sin_, base_cos_, sin_, cos_;
};

} // namespace perigran
