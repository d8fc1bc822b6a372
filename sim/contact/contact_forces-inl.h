// The neighbour loop's body for one Highway target: compute_contact_forces in
// perigran::HWY_NAMESPACE, which sim/contact/force_kernels.cpp instantiates for every law × sizes
// × wall model and every target (after the wall models' -inl.h headers, whose passes the loop
// calls), and sim/contact/contact_forces.h dispatches to. A per-target
// header (sim/simd/lanes.h): the loop's own arithmetic (the law pass under `omp simd`) is
// compiled for the target too, not only the Highway passes it calls.

#if defined(PERIGRAN_SIM_CONTACT_CONTACT_FORCES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PERIGRAN_SIM_CONTACT_CONTACT_FORCES_INL_H_
#undef PERIGRAN_SIM_CONTACT_CONTACT_FORCES_INL_H_
#else
#define PERIGRAN_SIM_CONTACT_CONTACT_FORCES_INL_H_
#endif

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "sim/contact/contact_forces.h"
#include "sim/contact/pair_search-inl.h"
#include "sim/simd/lanes.h"

HWY_BEFORE_NAMESPACE();
namespace perigran::HWY_NAMESPACE {

// Forces (and, for tangential laws, torques) on every sphere from every contact; `history` holds
// the springs of laws that keep them (may be null otherwise). Three passes over the rows of
// ContactRows: gather the touching pairs (mobile pairs in cell-list order, then each sphere's
// wall contacts in the wall model's order), evaluate the law on every row, add the forces in
// row order: first the pairs' (+ on i, − on j), then each sphere's wall forces summed alone and
// added to it. The sums are those of a single loop that evaluates as it gathers.
template <class Law, class Sizes, class Wall>
void compute_contact_forces(ParticleState& state, const Wall& wall, NeighborScratch& scratch,
                            const Law& law, Sizes sizes, double length, ContactStats& stats,
                            ContactHistory* history) {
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
      scratch.pairs.gather(simd::Doubles(), cells, state.position, sizes.diameters(),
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
      simd::Doubles(), state.position, [&](std::int32_t i) { return sizes.of(i); },
      [&](std::size_t most, auto& out) {
        rows.reserve_more(most + simd::kPad); // whole vectors may be stored past the last row
        out.sphere = rows.i.data() + pair_rows, out.key = rows.other.data() + pair_rows;
        out.dx = rows.dx.data() + pair_rows, out.dy = rows.dy.data() + pair_rows;
        out.dz = rows.dz.data() + pair_rows, out.r2 = rows.r2.data() + pair_rows;
        out.sigma = rows.sigma.data() + pair_rows;
        out.vx = rows.dvx.data() + pair_rows, out.vy = rows.dvy.data() + pair_rows;
        out.vz = rows.dvz.data() + pair_rows;
      },
      scratch.template wall_scratch<typename Wall::Scratch>());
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

} // namespace perigran::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // per-target include guard
