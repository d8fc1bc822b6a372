// The neighbour loop, written once as a template over the contact law, the sphere sizes and the
// wall model (no virtual call and no feature flag per pair: the Simulation picks one
// instantiation when the scene is loaded). Mobile–mobile pairs come from the slab cell list;
// wall contacts from the wall model's own search (the lattice is indexed directly).
#pragma once
#include <algorithm>
#include <cmath>

#include "sim/neighbor/cell_list.h"
#include "sim/state/particle_state.h"
#include "sim/wall/wall_lattice.h"

namespace perigran {

// Every sphere has diameter d (the paper): σ_ij = d, folded into constants by the compiler.
struct UniformSizes {
  double d = 1.0;
  void bind(const ParticleState&) {}
  double pair(std::int64_t, std::int64_t) const { return d; }
  double of(std::int64_t) const { return d; }
};

// Polydisperse: σ_ij = (d_i + d_j)/2.
struct PerSphereSizes {
  const double* diameter = nullptr;
  void bind(const ParticleState& s) { diameter = s.diameter.data(); }
  double pair(std::int64_t i, std::int64_t j) const { return 0.5 * (diameter[i] + diameter[j]); }
  double of(std::int64_t i) const { return diameter[i]; }
};

template <class Law, class Sizes, class Wall>
void compute_contact_forces(ParticleState& state, const Wall& wall, SlabCellList& cells, Law& law,
                            Sizes sizes, double length, ContactStats& stats) {
  const std::int64_t n = state.size();
  double* __restrict F = state.force.data();
  const double* __restrict X = state.position.data();
  std::fill(F, F + 3 * n, 0.0);
  law.bind(state);
  sizes.bind(state);
  const double half_length = 0.5 * length;
  std::int64_t contacts = 0;
  double max_overlap = 0, max_share = 0;

  cells.build(state.position);
  cells.for_each_candidate_pair([&](std::int32_t i, std::int32_t j) {
    double dx[3] = {X[3 * i] - X[3 * j], X[3 * i + 1] - X[3 * j + 1], X[3 * i + 2] - X[3 * j + 2]};
    if (dx[2] > half_length) dx[2] -= length; // minimum image along the periodic axis
    else if (dx[2] < -half_length) dx[2] += length;
    const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
    const double sigma = sizes.pair(i, j);
    if (r2 >= sigma * sigma) return;
    double f[3];
    const double xi = law.mobile(i, j, dx, r2, sigma, f);
    F[3 * i] += f[0], F[3 * i + 1] += f[1], F[3 * i + 2] += f[2];
    F[3 * j] -= f[0], F[3 * j + 1] -= f[1], F[3 * j + 2] -= f[2];
    ++contacts;
    max_overlap = std::max(max_overlap, xi);
    max_share = std::max(max_share, xi / sigma);
  });

  for (std::int64_t i = 0; i < n; ++i) {
    const double x = X[3 * i], y = X[3 * i + 1], z = X[3 * i + 2];
    double fx = 0, fy = 0, fz = 0;
    const double theta = Wall::kNeedsAzimuth ? approximate_atan2(y, x) : 0.0;
    wall.for_each_contact(x, y, z, theta, sizes.of(i),
                          [&](std::int64_t key, const double dx[3], double r2, double sigma,
                              const double v_wall[3]) {
                            double f[3];
                            const double xi = law.wall(i, key, dx, r2, sigma, v_wall, f);
                            fx += f[0], fy += f[1], fz += f[2];
                            ++contacts;
                            max_overlap = std::max(max_overlap, xi);
                            max_share = std::max(max_share, xi / sigma);
                          });
    F[3 * i] += fx, F[3 * i + 1] += fy, F[3 * i + 2] += fz;
  }
  law.end_evaluation();
  stats.contacts = contacts;
  stats.max_overlap = max_overlap;
  stats.max_overlap_share = max_share;
}

} // namespace perigran
