// Which instruction set the neighbour search's vector passes were compiled for (Highway's static
// target: the build's -march), for what perigran bench prints, e.g. "AVX3_DL, 8 doubles a vector".
#pragma once
#include <string>

namespace perigran::simd {

std::string vector_target();

} // namespace perigran::simd
