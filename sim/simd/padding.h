// How far past its last entry an array that the vector passes load from is padded, so that a
// vector load starting at a valid entry stays inside it: at least the widest target's lanes of
// doubles (sim/simd/lanes.h checks it). Free of Highway, for the headers that size such arrays.
#pragma once

namespace perigran::simd {

inline constexpr int kPad = 16;

} // namespace perigran::simd
