// The touching mobile pairs among the slab cell list's candidates, found several candidates at a
// time (Highway vectors of each target the build compiles: pair_search-inl.h).
//
// For each sphere p of a slab, in cell order, its candidates are the spheres after it in the
// slab and the spheres of the next slab: two contiguous runs of the cell-ordered copies of the
// coordinates this class keeps. For a run of candidates q the vector pass computes
//   dx = r_p − r_q  (dz to its minimum image: dz − L if dz > L/2, dz + L if dz < −L/2),
//   r² = (dx² + dy²) + dz²,
// and keeps those with r² < σ_pq² (σ_pq = d, or (d_p + d_q)/2 for spheres of several sizes),
// compressed into the rows in the order of the run. The rows are the ones
// SlabCellList::for_each_candidate_pair would give a scalar loop, bit for bit: the same
// operations in the same order on each lane, no fused multiply-add (the build sets
// -ffp-contract=off), and the same order of the kept rows.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/contact/contact_rows.h"
#include "sim/neighbor/cell_list.h"

namespace perigran {

class PairSearch {
public:
  // Appends a row (i, other = j, dx, dy, dz, r2) for each touching pair after the rows already
  // in `rows`, and returns how many. `diameter` is null when every sphere has diameter d.
  // `cells` must have been built from `position`.
  // In Highway vectors of D's target: one definition for every target, in pair_search-inl.h.
  template <class D>
  std::size_t gather(D, const SlabCellList& cells, const Eigen::Matrix3Xd& position,
                     const double* diameter, double d, double length, ContactRows& rows);

private:
  // Cell-ordered copies, padded by a vector's lanes so that a run's last load stays inside.
  std::vector<double> x_, y_, z_, d_;
  std::vector<std::int32_t> id_;
  std::vector<std::int32_t> hit_p_, hit_q_; // the touching candidates' cell positions
};

} // namespace perigran
