// What the vector passes of the neighbour search share (sim/contact/pair_search-inl.h,
// sim/wall/*-inl.h, sim/contact/contact_forces-inl.h): Highway's types for as many doubles as the
// target holds, the way each pass lists the lanes that survive its test without a branch, and the
// neighbour loop's largest overlap in lanes.
//
// A per-target header in Highway's sense: it is included once for every target a translation unit
// compiles (hwy/foreach_target.h, as sim/run/force_kernels.cpp does) and its contents live in
// perigran::HWY_NAMESPACE::simd, compiled for that target. Which targets: sim/simd/targets.h. A
// file that includes it without foreach_target.h gets the build's baseline target alone, in
// either mode.
//
// Every pass computes lane by lane the operations of its scalar reference in the same order, with
// no fused multiply-add (-ffp-contract=off), so its results are the scalar code's to the bit, on
// every target.

// Toggled include guard (a per-target header is included again for each target).
#if defined(PERIGRAN_SIM_SIMD_LANES_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PERIGRAN_SIM_SIMD_LANES_H_
#undef PERIGRAN_SIM_SIMD_LANES_H_
#else
#define PERIGRAN_SIM_SIMD_LANES_H_
#endif

#include <bit>
#include <cstddef>
#include <cstdint>

#include "sim/simd/padding.h"
#include "sim/simd/targets.h"

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace perigran::HWY_NAMESPACE::simd {

namespace hn = hwy::HWY_NAMESPACE;
using ::perigran::simd::kPad;
using Doubles = hn::ScalableTag<double>;
using Longs = hn::Rebind<std::int64_t, Doubles>;
using Ints = hn::Rebind<std::int32_t, Doubles>; // as many lanes as Doubles
using Keep = decltype(hn::FirstN(Doubles(), 0));

inline constexpr std::size_t kLanes = hn::MaxLanes(Doubles());
static_assert(kLanes <= static_cast<std::size_t>(kPad));

// For a vector of L ≤ 4 lanes: row m lists, lowest first, the lanes whose bits are set in m (the
// rest of the row is 0).
template <std::size_t L> struct LaneTable {
  alignas(64) std::int32_t lane[std::size_t{1} << L][L];
  constexpr LaneTable() : lane{} {
    for (std::size_t m = 0; m < (std::size_t{1} << L); ++m)
      for (std::size_t b = 0, k = 0; b < L; ++b)
        if ((m >> b) & 1) lane[m][k++] = static_cast<std::int32_t>(b);
  }
};
inline constexpr LaneTable<(kLanes <= 4 ? kLanes : 1)> kLaneTable{};

// The lanes that `keep` holds, lowest first: their numbers (int32 lanes, from lane 0 on; the
// lanes past the count hold any number), how many, and the permutation that moves them to the
// front of a vector of doubles in that order (hn::TableLookupLanes), so that a pass can store the
// kept lanes of several vectors one after another without a branch.
// - 8 lanes (AVX-512): the numbers go through a compress in a register. Highway 1.0.3 compresses
//   64-bit lanes through a table that GCC copies to the stack at each call, and a compress straight
//   to memory is slow on some CPUs, so the mask moves to int32 lanes.
// - 4 lanes or fewer (AVX2, SSE4, scalar): the numbers are one load from kLaneTable, indexed by
//   the mask's bits. Highway's compress of four int32 lanes also copies its table (256 bytes, a
//   call to memcpy) to the stack at each call.
struct Survivors {
  hn::Vec<Ints> lanes;
  std::size_t count;
  // The permutation, built on demand (append_lanes needs none).
  auto order() const { return hn::IndicesFromVec(Doubles(), hn::PromoteTo(Longs(), lanes)); }
  // first + the kept lanes' numbers: the indices of the kept entries of a vector that starts at
  // entry `first`. (Iota with a variable start is built lane by lane from scalars, about 15
  // instructions with GCC 12; a broadcast added to the numbers is two.)
  hn::Vec<Ints> from(std::int32_t first) const { return hn::Add(hn::Set(Ints(), first), lanes); }
};
inline Survivors survivors(Keep keep) {
  const Doubles dd;
  const Ints di;
  std::uint8_t bits[8] = {};
  hn::StoreMaskBits(dd, keep, bits);
  if constexpr (kLanes <= 4) {
    const unsigned m = bits[0] & ((1u << kLanes) - 1);
    return {hn::LoadU(di, kLaneTable.lane[m]), static_cast<std::size_t>(std::popcount(m))};
  } else {
    return {hn::Compress(hn::Iota(di, 0), hn::LoadMaskBits(di, bits)), hn::CountTrue(dd, keep)};
  }
}

// Writes first + k for every lane k that `keep` holds, in order, at out[0 …], and returns how
// many. The whole vector is stored (out needs room for Lanes(Doubles()) entries); the entries past
// the count are overwritten by the next call.
inline std::size_t append_lanes(Keep keep, std::int32_t first, std::int32_t* out) {
  const Survivors kept = survivors(keep);
  hn::StoreU(kept.from(first), Ints(), out);
  return kept.count;
}

// trunc(v) clamped to [0, hi] lane by lane, as int32 lanes (clamped_index32) or int64 lanes
// (clamped_index, for GatherIndex), the same numbers as std::clamp of a conversion to int64.
// Through int32 lanes because a conversion of double to int64 in lanes, and int64 minimum and
// maximum, take AVX-512: on AVX2 Highway builds the conversion from about 30 integer
// instructions. Lanes beyond int32's range (or NaN) come out as 0 or hi, as they would clamped.
inline hn::Vec<Ints> clamped_index32(hn::Vec<Doubles> v, std::int32_t hi) {
  const Ints di;
  return hn::Min(hn::Max(hn::DemoteTo(di, v), hn::Zero(di)), hn::Set(di, hi));
}
inline hn::Vec<Longs> clamped_index(hn::Vec<Doubles> v, std::int32_t hi) {
  return hn::PromoteTo(Longs(), clamped_index32(v, hi));
}

// The largest of 0 and a[m], and of 0 and a[m] / b[m], over m < n, in one pass, as the scalar loop
//   value = ratio = 0; for m: value = std::max(value, a[m]), ratio = std::max(ratio, a[m] / b[m]);
// gives them: lane by lane the same division (exactly rounded), and a lane keeps its value unless
// the new one is larger, so a NaN is skipped as std::max skips it. A maximum is the same in any
// order, so the lanes may each take every Lanes-th entry. (GCC does not run that loop in lanes
// even under `omp simd reduction(max)`: a division a row, one at a time.)
struct Largest {
  double value, ratio;
};
inline Largest largest(const double* a, const double* b, std::size_t n) {
  const Doubles dd;
  const std::size_t lanes = hn::Lanes(dd);
  auto value = hn::Zero(dd), ratio = hn::Zero(dd);
  std::size_t m = 0;
  for (; m + lanes <= n; m += lanes) {
    const auto v = hn::LoadU(dd, a + m), q = hn::Div(v, hn::LoadU(dd, b + m));
    value = hn::IfThenElse(hn::Lt(value, v), v, value);
    ratio = hn::IfThenElse(hn::Lt(ratio, q), q, ratio);
  }
  if (m < n) { // the tail, through masked loads (no read past the arrays)
    const auto mask = hn::FirstN(dd, n - m);
    const auto v = hn::MaskedLoad(mask, dd, a + m);
    const auto q =
        hn::Div(v, hn::IfThenElse(mask, hn::MaskedLoad(mask, dd, b + m), hn::Set(dd, 1.0)));
    value = hn::IfThenElse(hn::And(mask, hn::Lt(value, v)), v, value);
    ratio = hn::IfThenElse(hn::And(mask, hn::Lt(ratio, q)), q, ratio);
  }
  alignas(64) double lane_value[kLanes], lane_ratio[kLanes];
  hn::Store(value, dd, lane_value);
  hn::Store(ratio, dd, lane_ratio);
  Largest out{0, 0};
  for (std::size_t k = 0; k < lanes; ++k) {
    out.value = out.value < lane_value[k] ? lane_value[k] : out.value;
    out.ratio = out.ratio < lane_ratio[k] ? lane_ratio[k] : out.ratio;
  }
  return out;
}

} // namespace perigran::HWY_NAMESPACE::simd
HWY_AFTER_NAMESPACE();

#endif // per-target include guard
