// SmoothWall's batched search (find_contacts: sim/wall/smooth_wall.h says what it lists) for one
// Highway target; a per-target header (sim/simd/lanes.h).

#if defined(PERIGRAN_SIM_WALL_SMOOTH_WALL_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PERIGRAN_SIM_WALL_SMOOTH_WALL_INL_H_
#undef PERIGRAN_SIM_WALL_SMOOTH_WALL_INL_H_
#else
#define PERIGRAN_SIM_WALL_SMOOTH_WALL_INL_H_
#endif

#include <algorithm>
#include <cmath>

#include "sim/simd/lanes.h"
#include "sim/wall/smooth_wall.h"

HWY_BEFORE_NAMESPACE();
namespace perigran {

namespace HWY_NAMESPACE {
// SmoothWall::rotate, lane by lane.
HWY_INLINE void rotate_lanes(hwy::HWY_NAMESPACE::Vec<simd::Doubles>& s,
                             hwy::HWY_NAMESPACE::Vec<simd::Doubles>& c,
                             hwy::HWY_NAMESPACE::Vec<simd::Doubles> x) {
  namespace hn = hwy::HWY_NAMESPACE;
  using V = hn::Vec<simd::Doubles>;
  const simd::Doubles d;
  const V one = hn::Set(d, 1.0);
  const V x2 = hn::Mul(x, x);
  V sx = one, cx = one;
  for (int m = 3; m >= 0; --m)
    sx = hn::Sub(one, hn::Mul(hn::Mul(x2, hn::Set(d, SmoothWall::kSinFactors[m])), sx));
  for (int m = 4; m >= 0; --m)
    cx = hn::Sub(one, hn::Mul(hn::Mul(x2, hn::Set(d, SmoothWall::kCosFactors[m])), cx));
  sx = hn::Mul(x, sx);
  const V s0 = s;
  s = hn::Add(hn::Mul(s0, cx), hn::Mul(c, sx));
  c = hn::Sub(hn::Mul(c, cx), hn::Mul(s0, sx));
}
} // namespace HWY_NAMESPACE

template <>
inline std::int32_t SmoothWall::find_contacts(HWY_NAMESPACE::simd::Doubles d, const double* X,
                                              std::int32_t n, Scratch& b) const {
  namespace hn = hwy::HWY_NAMESPACE;
  namespace simd = HWY_NAMESPACE::simd;
  using V = hn::Vec<simd::Doubles>;
  using HWY_NAMESPACE::rotate_lanes;
  const simd::Longs dl;
  const auto lanes = static_cast<std::int32_t>(hn::Lanes(d));
  const std::size_t padded = static_cast<std::size_t>(n) + simd::kPad;
  // The lists of step 2 and 3 run to a whole group of vectors past their last entry.
  const std::size_t grouped = static_cast<std::size_t>(n) + kGroup * simd::kLanes;
  for (auto* column : {&b.x, &b.y, &b.z})
    column->resize(padded);
  for (auto* column : {&b.near_x, &b.near_y, &b.near_z, &b.near_reach, &b.near_r, &b.near_sA,
                       &b.near_cA, &b.dx, &b.dy, &b.dz, &b.r2, &b.vx, &b.vy})
    column->resize(grouped);
  b.near.resize(padded), b.sphere.resize(grouped);
  for (std::int32_t i = 0; i < n; ++i)
    b.x[i] = X[3 * i], b.y[i] = X[3 * i + 1], b.z[i] = X[3 * i + 2];
  const V a = hn::Set(d, a_), bb = hn::Set(d, b_), k = hn::Set(d, k_), zero = hn::Zero(d);
  const V one = hn::Set(d, 1.0), half = hn::Set(d, 0.5), abs_b = hn::Set(d, std::fabs(b_));
  const V narrowest = hn::Set(d, a_ - std::fabs(b_)), bk = hn::Set(d, b_ * k_);
  const V abs_bk = hn::Set(d, std::fabs(b_) * k_);
  const V minus_bkk = hn::Set(d, -b_ * k_ * k_), bkc = hn::Set(d, b_ * k_ * c_);
  const V half_wall = hn::Set(d, 0.5 * wall_diameter_), spacing = hn::Set(d, spacing_);
  // 1. The spheres the surface may reach (for_each_contact's two early returns), listed in order
  // with their inputs side by side (near_*: moved to the front of each vector, simd::survivors), so
  // that the costly part, nearest(), runs in full vectors: about 45–80 of the paper's 200 spheres
  // pass, spread over most vectors (1 or 2 lanes of 4 a vector). Vectors whose lanes are all out
  // of reach are left there: most of them once the flow has left the wall.
  std::int32_t near = 0;
  for (std::int32_t i = 0; i < n; i += lanes) {
    const V x = hn::LoadU(d, &b.x[i]), y = hn::LoadU(d, &b.y[i]), z = hn::LoadU(d, &b.z[i]);
    const V reach = hn::Mul(half, hn::LoadU(d, &b.diameter[i]));
    const V r = hn::Sqrt(hn::Add(hn::Mul(x, x), hn::Mul(y, y)));
    auto keep = hn::And(hn::Not(hn::Le(hn::Add(r, reach), narrowest)),
                        hn::FirstN(d, static_cast<std::size_t>(n - i)));
    if (hn::AllFalse(d, keep)) continue;
    // phase_at(z)
    const auto j32 = simd::clamped_index32(hn::Div(z, spacing), kTable);
    const auto j = hn::PromoteTo(dl, j32);
    V sA = hn::GatherIndex(d, sin_.data(), j), cA = hn::GatherIndex(d, cos_.data(), j);
    rotate_lanes(sA, cA, hn::Mul(k, hn::Sub(z, hn::Mul(hn::PromoteTo(d, j32), spacing))));
    const V slope = hn::Min(
        abs_bk, hn::Add(hn::Abs(hn::Mul(bk, cA)), hn::Mul(hn::Mul(hn::Mul(reach, abs_b), k), k)));
    const V h = hn::Sub(hn::Add(a, hn::Mul(bb, sA)), r);
    const V bound = hn::Mul(hn::Mul(hn::Mul(reach, reach), hn::Add(one, hn::Mul(slope, slope))),
                            hn::Set(d, kCone));
    keep = hn::AndNot(hn::And(hn::Gt(h, zero), hn::Ge(hn::Mul(h, h), bound)), keep);
    const simd::Survivors kept = simd::survivors(keep);
    const auto order = kept.order();
    hn::StoreU(kept.from(i), simd::Ints(), &b.near[near]);
    for (auto [v, column] : {std::pair{x, &b.near_x},
                             {y, &b.near_y},
                             {z, &b.near_z},
                             {reach, &b.near_reach},
                             {r, &b.near_r},
                             {sA, &b.near_sA},
                             {cA, &b.near_cA}})
      hn::StoreU(hn::TableLookupLanes(v, order), d, column->data() + near);
    near += static_cast<std::int32_t>(kept.count);
  }
  // 2. The padding lanes, to a whole group of step 3, copy the last listed sphere's inputs (finite
  // values, never kept).
  for (auto* column :
       {&b.near_x, &b.near_y, &b.near_z, &b.near_reach, &b.near_r, &b.near_sA, &b.near_cA})
    if (near > 0)
      std::fill(column->begin() + near, column->begin() + near + kGroup * lanes,
                (*column)[near - 1]);
  // 3. nearest(r, z, sA, cA) and the contact of each, in vectors of the listed spheres; the
  // touching ones listed (by their place t in the list) in order. kGroup vectors go through each
  // step together: one vector's iterations are a chain of dependent operations (a division and
  // the Taylor series each time), and the group gives the CPU independent work to overlap with
  // it.
  std::int32_t touching = 0;
  const std::int32_t group = kGroup * lanes;
  for (std::int32_t t0 = 0; t0 < near; t0 += group) {
    V x[kGroup], y[kGroup], z[kGroup], r[kGroup], sA[kGroup], cA[kGroup], delta[kGroup], s[kGroup],
        c[kGroup];
    for (int g = 0; g < kGroup; ++g) {
      const std::int32_t t = t0 + g * lanes;
      x[g] = hn::LoadU(d, &b.near_x[t]), y[g] = hn::LoadU(d, &b.near_y[t]);
      z[g] = hn::LoadU(d, &b.near_z[t]), r[g] = hn::LoadU(d, &b.near_r[t]);
      sA[g] = hn::LoadU(d, &b.near_sA[t]), cA[g] = hn::LoadU(d, &b.near_cA[t]);
      delta[g] = zero, s[g] = sA[g], c[g] = cA[g];
    }
    for (int iteration = 0; iteration < 3; ++iteration)
      for (int g = 0; g < kGroup; ++g) {
        const V S = hn::Add(a, hn::Mul(bb, s[g])), dS = hn::Mul(bk, c[g]);
        const V d2S = hn::Mul(minus_bkk, s[g]);
        const V rS = hn::Sub(r[g], S);
        const V gv = hn::Add(hn::Mul(hn::Neg(rS), dS), delta[g]);
        const V dg = hn::Sub(hn::Add(one, hn::Mul(dS, dS)), hn::Mul(rS, d2S));
        delta[g] = hn::Sub(delta[g], hn::Div(gv, dg));
        s[g] = sA[g], c[g] = cA[g];
        rotate_lanes(s[g], c[g], hn::Mul(k, delta[g]));
      }
    for (int g = 0; g < kGroup; ++g) {
      const std::int32_t t = t0 + g * lanes;
      if (t >= near) break;
      const V reach = hn::LoadU(d, &b.near_reach[t]);
      const V pz = hn::Add(z[g], delta[g]);
      const V S = hn::Add(a, hn::Mul(bb, s[g])), dS = hn::Mul(bk, c[g]);
      const auto off_axis = hn::Gt(r[g], hn::Set(d, 1e-12));
      const V cos_t = hn::IfThenElse(off_axis, hn::Div(x[g], r[g]), one);
      const V sin_t = hn::IfThenElseZero(off_axis, hn::Div(y[g], r[g]));
      const V norm = hn::Div(one, hn::Sqrt(hn::Add(one, hn::Mul(dS, dS))));
      const V depth =
          hn::Mul(hn::Add(hn::Neg(hn::Sub(r[g], S)), hn::Mul(hn::Sub(z[g], pz), dS)), norm); // δ
      const auto keep =
          hn::And(hn::Not(hn::Ge(depth, reach)), hn::FirstN(d, static_cast<std::size_t>(near - t)));
      const V lifted = hn::Add(depth, half_wall), floor = hn::Set(d, 1e-9);
      const V length = hn::IfThenElse(hn::Lt(lifted, floor), floor, lifted); // std::max's rule
      hn::StoreU(hn::Mul(length, hn::Mul(hn::Neg(cos_t), norm)), d, &b.dx[t]);
      hn::StoreU(hn::Mul(length, hn::Mul(hn::Neg(sin_t), norm)), d, &b.dy[t]);
      hn::StoreU(hn::Mul(length, hn::Mul(dS, norm)), d, &b.dz[t]);
      hn::StoreU(hn::Mul(length, length), d, &b.r2[t]);
      const V S_dot = hn::Mul(bkc, c[g]);
      hn::StoreU(hn::Mul(S_dot, cos_t), d, &b.vx[t]);
      hn::StoreU(hn::Mul(S_dot, sin_t), d, &b.vy[t]);
      touching += static_cast<std::int32_t>(simd::append_lanes(keep, t, &b.sphere[touching]));
    }
  }
  return touching;
}

} // namespace perigran
HWY_AFTER_NAMESPACE();

#endif // per-target include guard
