#include "sim/wall/smooth_wall.h"

#include "sim/simd/lanes.h"

namespace perigran {

namespace hn = simd::hn;
using simd::Doubles, simd::Longs;

namespace {
using V = hn::Vec<Doubles>;

// SmoothWall::rotate, lane by lane.
HWY_INLINE void rotate_lanes(V& s, V& c, V x) {
  const Doubles d;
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
} // namespace

std::int32_t SmoothWall::find_contacts(const double* X, std::int32_t n) const {
  const Doubles d;
  const Longs dl;
  const auto lanes = static_cast<std::int32_t>(hn::Lanes(d));
  Batch& b = batch_;
  const std::size_t padded = static_cast<std::size_t>(n) + simd::kPad;
  for (auto* column : {&b.x, &b.y, &b.z, &b.dx, &b.dy, &b.dz, &b.r2, &b.vx, &b.vy})
    column->resize(padded);
  b.sphere.resize(padded);
  for (std::int32_t i = 0; i < n; ++i)
    b.x[i] = X[3 * i], b.y[i] = X[3 * i + 1], b.z[i] = X[3 * i + 2];
  const V a = hn::Set(d, a_), bb = hn::Set(d, b_), k = hn::Set(d, k_), zero = hn::Zero(d);
  const V one = hn::Set(d, 1.0), half = hn::Set(d, 0.5), abs_b = hn::Set(d, std::fabs(b_));
  const V narrowest = hn::Set(d, a_ - std::fabs(b_)), bk = hn::Set(d, b_ * k_);
  const V minus_bkk = hn::Set(d, -b_ * k_ * k_), bkc = hn::Set(d, b_ * k_ * c_);
  const V half_wall = hn::Set(d, 0.5 * wall_diameter_), spacing = hn::Set(d, spacing_);
  std::int32_t touching = 0;
  for (std::int32_t i = 0; i < n; i += lanes) {
    const V x = hn::LoadU(d, &b.x[i]), y = hn::LoadU(d, &b.y[i]), z = hn::LoadU(d, &b.z[i]);
    const V reach = hn::Mul(half, hn::LoadU(d, &b.diameter[i]));
    const V r = hn::Sqrt(hn::Add(hn::Mul(x, x), hn::Mul(y, y)));
    auto keep = hn::And(hn::Not(hn::Le(hn::Add(r, reach), narrowest)),
                        hn::FirstN(d, static_cast<std::size_t>(n - i)));
    // Vectors whose lanes are all out of reach are left there, as for_each_contact returns early
    // (only the listed spheres' columns are read): most of them once the flow has left the wall.
    if (hn::AllFalse(d, keep)) continue;
    // phase_at(z)
    const auto j =
        hn::Min(hn::Max(hn::ConvertTo(dl, hn::Div(z, spacing)), hn::Zero(dl)), hn::Set(dl, kTable));
    V sA = hn::GatherIndex(d, sin_.data(), j), cA = hn::GatherIndex(d, cos_.data(), j);
    rotate_lanes(sA, cA, hn::Mul(k, hn::Sub(z, hn::Mul(hn::ConvertTo(d, j), spacing))));
    keep = hn::And(
        keep,
        hn::Not(hn::Ge(
            hn::Sub(hn::Sub(hn::Add(a, hn::Mul(bb, sA)), hn::Mul(hn::Mul(reach, abs_b), k)), r),
            reach)));
    if (hn::AllFalse(d, keep)) continue; // the costly part, nearest(), for none of them
    // nearest(r, z, sA, cA)
    V delta = zero, s = sA, c = cA;
    for (int iteration = 0; iteration < 3; ++iteration) {
      const V S = hn::Add(a, hn::Mul(bb, s)), dS = hn::Mul(bk, c), d2S = hn::Mul(minus_bkk, s);
      const V rS = hn::Sub(r, S);
      const V g = hn::Add(hn::Mul(hn::Neg(rS), dS), delta);
      const V dg = hn::Sub(hn::Add(one, hn::Mul(dS, dS)), hn::Mul(rS, d2S));
      delta = hn::Sub(delta, hn::Div(g, dg));
      s = sA, c = cA;
      rotate_lanes(s, c, hn::Mul(k, delta));
    }
    const V pz = hn::Add(z, delta);
    const V S = hn::Add(a, hn::Mul(bb, s)), dS = hn::Mul(bk, c);
    const auto off_axis = hn::Gt(r, hn::Set(d, 1e-12));
    const V cos_t = hn::IfThenElse(off_axis, hn::Div(x, r), one);
    const V sin_t = hn::IfThenElseZero(off_axis, hn::Div(y, r));
    const V norm = hn::Div(one, hn::Sqrt(hn::Add(one, hn::Mul(dS, dS))));
    const V depth =
        hn::Mul(hn::Add(hn::Neg(hn::Sub(r, S)), hn::Mul(hn::Sub(z, pz), dS)), norm); // δ
    keep = hn::And(keep, hn::Not(hn::Ge(depth, reach)));
    const V lifted = hn::Add(depth, half_wall), floor = hn::Set(d, 1e-9);
    const V length = hn::IfThenElse(hn::Lt(lifted, floor), floor, lifted); // std::max's rule
    hn::StoreU(hn::Mul(length, hn::Mul(hn::Neg(cos_t), norm)), d, &b.dx[i]);
    hn::StoreU(hn::Mul(length, hn::Mul(hn::Neg(sin_t), norm)), d, &b.dy[i]);
    hn::StoreU(hn::Mul(length, hn::Mul(dS, norm)), d, &b.dz[i]);
    hn::StoreU(hn::Mul(length, length), d, &b.r2[i]);
    const V S_dot = hn::Mul(bkc, c);
    hn::StoreU(hn::Mul(S_dot, cos_t), d, &b.vx[i]);
    hn::StoreU(hn::Mul(S_dot, sin_t), d, &b.vy[i]);
    touching += static_cast<std::int32_t>(simd::append_lanes(keep, i, &b.sphere[touching]));
  }
  return touching;
}

} // namespace perigran
