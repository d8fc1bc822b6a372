// simd::append_lanes lists the kept lanes of a vector in order, whichever way the build's
// instruction set takes (a compress with 8 lanes, a table with 4 or fewer).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "sim/simd/lanes.h"

namespace perigran {
namespace {

namespace hn = simd::hn;

TEST(AppendLanes, ListsEveryMaskOfAVectorInOrder) {
  const simd::Doubles dd;
  const std::size_t lanes = hn::Lanes(dd);
  ASSERT_EQ(lanes, simd::kLanes);
  for (unsigned m = 0; m < (1u << lanes); ++m) {
    std::uint8_t bits[8] = {static_cast<std::uint8_t>(m)};
    const auto keep = hn::LoadMaskBits(dd, bits);
    // Two calls in a row, as the passes make them: the second starts at the first's count.
    std::vector<std::int32_t> out(2 * lanes + simd::kPad, -1);
    const std::size_t first = simd::append_lanes(keep, 1000, out.data());
    const std::size_t second = simd::append_lanes(keep, 2000, out.data() + first);
    std::vector<std::int32_t> expected;
    for (std::int32_t start : {1000, 2000})
      for (unsigned b = 0; b < lanes; ++b)
        if ((m >> b) & 1) expected.push_back(start + static_cast<std::int32_t>(b));
    ASSERT_EQ(first + second, expected.size()) << "mask " << m;
    out.resize(first + second);
    EXPECT_EQ(out, expected) << "mask " << m;
  }
}

} // namespace
} // namespace perigran
