#include "render/frame_selection.h"
#include "render/option_values.h"

#include <gtest/gtest.h>

using namespace perigran::render;

namespace {

const std::vector<double> kTimes{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};

TEST(FrameSelection, WindowAndStride) {
  FrameSelection s;
  s.every = 3;
  s.from = 2.0;
  s.to = 9.5;
  EXPECT_EQ(select_frames(kTimes, s), (std::vector<std::size_t>{2, 5, 8}));
}

TEST(FrameSelection, MontageSpreadsEvenlyIncludingBothEnds) {
  FrameSelection s;
  s.montage = 5;
  EXPECT_EQ(select_frames(kTimes, s), (std::vector<std::size_t>{0, 3, 5, 8, 10}));
  s.montage = 1;
  EXPECT_EQ(select_frames(kTimes, s), (std::vector<std::size_t>{0}));
}

TEST(FrameSelection, ImpossibleSelectionsAreBadInput) {
  FrameSelection s;
  s.from = 20;
  EXPECT_THROW(select_frames(kTimes, s), InputError);
  s = {};
  s.every = 0;
  EXPECT_THROW(select_frames(kTimes, s), InputError);
  s = {};
  s.montage = 12;
  EXPECT_THROW(select_frames(kTimes, s), InputError);
  s = {};
  s.from = 5, s.to = 4;
  EXPECT_THROW(select_frames(kTimes, s), InputError);
}

TEST(OptionValues, SizesAndVectors) {
  EXPECT_EQ(parse_image_size("320x240"), (std::pair<int, int>{320, 240}));
  EXPECT_THROW(parse_image_size("0x240"), InputError);
  EXPECT_THROW(parse_image_size("320"), InputError);
  EXPECT_THROW(parse_image_size("-3x4"), InputError);
  EXPECT_THROW(parse_image_size("3.5x4"), InputError);
  const Vec3 v = parse_vector("1,-2.5,3e1", "--eye");
  EXPECT_EQ(v.x, 1.0);
  EXPECT_EQ(v.y, -2.5);
  EXPECT_EQ(v.z, 30.0);
  EXPECT_THROW(parse_vector("1,2", "--eye"), InputError);
  EXPECT_THROW(parse_vector("1,a,2", "--eye"), InputError);
}

} // namespace
