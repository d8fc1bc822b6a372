#include "sim/simd/vector_target.h"

#include "sim/simd/lanes.h"

namespace perigran::simd {

std::string vector_target() {
  const std::size_t lanes = hn::Lanes(Doubles());
  return std::string(hwy::TargetName(HWY_STATIC_TARGET)) + ", " + std::to_string(lanes) +
         (lanes == 1 ? " double a vector" : " doubles a vector");
}

} // namespace perigran::simd
