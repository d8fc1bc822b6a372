// What the vector passes of the neighbour search share (sim/contact/pair_search.cpp,
// sim/wall/*.cpp): Highway's types for as many doubles as the build's instruction set holds (static
// dispatch, HWY_COMPILE_ONLY_STATIC: AVX-512 in a native build on this project's machine, 8
// lanes; Highway's scalar target, 1 lane, in a portable build), and the way each pass lists the
// lanes that survive its test without a branch.
//
// Every pass computes lane by lane the operations of its scalar reference in the same order, with
// no fused multiply-add (-ffp-contract=off), so its results are the scalar code's to the bit.
#pragma once
#include <cstddef>
#include <cstdint>

#include <hwy/highway.h>

#include "sim/simd/padding.h"

namespace perigran::simd {

namespace hn = hwy::HWY_NAMESPACE;
using Doubles = hn::ScalableTag<double>;
using Longs = hn::Rebind<std::int64_t, Doubles>;
using Ints = hn::Rebind<std::int32_t, Doubles>; // as many lanes as Doubles
using Keep = decltype(hn::FirstN(Doubles(), 0));

static_assert(hn::MaxLanes(Doubles()) <= kPad);

// Writes first + k for every lane k that `keep` holds, in order, at out[0 …], and returns how
// many. The whole vector is stored (out needs room for Lanes(Doubles()) entries); the entries past
// the count are overwritten by the next call. The lanes go through a compress in a register:
// Highway 1.0.3 compresses 64-bit lanes through a table that GCC copies to the stack each time,
// and a compress straight to memory is slow on some CPUs, so the mask moves to int32 lanes.
inline std::size_t append_lanes(Keep keep, std::int32_t first, std::int32_t* out) {
  const Doubles dd;
  const Ints di;
  std::uint8_t bits[8] = {};
  hn::StoreMaskBits(dd, keep, bits);
  // first + (0, 1, …): Iota with a variable start is built lane by lane from scalars (about 15
  // instructions with GCC 12); a constant Iota plus a broadcast is two.
  const auto index = hn::Add(hn::Set(di, first), hn::Iota(di, 0));
  hn::StoreU(hn::Compress(index, hn::LoadMaskBits(di, bits)), di, out);
  return hn::CountTrue(dd, keep);
}

} // namespace perigran::simd
