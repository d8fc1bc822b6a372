// The neighbour loop, written once as a template over the contact law (no virtual call and no
// feature flag per pair). Mobile–mobile pairs come from the slab cell list; mobile–wall pairs
// are found by indexing the wall lattice directly: a sphere at (r, θ, z) can only touch layers
// with |z − z_k| < d and, in each, the few azimuths within the window derived below.
#pragma once
#include <algorithm>
#include <cmath>

#include "neighbor/cell_list.h"
#include "state/particle_state.h"
#include "wall/wall_lattice.h"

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

template <class Law>
void compute_contact_forces(ParticleState& state, const WallLattice& wall, SlabCellList& cells,
                            const Law& law, double length, ContactStats& stats) {
  const std::int64_t n = state.size();
  double* __restrict F = state.force.data();
  const double* __restrict X = state.position.data();
  const double* __restrict V = state.velocity.data();
  std::fill(F, F + 3 * n, 0.0);
  const double cut2 = law.cutoff_squared();
  const double half_length = 0.5 * length;
  std::int64_t contacts = 0;
  double max_overlap = 0;

  cells.build(state.position);
  cells.for_each_candidate_pair([&](std::int32_t i, std::int32_t j) {
    double dx[3] = {X[3 * i] - X[3 * j], X[3 * i + 1] - X[3 * j + 1], X[3 * i + 2] - X[3 * j + 2]};
    if (dx[2] > half_length) dx[2] -= length; // minimum image along the periodic axis
    else if (dx[2] < -half_length) dx[2] += length;
    const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
    if (r2 >= cut2) return;
    const double dv[3] = {V[3 * i] - V[3 * j], V[3 * i + 1] - V[3 * j + 1],
                          V[3 * i + 2] - V[3 * j + 2]};
    double f[3];
    const double xi = law(dx, dv, r2, f);
    F[3 * i] += f[0], F[3 * i + 1] += f[1], F[3 * i + 2] += f[2];
    F[3 * j] -= f[0], F[3 * j + 1] -= f[1], F[3 * j + 2] -= f[2];
    ++contacts;
    max_overlap = std::max(max_overlap, xi);
  });

  const int layers = wall.layers(), per_layer = wall.per_layer();
  const double dz = wall.layer_spacing(), step = wall.angle_step(), inv_step = 1.0 / step;
  const double reach = std::sqrt(cut2);
  for (std::int64_t i = 0; i < n; ++i) {
    const double x = X[3 * i], y = X[3 * i + 1], z = X[3 * i + 2];
    const double r = std::sqrt(x * x + y * y);
    const double theta = approximate_atan2(y, x);
    const int k_lo = static_cast<int>(std::ceil((z - reach) / dz));
    const int k_hi = static_cast<int>(std::floor((z + reach) / dz));
    double fx = 0, fy = 0, fz = 0;
    for (int kk = k_lo; kk <= k_hi; ++kk) {
      const int layer = kk < 0 ? kk + layers : (kk >= layers ? kk - layers : kk);
      const double delta_z = z - kk * dz; // unwrapped layer height: no minimum image needed
      const double R = wall.layer_radius(layer);
      const double dr = R - r;
      // |r_i − r_w|² = (R − r)² + 4 r R sin²(Δθ/2) + Δz²  <  d²   ⇔   sin²(Δθ/2) < s2.
      const double remaining = cut2 - delta_z * delta_z - dr * dr;
      if (remaining <= 0) continue;
      int j_lo, j_hi;
      const double s2 = r > 1e-12 ? remaining / (4 * r * R) : 2.0;
      if (s2 >= 1.0) {
        j_lo = 0, j_hi = per_layer - 1;
      } else {
        // Δθ < 2 asin(√s2) ≤ 2(u + (π/2 − 1)u³), u = √s2: an upper bound without asin.
        const double u = std::sqrt(s2);
        const double half_window = 2 * (u + (M_PI / 2 - 1) * u * u * u) + kAzimuthSlack;
        const double offset = wall.layer_angle_offset(layer);
        j_lo = static_cast<int>(std::ceil((theta - half_window - offset) * inv_step));
        j_hi = static_cast<int>(std::floor((theta + half_window - offset) * inv_step));
        if (j_hi - j_lo + 1 >= per_layer) j_lo = 0, j_hi = per_layer - 1;
      }
      const int parity = layer & 1;
      const double Rdot = wall.layer_radial_velocity(layer);
      for (int j = j_lo; j <= j_hi; ++j) {
        const int jj = j < 0 ? j + per_layer : (j >= per_layer ? j - per_layer : j);
        const double c = wall.cos_theta(parity, jj), s = wall.sin_theta(parity, jj);
        const double dx[3] = {x - R * c, y - R * s, delta_z};
        const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
        if (r2 >= cut2) continue;
        const double dv[3] = {V[3 * i] - Rdot * c, V[3 * i + 1] - Rdot * s, V[3 * i + 2]};
        double f[3];
        const double xi = law(dx, dv, r2, f);
        fx += f[0], fy += f[1], fz += f[2];
        ++contacts;
        max_overlap = std::max(max_overlap, xi);
      }
    }
    F[3 * i] += fx, F[3 * i + 1] += fy, F[3 * i + 2] += fz;
  }
  stats.contacts = contacts;
  stats.max_overlap = max_overlap;
}

} // namespace perigran
