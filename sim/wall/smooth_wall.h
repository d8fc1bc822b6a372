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
#pragma once
#include <cmath>

#include "scene/scene.h"

namespace perigran {

class SmoothWall {
public:
  explicit SmoothWall(const Scene& scene)
      : a_(scene.tube.a), b_(scene.derived.b), c_(scene.derived.c), lambda_(scene.tube.wavelength),
        k_(2 * M_PI / scene.tube.wavelength) {}

  void update(double t) {
    time_ = t;
    phase_ = k_ * std::fmod(c_ * t, lambda_);
  }
  double time() const { return time_; }
  double surface(double z) const { return a_ + b_ * std::sin(phase_ + k_ * z); }
  double mean_radius() const { return a_; }
  double amplitude() const { return b_; }

  // The nearest surface point's height z* for a centre at (r, z).
  double nearest_height(double r, double z) const {
    double zp = z;
    for (int iteration = 0; iteration < 4; ++iteration) {
      const double s = std::sin(phase_ + k_ * zp), c = std::cos(phase_ + k_ * zp);
      const double S = a_ + b_ * s, dS = b_ * k_ * c, d2S = -b_ * k_ * k_ * s;
      const double g = -(r - S) * dS - (z - zp);
      const double dg = 1 + dS * dS - (r - S) * d2S;
      zp -= g / dg;
    }
    return zp;
  }

  // Calls visit(0, dx, r2, sigma, v_wall) if the sphere touches the surface; dx = δ n has the
  // length of the signed distance (clamped at 1e-9 for a centre beyond the surface, which the
  // escape guard reports), σ = d_i/2.
  template <class Visit>
  void for_each_contact(double x, double y, double z, double /*theta*/, double d_i, Visit&& visit) const {
    const double sigma = 0.5 * d_i;
    const double r = std::sqrt(x * x + y * y);
    if (r + sigma <= a_ - std::fabs(b_)) return; // cannot reach the narrowest point
    const double zp = nearest_height(r, z);
    const double s = std::sin(phase_ + k_ * zp), c = std::cos(phase_ + k_ * zp);
    const double S = a_ + b_ * s, dS = b_ * k_ * c;
    const double cos_t = r > 1e-12 ? x / r : 1.0, sin_t = r > 1e-12 ? y / r : 0.0;
    const double norm = 1.0 / std::sqrt(1 + dS * dS);
    const double n[3] = {-cos_t * norm, -sin_t * norm, dS * norm};
    const double delta = ((r - S) * -1.0) * norm + (z - zp) * dS * norm; // (centre − P)·n
    if (delta >= sigma) return;
    const double length = std::max(delta, 1e-9);
    const double dx[3] = {length * n[0], length * n[1], length * n[2]};
    const double S_dot = b_ * k_ * c_ * c; // ∂S/∂t at the contact point
    const double v_wall[3] = {S_dot * cos_t, S_dot * sin_t, 0.0};
    visit(std::int64_t{0}, dx, length * length, sigma, v_wall);
  }

private:
  double a_, b_, c_, lambda_, k_;
  double time_ = 0, phase_ = 0;
};

} // namespace perigran
