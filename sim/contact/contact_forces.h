// The neighbour loop, written once as a template over the contact law, the sphere sizes and the
// wall model (no virtual call and no feature flag per pair: the Simulation picks one
// instantiation when the scene is loaded). Mobile–mobile pairs come from the slab cell list;
// wall contacts from the wall model's own search (the lattice is indexed directly). For each
// touching pair the loop computes the PairGeometry once, asks the law (a pure evaluator, handed
// its spring from the ContactHistory when it keeps one) and accumulates forces and torques.
#pragma once
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "sim/contact/contact_history.h"
#include "sim/contact/neighbor_scratch.h"
#include "sim/contact/pair_geometry.h"
#include "sim/neighbor/cell_list.h"
#include "sim/simd/lanes.h"
#include "sim/simd/padding.h"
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
  const double* diameters() const { return nullptr; } // PairSearch: every sphere has diameter d
};

// Polydisperse: σ_ij = (d_i + d_j)/2.
struct PerSphereSizes {
  const double* diameter = nullptr;
  void bind(const ParticleState& s) { diameter = s.diameter.data(); }
  double pair(std::int64_t i, std::int64_t j) const { return 0.5 * (diameter[i] + diameter[j]); }
  double pair_squared(std::int64_t i, std::int64_t j) const { return pair(i, j) * pair(i, j); }
  double of(std::int64_t i) const { return diameter[i]; }
  const double* diameters() const { return diameter; }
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
// the springs of laws that keep them (may be null otherwise). Three passes over the rows of
// ContactRows: gather the touching pairs (mobile pairs in cell-list order, then each sphere's
// wall contacts in the wall model's order), evaluate the law on every row, add the forces in
// row order: first the pairs' (+ on i, − on j), then each sphere's wall forces summed alone and
// added to it. The sums are those of a single loop that evaluates as it gathers.
template <class Law, class Sizes, class Wall>
void compute_contact_forces(ParticleState& state, const Wall& wall, NeighborScratch& scratch,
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
  const double share = wall_velocity_share(law);
  ContactRows& rows = scratch.rows;
  rows.clear();

  // 1. Gather. Mobile pairs from the slab cells, several candidates at a time (PairSearch: the
  // rows a loop over for_each_candidate_pair would write, in its order); σ and dv are then filled
  // in for the rows kept.
  SlabCellList& cells = scratch.cells;
  cells.build(state.position);
  const std::size_t touching =
      scratch.pairs.gather(cells, state.position, sizes.diameters(),
                           sizes.diameters() ? 0.0 : sizes.of(0), length, rows);
  for (std::size_t t = 0; t < touching; ++t) {
    const std::int32_t i = rows.i[t];
    const auto j = static_cast<std::int32_t>(rows.other[t]);
    rows.sigma[t] = sizes.pair(i, j);
    rows.dvx[t] = V[3 * i] - V[3 * j];
    rows.dvy[t] = V[3 * i + 1] - V[3 * j + 1];
    rows.dvz[t] = V[3 * i + 2] - V[3 * j + 2];
  }
  const std::size_t pair_rows = rows.size();
  // Then each sphere's wall contacts, sphere by sphere, written as rows by the wall model's own
  // search (its element's velocity in dv's columns, turned into dv below). wall_end[i] is where
  // sphere i's rows end, written only for the spheres that have rows (the only ones the sums
  // below read it for).
  const std::int32_t wall_rows = wall.write_contacts(
      state.position, [&](std::int32_t i) { return sizes.of(i); },
      [&](std::size_t most, auto& out) {
        rows.reserve_more(most + simd::kPad); // whole vectors may be stored past the last row
        out.sphere = rows.i.data() + pair_rows, out.key = rows.other.data() + pair_rows;
        out.dx = rows.dx.data() + pair_rows, out.dy = rows.dy.data() + pair_rows;
        out.dz = rows.dz.data() + pair_rows, out.r2 = rows.r2.data() + pair_rows;
        out.sigma = rows.sigma.data() + pair_rows;
        out.vx = rows.dvx.data() + pair_rows, out.vy = rows.dvy.data() + pair_rows;
        out.vz = rows.dvz.data() + pair_rows;
      });
  rows.extend(static_cast<std::size_t>(wall_rows));
  std::vector<std::int32_t>& wall_end = scratch.wall_end;
  wall_end.resize(n);
  {
    const std::int32_t* __restrict RI = rows.i.data();
    double* __restrict DX = rows.dvx.data();
    double* __restrict DY = rows.dvy.data();
    double* __restrict DZ = rows.dvz.data();
    std::int32_t* __restrict end = wall_end.data();
    for (std::size_t m = pair_rows; m < rows.size(); ++m) {
      const std::int32_t i = RI[m];
      DX[m] = V[3 * i] - share * DX[m], DY[m] = V[3 * i + 1] - share * DY[m];
      DZ[m] = V[3 * i + 2] - share * DZ[m];
      end[i] = static_cast<std::int32_t>(m + 1);
    }
  }

  // 2. Evaluate the law on every row: pure arithmetic on the row, vectorised, for laws that keep
  // no spring; row by row, in order, for those that do (their springs live in a hash map).
  auto evaluate_row = [&](std::size_t m, auto wall_row) {
    const std::int32_t i = rows.i[m];
    const double dx[3] = {rows.dx[m], rows.dy[m], rows.dz[m]};
    const double dv[3] = {rows.dvx[m], rows.dvy[m], rows.dvz[m]};
    PairGeometry g;
    if constexpr (wall_row) {
      // Wall elements do not rotate: lever arm 0 on their side.
      pair_geometry<Law>(g, dx, rows.r2[m], rows.sigma[m], dv, 0.5 * sizes.of(i), 0.0,
                         W ? W + 3 * i : nullptr, nullptr);
      if constexpr (requires { wall.weigh(g, 0.0, 0.0); })
        wall.weigh(g, X[3 * i], X[3 * i + 1]); // a smooth wall stands for the lattice's springs
    } else {
      const auto j = static_cast<std::int32_t>(rows.other[m]);
      pair_geometry<Law>(g, dx, rows.r2[m], rows.sigma[m], dv, 0.5 * sizes.of(i), 0.5 * sizes.of(j),
                         W ? W + 3 * i : nullptr, W ? W + 3 * j : nullptr);
    }
    const ContactResult c = evaluate_contact(law, g, history, [&] {
      return wall_row ? history->wall_key(i, rows.other[m]) : history->mobile_key(i, rows.other[m]);
    });
    rows.fx[m] = c.force[0], rows.fy[m] = c.force[1], rows.fz[m] = c.force[2];
    rows.xi[m] = g.xi;
    if constexpr (Law::kTangential)
      if (T) {
        for (int k = 0; k < 3; ++k)
          T[3 * i + k] += c.torque_i[k];
        if constexpr (!wall_row)
          for (int k = 0; k < 3; ++k)
            T[3 * rows.other[m] + k] += c.torque_j[k];
      }
  };
  const std::size_t total = rows.size();
  if constexpr (Law::kHistory || Law::kTangential) {
    for (std::size_t m = 0; m < pair_rows; ++m)
      evaluate_row(m, std::false_type{});
    for (std::size_t m = pair_rows; m < total; ++m)
      evaluate_row(m, std::true_type{});
  } else {
#pragma omp simd
    for (std::size_t m = 0; m < pair_rows; ++m)
      evaluate_row(m, std::false_type{});
#pragma omp simd
    for (std::size_t m = pair_rows; m < total; ++m)
      evaluate_row(m, std::true_type{});
  }

  // 3. Add the forces in row order.
  for (std::size_t m = 0; m < pair_rows; ++m) {
    const std::int32_t i = rows.i[m];
    const auto j = static_cast<std::int32_t>(rows.other[m]);
    F[3 * i] += rows.fx[m], F[3 * i + 1] += rows.fy[m], F[3 * i + 2] += rows.fz[m];
    F[3 * j] -= rows.fx[m], F[3 * j + 1] -= rows.fy[m], F[3 * j + 2] -= rows.fz[m];
  }
  // Each sphere's wall rows, consecutive from pair_rows on, summed alone and added to it; spheres
  // with none are skipped (adding their sum, +0, changes no force: a sum of forces that starts at
  // +0 is never −0). Only the spheres with rows are visited, so with the smooth wall (one row at
  // most) the loop's branches are predictable.
  const std::int32_t* __restrict RowSphere = rows.i.data();
  for (std::size_t m = pair_rows; m < total;) {
    const std::int32_t i = RowSphere[m];
    const auto end = static_cast<std::size_t>(wall_end[i]);
    double fx = 0, fy = 0, fz = 0;
    for (; m < end; ++m)
      fx += rows.fx[m], fy += rows.fy[m], fz += rows.fz[m];
    F[3 * i] += fx, F[3 * i + 1] += fy, F[3 * i + 2] += fz;
  }
  // The largest overlaps (in lanes: a maximum is the same in any order).
  const simd::Largest overlap = simd::largest(rows.xi.data(), rows.sigma.data(), total);
  if constexpr (Law::kHistory) history->end_evaluation();
  stats.contacts = static_cast<std::int64_t>(total);
  stats.max_overlap = overlap.value;
  stats.max_overlap_share = overlap.ratio;
}

} // namespace perigran
