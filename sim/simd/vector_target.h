// Which vector target the neighbour search's passes run on: in a native build the build's one
// target (its -march), in a portable build the widest of its targets (sim/simd/targets.h) that the
// CPU supports, or the one the environment variable PERIGRAN_VECTOR_TARGET names (for tests that
// compare targets, and to rule a target out when a result is in doubt). Defined with the passes,
// in sim/run/force_kernels.cpp.
#pragma once
#include <string>
#include <vector>

namespace perigran::simd {

// What perigran bench prints, e.g. "AVX3_DL, 8 doubles a vector".
std::string vector_target();

// The targets of this build that this CPU runs, widest first (Highway's names: AVX3_DL, AVX3,
// AVX2, SSE4, EMU128); the first is the one chosen unless PERIGRAN_VECTOR_TARGET names another.
std::vector<std::string> available_vector_targets();

} // namespace perigran::simd
