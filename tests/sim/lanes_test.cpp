// simd::append_lanes lists the kept lanes of a vector in order, whichever way the target takes (a
// compress with 8 lanes, a table with 4 or fewer); clamped_index and largest give their scalar
// references' results. Each test runs for every target of the build that this CPU runs
// (hwy/tests/hwy_gtest.h: a native build has one, a portable build up to five).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/simd/targets.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tests/sim/lanes_test.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include "sim/simd/lanes.h"

HWY_BEFORE_NAMESPACE();
// Outside namespace perigran: hwy_gtest.h's macros name ::testing unqualified.
namespace perigran_tests::HWY_NAMESPACE {
using namespace perigran;
namespace simd = perigran::HWY_NAMESPACE::simd;
namespace {

namespace hn = hwy::HWY_NAMESPACE;

void ListsEveryMaskOfAVectorInOrder() {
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

// simd::clamped_index: trunc(v) clamped to [0, hi] in every lane, also far outside int32's range.
void TruncatesAndClampsEveryLane() {
  const simd::Doubles dd;
  const std::size_t lanes = hn::Lanes(dd);
  const std::int32_t hi = 191;
  std::vector<double> values = {0.0,   -0.0, 0.3,  0.999, 1.0,   190.99, 191.0, 191.5,
                                192.0, -0.5, -1.0, -7.25, 3.5e9, -3.5e9, 1e300, -1e300};
  for (int k = 0; k < 400; ++k)
    values.push_back(-20.0 + 0.537 * k);
  auto reference = [&](double v) -> std::int64_t {
    if (!(v >= 0)) return 0;
    if (v >= hi) return hi;
    return static_cast<std::int64_t>(v);
  };
  values.resize((values.size() + lanes - 1) / lanes * lanes, 5.5);
  for (std::size_t i = 0; i < values.size(); i += lanes) {
    std::vector<std::int64_t> got(lanes);
    hn::StoreU(simd::clamped_index(hn::LoadU(dd, values.data() + i), hi), simd::Longs(),
               got.data());
    for (std::size_t l = 0; l < lanes; ++l)
      EXPECT_EQ(got[l], reference(values[i + l])) << values[i + l];
  }
}

// simd::largest: the scalar loop's maxima to the bit, for every length around the lanes
// (whole vectors and tails), with NaN entries skipped as std::max skips them, and 0 when every
// entry is negative.
void EqualsTheScalarMaximumForEveryLength() {
  std::vector<double> a, b;
  std::uint64_t state = 12345;
  auto uniform = [&] { // a fixed sequence (xorshift), the same on every machine
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < 64; ++k)
    a.push_back(0.1 * uniform() - 0.02), b.push_back(0.5 + uniform());
  a[5] = std::nan(""), a[17] = std::nan(""); // a run's NaN must not hide the others
  for (std::size_t n = 0; n <= a.size(); ++n) {
    double best_a = 0, best_ratio = 0;
    for (std::size_t m = 0; m < n; ++m) {
      best_a = std::max(best_a, a[m]);
      best_ratio = std::max(best_ratio, a[m] / b[m]);
    }
    const simd::Largest got = simd::largest(a.data(), b.data(), n);
    EXPECT_EQ(got.value, best_a) << "n " << n;
    EXPECT_EQ(got.ratio, best_ratio) << "n " << n;
  }
  const std::vector<double> negative(11, -1.0);
  const simd::Largest none = simd::largest(negative.data(), b.data(), negative.size());
  EXPECT_EQ(none.value, 0.0);
  EXPECT_EQ(none.ratio, 0.0);
  EXPECT_GT(simd::largest(a.data(), b.data(), a.size()).ratio, 0.05); // not trivially 0
}

} // namespace
} // namespace perigran_tests::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <hwy/tests/hwy_gtest.h>

namespace perigran_tests {
HWY_BEFORE_TEST(AppendLanes);
HWY_EXPORT_AND_TEST_P(AppendLanes, ListsEveryMaskOfAVectorInOrder);
HWY_BEFORE_TEST(ClampedIndex);
HWY_EXPORT_AND_TEST_P(ClampedIndex, TruncatesAndClampsEveryLane);
HWY_BEFORE_TEST(LargestRatio);
HWY_EXPORT_AND_TEST_P(LargestRatio, EqualsTheScalarMaximumForEveryLength);
} // namespace perigran_tests
#endif // HWY_ONCE
