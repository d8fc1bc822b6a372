// The neighbour loop, written once as a template over the contact law, the sphere sizes and the
// wall model (no virtual call and no feature flag per pair: the Simulation picks one
// instantiation when the scene is loaded). Mobile–mobile pairs come from the slab cell list;
// wall contacts from the wall model's own search (the lattice is indexed directly). For each
// touching pair the loop computes the PairGeometry once, asks the law (a pure evaluator, handed
// its spring from the ContactHistory when it keeps one) and accumulates forces and torques.
#pragma once
#include <algorithm>
#include <cmath>

#include "sim/contact/contact_history.h"
#include "sim/contact/pair_geometry.h"
#include "sim/neighbor/cell_list.h"
#include "sim/state/particle_state.h"

namespace perigran {

// Every sphere has diameter d (the paper): σ_ij = d, folded into constants by the compiler.
struct UniformSizes {
  double d = 1.0;
  double d2 = d * d; // σ², computed once (a register the hot loop need not rebuild per pair)
  explicit UniformSizes(double diameter = 1.0) : d(diameter), d2(diameter * diameter) {}
  void bind(const ParticleState&) {}
  double pair(std::int64_t, std::int64_t) const { return d; }
  double pair_squared(std::int64_t, std::int64_t) const { return d2; }
  double of(std::int64_t) const { return d; }
};

// Polydisperse: σ_ij = (d_i + d_j)/2.
struct PerSphereSizes {
  const double* diameter = nullptr;
  void bind(const ParticleState& s) { diameter = s.diameter.data(); }
  double pair(std::int64_t i, std::int64_t j) const { return 0.5 * (diameter[i] + diameter[j]); }
  double pair_squared(std::int64_t i, std::int64_t j) const { return pair(i, j) * pair(i, j); }
  double of(std::int64_t i) const { return diameter[i]; }
};

// The geometry of a touching pair (r2 < σ²); dv is v_i − v_j. For tangential laws also the
// contact-point velocity, with ω from the state (null when the spheres do not rotate).
template <class Law>
inline void pair_geometry(PairGeometry& g, const double dx[3], double r2, double sigma,
                          const double dv[3], double arm_i, double arm_j, const double* omega_i,
                          const double* omega_j) {
  g.r = std::sqrt(r2);
  g.inv_r = 1.0 / g.r;
  g.xi = sigma - g.r;
  g.sigma = sigma;
  for (int c = 0; c < 3; ++c)
    g.dx[c] = dx[c];
  g.v_n = (dv[0] * dx[0] + dv[1] * dx[1] + dv[2] * dx[2]) * g.inv_r;
  if constexpr (Law::kTangential) {
    for (int c = 0; c < 3; ++c)
      g.dv[c] = dv[c];
    const double* n = g.n;
    for (int c = 0; c < 3; ++c)
      g.n[c] = dx[c] * g.inv_r;
    g.arm_i = arm_i, g.arm_j = arm_j;
    // Rolling part: (a_i ω_i + a_j ω_j) × n.
    double w[3] = {0, 0, 0};
    if (omega_i)
      for (int c = 0; c < 3; ++c)
        w[c] = arm_i * omega_i[c];
    if (omega_j)
      for (int c = 0; c < 3; ++c)
        w[c] += arm_j * omega_j[c];
    const double vc[3] = {dv[0] - (w[1] * n[2] - w[2] * n[1]), dv[1] - (w[2] * n[0] - w[0] * n[2]),
                          dv[2] - (w[0] * n[1] - w[1] * n[0])};
    const double vcn = vc[0] * n[0] + vc[1] * n[1] + vc[2] * n[2];
    for (int c = 0; c < 3; ++c)
      g.v_t[c] = vc[c] - vcn * n[c];
  }
}

// Evaluates the law for one contact, with its spring when the law keeps one (key() names it).
template <class Law, class Key>
inline ContactResult evaluate_contact(const Law& law, const PairGeometry& g,
                                      ContactHistory* history, Key&& key) {
  if constexpr (Law::kHistory)
    return law.evaluate(g, history->touch(key()));
  else
    return (void)history, law.evaluate(g);
}

template <class Law> inline double wall_velocity_share(const Law& law) {
  if constexpr (Law::kHistory)
    return law.wall_share();
  else
    return law.wall_velocity_share;
}

// Forces (and, for tangential laws, torques) on every sphere from every contact; `history` holds
// the springs of laws that keep them (may be null otherwise).
template <class Law, class Sizes, class Wall>
void compute_contact_forces(ParticleState& state, const Wall& wall, SlabCellList& cells,
                            const Law& law, Sizes sizes, double length, ContactStats& stats,
                            ContactHistory* history = nullptr) {
  const std::int64_t n = state.size();
  double* __restrict F = state.force.data();
  const double* __restrict X = state.position.data();
  const double* __restrict V = state.velocity.data();
  std::fill(F, F + 3 * n, 0.0);
  double* T = nullptr;
  const double* W = nullptr;
  if constexpr (Law::kTangential) {
    if (state.rotates()) {
      state.torque.setZero();
      T = state.torque.data();
      W = state.angular_velocity.data();
    }
  }
  if constexpr (Law::kHistory) history->begin_evaluation();
  sizes.bind(state);
  const double half_length = 0.5 * length;
  const double share = wall_velocity_share(law);
  std::int64_t contacts = 0;
  double max_overlap = 0, max_share = 0;

  cells.build(state.position);
  cells.for_each_candidate_pair([&](std::int32_t i, std::int32_t j) {
    double dx[3] = {X[3 * i] - X[3 * j], X[3 * i + 1] - X[3 * j + 1], X[3 * i + 2] - X[3 * j + 2]};
    if (dx[2] > half_length)
      dx[2] -= length; // minimum image along the periodic axis
    else if (dx[2] < -half_length)
      dx[2] += length;
    const double r2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
    if (r2 >= sizes.pair_squared(i, j)) return;
    const double sigma = sizes.pair(i, j);
    const double dv[3] = {V[3 * i] - V[3 * j], V[3 * i + 1] - V[3 * j + 1],
                          V[3 * i + 2] - V[3 * j + 2]};
    PairGeometry g;
    pair_geometry<Law>(g, dx, r2, sigma, dv, 0.5 * sizes.of(i), 0.5 * sizes.of(j),
                       W ? W + 3 * i : nullptr, W ? W + 3 * j : nullptr);
    const ContactResult c =
        evaluate_contact(law, g, history, [&] { return history->mobile_key(i, j); });
    F[3 * i] += c.force[0], F[3 * i + 1] += c.force[1], F[3 * i + 2] += c.force[2];
    F[3 * j] -= c.force[0], F[3 * j + 1] -= c.force[1], F[3 * j + 2] -= c.force[2];
    if constexpr (Law::kTangential)
      if (T)
        for (int k = 0; k < 3; ++k)
          T[3 * i + k] += c.torque_i[k], T[3 * j + k] += c.torque_j[k];
    ++contacts;
    max_overlap = std::max(max_overlap, g.xi);
    max_share = std::max(max_share, g.xi / sigma);
  });

  for (std::int64_t i = 0; i < n; ++i) {
    const double x = X[3 * i], y = X[3 * i + 1], z = X[3 * i + 2];
    const double vx = V[3 * i], vy = V[3 * i + 1], vz = V[3 * i + 2];
    double fx = 0, fy = 0, fz = 0;
    // Captured by value where it can be: the closure is handed to the wall's search, which is not
    // inlined here, and values in the closure are one load away, references two.
    wall.for_each_contact(
        x, y, z, sizes.of(i),
        [=, &wall, &fx, &fy, &fz, &contacts, &max_overlap, &max_share, &law](
            std::int64_t key, const double dx[3], double r2, double sigma, const double v_wall[3]) {
          const double dv[3] = {vx - share * v_wall[0], vy - share * v_wall[1],
                                vz - share * v_wall[2]};
          PairGeometry g;
          // Wall elements do not rotate: lever arm 0 on their side.
          pair_geometry<Law>(g, dx, r2, sigma, dv, 0.5 * sizes.of(i), 0.0, W ? W + 3 * i : nullptr,
                             nullptr);
          if constexpr (requires { wall.weigh(g, x, y); })
            wall.weigh(g, x, y); // a smooth wall stands for the lattice's many springs
          const ContactResult c =
              evaluate_contact(law, g, history, [&] { return history->wall_key(i, key); });
          fx += c.force[0], fy += c.force[1], fz += c.force[2];
          if constexpr (Law::kTangential)
            if (T)
              for (int k = 0; k < 3; ++k)
                T[3 * i + k] += c.torque_i[k];
          ++contacts;
          max_overlap = std::max(max_overlap, g.xi);
          max_share = std::max(max_share, g.xi / sigma);
        });
    F[3 * i] += fx, F[3 * i + 1] += fy, F[3 * i + 2] += fz;
  }
  if constexpr (Law::kHistory) history->end_evaluation();
  stats.contacts = contacts;
  stats.max_overlap = max_overlap;
  stats.max_overlap_share = max_share;
}

} // namespace perigran
