// WallLattice's batched search (find_near, find_windows, write_hits: sim/wall/wall_lattice.h says
// what each lists) for one Highway target; a per-target header (sim/simd/lanes.h).

#if defined(PERIGRAN_SIM_WALL_WALL_LATTICE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PERIGRAN_SIM_WALL_WALL_LATTICE_INL_H_
#undef PERIGRAN_SIM_WALL_WALL_LATTICE_INL_H_
#else
#define PERIGRAN_SIM_WALL_WALL_LATTICE_INL_H_
#endif

#include <cmath>

#include "sim/simd/lanes.h"
#include "sim/wall/wall_lattice.h"

HWY_BEFORE_NAMESPACE();
namespace perigran {

// This target's Highway names, in each pass.
#define PERIGRAN_LATTICE_LANES                                                                     \
  namespace hn = hwy::HWY_NAMESPACE;                                                               \
  namespace simd = HWY_NAMESPACE::simd;                                                            \
  using simd::Doubles, simd::Ints, simd::Longs

template <>
inline std::int32_t WallLattice::find_near(HWY_NAMESPACE::simd::Doubles dd, const double* X,
                                           std::int32_t n, Scratch& b) const {
  PERIGRAN_LATTICE_LANES;
  const auto lanes = static_cast<std::int32_t>(hn::Lanes(dd));
  const std::size_t padded = static_cast<std::size_t>(n) + lanes;
  for (auto* column : {&b.x, &b.y, &b.z, &b.r_all, &b.theta_all})
    column->resize(padded);
  b.sphere.resize(padded);
  for (std::int32_t i = 0; i < n; ++i)
    b.x[i] = X[3 * i], b.y[i] = X[3 * i + 1], b.z[i] = X[3 * i + 2];
  const double inv_dz = 1.0 / layer_spacing_;
  std::int32_t near = 0;
  for (std::int32_t i = 0; i < n; i += lanes) {
    const auto x = hn::LoadU(dd, &b.x[i]), y = hn::LoadU(dd, &b.y[i]), z = hn::LoadU(dd, &b.z[i]);
    const auto r = hn::Sqrt(hn::Add(hn::Mul(x, x), hn::Mul(y, y)));
    // reach_ of the slab at z (any index, for the lanes where z is outside [0, L)).
    const auto slab = simd::clamped_index(hn::Mul(z, hn::Set(dd, inv_dz)), layers_ - 1);
    const auto reach = hn::Sub(hn::GatherIndex(dd, reach_.data(), slab), hn::Set(dd, kReachSlack));
    const auto short_of_reach = hn::And(
        hn::And(hn::Ge(z, hn::Zero(dd)), hn::Lt(z, hn::Set(dd, length_))), hn::Lt(r, reach));
    // approximate_atan2, lane by lane the same operations.
    const auto ax = hn::Abs(x), ay = hn::Abs(y);
    const auto big = hn::Max(ax, ay), small = hn::Min(ax, ay);
    const auto a = hn::IfThenElseZero(hn::Gt(big, hn::Zero(dd)), hn::Div(small, big));
    const auto s2 = hn::Mul(a, a);
    auto t = hn::Add(hn::Mul(hn::Set(dd, kAtan2Poly[0]), s2), hn::Set(dd, kAtan2Poly[1]));
    t = hn::Sub(hn::Mul(t, s2), hn::Set(dd, kAtan2Poly[2]));
    t = hn::Add(hn::Mul(hn::Mul(t, s2), a), a);
    t = hn::IfThenElse(hn::Gt(ay, ax), hn::Sub(hn::Set(dd, M_PI_2), t), t);
    t = hn::IfThenElse(hn::Lt(x, hn::Zero(dd)), hn::Sub(hn::Set(dd, M_PI), t), t);
    t = hn::IfThenElse(hn::Lt(y, hn::Zero(dd)), hn::Neg(t), t);
    hn::StoreU(r, dd, &b.r_all[i]);
    hn::StoreU(t, dd, &b.theta_all[i]);
    const auto keep = hn::AndNot(short_of_reach, hn::FirstN(dd, static_cast<std::size_t>(n - i)));
    near += static_cast<std::int32_t>(simd::append_lanes(keep, i, &b.sphere[near]));
  }
  b.r.resize(near), b.theta.resize(near);
  for (std::int32_t s = 0; s < near; ++s)
    b.r[s] = b.r_all[b.sphere[s]], b.theta[s] = b.theta_all[b.sphere[s]];
  return near;
}

template <>
inline std::int32_t WallLattice::find_windows(HWY_NAMESPACE::simd::Doubles dd, const double* X,
                                              std::int32_t near, Scratch& b) const {
  PERIGRAN_LATTICE_LANES;
  const Ints di;
  const auto lanes = static_cast<std::int32_t>(hn::Lanes(dd));
  const double dz = layer_spacing_;
  const int w =
      static_cast<int>(lift_.size()); // padded_radius_[k + w] is R_k for k in [−w, N_l + w]
  // 2. Each sphere's layers k_lo … k_hi (unwrapped) with σ² − Δz² − (R_k − r)² > 0, in order.
  // Room for all of them (k_hi − k_lo + 1 ≤ ⌊2σ/l_z⌋ + 2, rounding included) and for a whole vector
  // past the last.
  double widest = 0;
  for (std::int32_t s = 0; s < near; ++s)
    widest = std::max(widest, b.sigma[s]);
  const std::size_t most =
      static_cast<std::size_t>(near) * (static_cast<std::size_t>(2 * widest / dz) + 2) + lanes;
  if (b.entry_sphere.size() < most) {
    for (auto* list : {&b.entry_sphere, &b.entry_layer})
      list->resize(most);
    for (auto* column : {&b.entry_remaining, &b.entry_R, &b.entry_r, &b.entry_theta})
      column->resize(most);
  }
  // Through local pointers: a vector store may alias anything, so the compiler would otherwise
  // reload the lists' addresses after every one.
  std::int32_t* __restrict entry_sphere = b.entry_sphere.data();
  std::int32_t* __restrict entry_layer = b.entry_layer.data();
  double* __restrict entry_remaining = b.entry_remaining.data();
  double* __restrict entry_R = b.entry_R.data();
  double* __restrict entry_r = b.entry_r.data();
  double* __restrict entry_theta = b.entry_theta.data();
  std::int32_t live = 0;
  for (std::int32_t s = 0; s < near; ++s) {
    const double z = X[3 * b.sphere[s] + 2], r = b.r[s], sigma = b.sigma[s];
    const double cut2 = sigma * sigma;
    const int k_lo = static_cast<int>(std::ceil((z - sigma) / dz));
    const int k_hi = static_cast<int>(std::floor((z + sigma) / dz));
    const double theta = b.theta[s];
    if (k_lo < -w || k_hi > layers_ + w) { // a centre outside [0, L): layer by layer
      for (int kk = k_lo; kk <= k_hi; ++kk) {
        const int layer = wrap_layer(kk);
        const double delta_z = z - kk * dz, dr = radius_[layer] - r;
        const double remaining = cut2 - delta_z * delta_z - dr * dr;
        entry_sphere[live] = s, entry_layer[live] = kk;
        entry_remaining[live] = remaining, entry_R[live] = radius_[layer];
        entry_r[live] = r, entry_theta[live] = theta;
        live += remaining > 0;
      }
      continue;
    }
    for (int k0 = k_lo; k0 <= k_hi; k0 += lanes) {
      const auto kk = hn::Add(hn::Set(di, k0), hn::Iota(di, 0)); // not Iota(di, k0): see lanes.h
      const auto delta_z = hn::Sub(hn::Set(dd, z), hn::Mul(hn::PromoteTo(dd, kk), hn::Set(dd, dz)));
      const auto R = hn::LoadU(dd, &padded_radius_[k0 + w]);
      const auto dr = hn::Sub(R, hn::Set(dd, r));
      const auto remaining =
          hn::Sub(hn::Sub(hn::Set(dd, cut2), hn::Mul(delta_z, delta_z)), hn::Mul(dr, dr));
      const auto keep = hn::And(hn::Gt(remaining, hn::Zero(dd)),
                                hn::FirstN(dd, static_cast<std::size_t>(k_hi - k0 + 1)));
      // The live layers, and what their windows need (placed in lanes below).
      const simd::Survivors kept = simd::survivors(keep);
      const auto order = kept.order();
      hn::StoreU(hn::Set(di, s), di, entry_sphere + live);
      hn::StoreU(kept.from(k0), di, entry_layer + live);
      hn::StoreU(hn::TableLookupLanes(remaining, order), dd, entry_remaining + live);
      hn::StoreU(hn::TableLookupLanes(R, order), dd, entry_R + live);
      hn::StoreU(hn::Set(dd, r), dd, entry_r + live);
      hn::StoreU(hn::Set(dd, theta), dd, entry_theta + live);
      live += static_cast<std::int32_t>(kept.count);
    }
  }
  // Each live layer's window (azimuth_window, lane by lane its operations), and a bound on its
  // touching spheres.
  b.live = live;
  b.entry_j_lo.resize(static_cast<std::size_t>(live) + lanes);
  b.entry_j_hi.resize(static_cast<std::size_t>(live) + lanes);
  for (std::int32_t e = 0; e < live; e += lanes) {
    const auto remaining = hn::LoadU(dd, &b.entry_remaining[e]);
    const auto R = hn::LoadU(dd, &b.entry_R[e]), r = hn::LoadU(dd, &b.entry_r[e]);
    const auto theta = hn::LoadU(dd, &b.entry_theta[e]);
    const auto kk = hn::LoadU(di, &b.entry_layer[e]);
    const auto s2 = hn::IfThenElse(hn::Gt(r, hn::Set(dd, 1e-12)),
                                   hn::Div(remaining, hn::Mul(hn::Mul(hn::Set(dd, 4.0), r), R)),
                                   hn::Set(dd, 2.0));
    const auto u = hn::Sqrt(hn::Min(s2, hn::Set(dd, 1.0))); // lanes with s2 ≥ 1 take the ring
    const auto cubic = hn::Mul(hn::Mul(hn::Mul(hn::Set(dd, M_PI / 2 - 1), u), u), u);
    const auto half_window =
        hn::Add(hn::Mul(hn::Set(dd, 2.0), hn::Add(u, cubic)), hn::Set(dd, kAzimuthSlack));
    // The layer k folded into [0, N_l) (wrap_layer), and its parity's offset (layer_angle_offset).
    const auto below = hn::Lt(kk, hn::Zero(di));
    const auto layer = hn::IfThenElse(
        below, hn::Add(kk, hn::Set(di, layers_)),
        hn::IfThenElse(hn::Lt(kk, hn::Set(di, layers_)), kk, hn::Sub(kk, hn::Set(di, layers_))));
    const auto odd = hn::Eq(hn::PromoteTo(dd, hn::And(layer, hn::Set(di, 1))), hn::Set(dd, 1.0));
    const auto offset = hn::IfThenElseZero(odd, hn::Set(dd, 0.5 * angle_step_));
    const auto inv = hn::Set(dd, inv_angle_step_);
    const auto a = hn::Ceil(hn::Mul(hn::Sub(hn::Sub(theta, half_window), offset), inv));
    const auto c = hn::Floor(hn::Mul(hn::Sub(hn::Add(theta, half_window), offset), inv));
    // In doubles: a and c are small whole numbers, so c − a + 1 is exact.
    const auto ring = hn::Set(dd, static_cast<double>(per_layer_));
    const auto narrow = hn::And(hn::Lt(s2, hn::Set(dd, 1.0)),
                                hn::Lt(hn::Add(hn::Sub(c, a), hn::Set(dd, 1.0)), ring));
    hn::StoreU(hn::DemoteTo(di, hn::IfThenElseZero(narrow, a)), di, &b.entry_j_lo[e]);
    hn::StoreU(hn::DemoteTo(di, hn::IfThenElse(narrow, c, hn::Sub(ring, hn::Set(dd, 1.0)))), di,
               &b.entry_j_hi[e]);
  }
  // Whole vectors: lanes is a power of two, and j_hi − j_lo + lanes ≥ 0 (j_hi ≥ j_lo − 1).
  std::int32_t bound = 0;
  for (std::int32_t e = 0; e < live; ++e)
    bound += (b.entry_j_hi[e] - b.entry_j_lo[e] + lanes) & -lanes;
  return bound;
}

template <>
inline std::int32_t WallLattice::write_hits(HWY_NAMESPACE::simd::Doubles dd, const double* X,
                                            const WallContactColumns& out, const Scratch& b) const {
  PERIGRAN_LATTICE_LANES;
  const Ints di;
  const Longs dl;
  const auto lanes = static_cast<std::int32_t>(hn::Lanes(dd));
  // Through local pointers: the stores to the rows would otherwise make the compiler reload the
  // columns' addresses in every vector.
  std::int32_t* __restrict sphere_out = out.sphere;
  std::int64_t* __restrict key_out = out.key;
  double* __restrict dx_out = out.dx;
  double* __restrict dy_out = out.dy;
  double* __restrict dz_out = out.dz;
  double* __restrict r2_out = out.r2;
  double* __restrict sigma_out = out.sigma;
  double* __restrict vx_out = out.vx;
  double* __restrict vy_out = out.vy;
  double* __restrict vz_out = out.vz;
  const auto ring = hn::Set(di, per_layer_);
  std::int32_t hits = 0;
  // 3. The spheres of each window that touch, in order: each row from the lanes that measured it,
  // the arithmetic of for_each_contact_near (dx = (x − R cos θ_j, y − R sin θ_j, Δz),
  // r² = (dx² + dy²) + Δz², v_wall = Ṙ (cos θ_j, sin θ_j, 0)), the kept lanes moved to the front
  // of each vector and stored one vector after another.
  for (std::int32_t e = 0; e < b.live; ++e) {
    const std::int32_t s = b.entry_sphere[e], i = b.sphere[s], kk = b.entry_layer[e];
    const int layer = wrap_layer(kk), parity = layer & 1;
    const double* cos_table = padded_cos_[parity].data() + per_layer_; // j in [−N'_w, 2N'_w)
    const double* sin_table = padded_sin_[parity].data() + per_layer_;
    const double delta_z_e = X[3 * i + 2] - kk * layer_spacing_, sigma_e = b.sigma[s];
    const int j_lo = b.entry_j_lo[e], j_hi = b.entry_j_hi[e];
    const auto x = hn::Set(dd, X[3 * i]), y = hn::Set(dd, X[3 * i + 1]);
    const auto R = hn::Set(dd, b.entry_R[e]), R_dot = hn::Set(dd, radial_velocity_[layer]);
    const auto delta_z = hn::Set(dd, delta_z_e), dz2 = hn::Set(dd, delta_z_e * delta_z_e);
    const auto sigma = hn::Set(dd, sigma_e), cut2 = hn::Set(dd, sigma_e * sigma_e);
    const auto sphere = hn::Set(di, i);
    const auto key = hn::Set(dl, static_cast<std::int64_t>(layer) * per_layer_);
    for (int j0 = j_lo; j0 <= j_hi; j0 += lanes) {
      const auto c = hn::LoadU(dd, cos_table + j0), sn = hn::LoadU(dd, sin_table + j0);
      const auto ex = hn::Sub(x, hn::Mul(R, c));
      const auto ey = hn::Sub(y, hn::Mul(R, sn));
      const auto r2 = hn::Add(hn::Add(hn::Mul(ex, ex), hn::Mul(ey, ey)), dz2);
      const auto keep =
          hn::And(hn::Lt(r2, cut2), hn::FirstN(dd, static_cast<std::size_t>(j_hi - j0 + 1)));
      const simd::Survivors kept = simd::survivors(keep);
      const auto order = kept.order();
      hn::StoreU(hn::TableLookupLanes(ex, order), dd, dx_out + hits);
      hn::StoreU(hn::TableLookupLanes(ey, order), dd, dy_out + hits);
      hn::StoreU(hn::TableLookupLanes(r2, order), dd, r2_out + hits);
      hn::StoreU(hn::TableLookupLanes(hn::Mul(R_dot, c), order), dd, vx_out + hits);
      hn::StoreU(hn::TableLookupLanes(hn::Mul(R_dot, sn), order), dd, vy_out + hits);
      hn::StoreU(delta_z, dd, dz_out + hits);
      hn::StoreU(sigma, dd, sigma_out + hits);
      hn::StoreU(hn::Zero(dd), dd, vz_out + hits);
      hn::StoreU(sphere, di, sphere_out + hits);
      // The key: layer × N'_w + j folded into [0, N'_w) (j in [−N'_w, 2N'_w), wrap_azimuth).
      auto j = kept.from(j0);
      j = hn::IfThenElse(hn::Lt(j, hn::Zero(di)), hn::Add(j, ring), j);
      j = hn::IfThenElse(hn::Lt(j, ring), j, hn::Sub(j, ring));
      hn::StoreU(hn::Add(key, hn::PromoteTo(dl, j)), dl, key_out + hits);
      hits += static_cast<std::int32_t>(kept.count);
    }
  }
  return hits;
}

#undef PERIGRAN_LATTICE_LANES

} // namespace perigran
HWY_AFTER_NAMESPACE();

#endif // per-target include guard
