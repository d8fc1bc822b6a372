// PairSearch::gather for one Highway target (a per-target header: sim/simd/lanes.h says
// how it is included; sim/contact/pair_search.h says what the pass computes).

#if defined(PERIGRAN_SIM_CONTACT_PAIR_SEARCH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PERIGRAN_SIM_CONTACT_PAIR_SEARCH_INL_H_
#undef PERIGRAN_SIM_CONTACT_PAIR_SEARCH_INL_H_
#else
#define PERIGRAN_SIM_CONTACT_PAIR_SEARCH_INL_H_
#endif

#include <algorithm>
#include <type_traits>

#include "sim/contact/pair_search.h"
#include "sim/simd/lanes.h"

HWY_BEFORE_NAMESPACE();
namespace perigran {

template <>
inline std::size_t PairSearch::gather(HWY_NAMESPACE::simd::Doubles dd, const SlabCellList& cells,
                                      const Eigen::Matrix3Xd& position, const double* diameter,
                                      double d, double length, ContactRows& rows) {
  namespace hn = hwy::HWY_NAMESPACE;
  namespace simd = HWY_NAMESPACE::simd;
  const simd::Ints di;
  const std::size_t lanes = hn::Lanes(dd);
  const auto n = static_cast<std::size_t>(position.cols());
  const std::vector<std::int32_t>& order = cells.order();
  // The cell-ordered copies; the padding lanes hold values that are loaded and never kept. Only
  // the padding is cleared: the rest is written below (clearing whole columns would be a memset a
  // column every step).
  for (std::vector<double>* column : {&x_, &y_, &z_, &d_}) {
    column->resize(n + lanes);
    std::fill(column->begin() + static_cast<std::ptrdiff_t>(n), column->end(), 0.0);
  }
  id_.resize(n + lanes);
  const double* X = position.data();
  for (std::size_t p = 0; p < n; ++p) {
    const std::int32_t i = order[p];
    x_[p] = X[3 * i], y_[p] = X[3 * i + 1], z_[p] = X[3 * i + 2];
    id_[p] = i;
    if (diameter) d_[p] = diameter[i];
  }
  // Room for every candidate.
  const std::size_t first = rows.size();
  rows.reserve_more(static_cast<std::size_t>(cells.candidate_count()));
  std::int32_t* __restrict TI = rows.i.data() + first;
  std::int64_t* __restrict TJ = rows.other.data() + first;
  double* __restrict TX = rows.dx.data() + first;
  double* __restrict TY = rows.dy.data() + first;
  double* __restrict TZ = rows.dz.data() + first;
  double* __restrict TR = rows.r2.data() + first;

  const auto half = hn::Set(dd, 0.5 * length), minus_half = hn::Set(dd, -0.5 * length);
  const auto L = hn::Set(dd, length), uniform_cut2 = hn::Set(dd, d * d),
             one_half = hn::Set(dd, 0.5);
  // The touching candidates' cell positions, with room for a whole vector past the last.
  const auto candidates = static_cast<std::size_t>(cells.candidate_count());
  hit_p_.resize(candidates + lanes), hit_q_.resize(candidates + lanes);
  std::size_t found = 0, kept = 0;
  auto write_row = [&](std::size_t p, std::size_t q) {
    const double dx = x_[p] - x_[q], dy = y_[p] - y_[q];
    double dz = z_[p] - z_[q];
    dz = dz > 0.5 * length ? dz - length : (dz < -0.5 * length ? dz + length : dz);
    TI[kept] = id_[p], TJ[kept] = id_[q];
    TX[kept] = dx, TY[kept] = dy, TZ[kept] = dz, TR[kept] = dx * dx + dy * dy + dz * dz;
    ++kept;
  };
  // The candidates q in [q0, q1) of the sphere at cell position p. Through local pointers: the
  // stores to the hit lists would otherwise make the compiler reload the columns' addresses in
  // every iteration.
  const double* __restrict xs = x_.data();
  const double* __restrict ys = y_.data();
  const double* __restrict zs = z_.data();
  const double* __restrict ds = d_.data();
  std::int32_t* __restrict hit_p = hit_p_.data();
  std::int32_t* __restrict hit_q = hit_q_.data();
  // The candidates q in [q0, q1) of the sphere at cell position p (spheres of several sizes:
  // `polydisperse`, a compile-time choice, so that the loop does not test `diameter` in every
  // vector).
  auto run = [&](auto polydisperse, std::size_t p, std::int32_t q0, std::int32_t q1) {
    const auto xp = hn::Set(dd, xs[p]), yp = hn::Set(dd, ys[p]), zp = hn::Set(dd, zs[p]);
    for (std::int32_t q = q0; q < q1; q += static_cast<std::int32_t>(lanes)) {
      const auto dx = hn::Sub(xp, hn::LoadU(dd, xs + q));
      const auto dy = hn::Sub(yp, hn::LoadU(dd, ys + q));
      auto dz = hn::Sub(zp, hn::LoadU(dd, zs + q));
      dz = hn::IfThenElse(hn::Gt(dz, half), hn::Sub(dz, L),
                          hn::IfThenElse(hn::Lt(dz, minus_half), hn::Add(dz, L), dz));
      const auto r2 = hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
      auto cut2 = uniform_cut2;
      if constexpr (polydisperse) {
        const auto sigma = hn::Mul(one_half, hn::Add(hn::Set(dd, ds[p]), hn::LoadU(dd, ds + q)));
        cut2 = hn::Mul(sigma, sigma);
      }
      const auto touch =
          hn::And(hn::Lt(r2, cut2), hn::FirstN(dd, static_cast<std::size_t>(q1 - q)));
      // Few candidates touch (on the paper's scene about 1 in 10 at the start-up from rest, 1 in
      // 100 once the spheres move with the wave): this pass only lists them,
      // without a branch (the cell positions compressed into the list), and each row is then
      // written by the scalar arithmetic it matched (the same bits).
      hn::StoreU(hn::Set(di, static_cast<std::int32_t>(p)), di, hit_p + found);
      found += simd::append_lanes(touch, q, hit_q + found);
    }
  };
  // A sphere's candidates are the spheres after it in its slab, then those of the next slab: in
  // cell order one run [p + 1, end of the next slab), except in the last slab, whose next is the
  // first.
  auto all_runs = [&](auto polydisperse) {
    const int last = cells.cells() - 1;
    for (int c = 0; c < last; ++c)
      for (std::int32_t p = cells.begin(c); p < cells.begin(c + 1); ++p)
        run(polydisperse, p, p + 1, cells.begin(c + 2));
    for (std::int32_t p = cells.begin(last); p < cells.begin(last + 1); ++p) {
      run(polydisperse, p, p + 1, cells.begin(last + 1));
      run(polydisperse, p, cells.begin(0), cells.begin(1));
    }
  };
  if (diameter)
    all_runs(std::true_type{});
  else
    all_runs(std::false_type{});
  for (std::size_t t = 0; t < found; ++t)
    write_row(hit_p_[t], hit_q_[t]);
  rows.extend(kept);
  return kept;
}

} // namespace perigran
HWY_AFTER_NAMESPACE();

#endif // per-target include guard
