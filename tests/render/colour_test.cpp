#include "render/colour.h"
#include "render/sphere_instances.h"

#include <gtest/gtest.h>

using namespace perigran::render;

namespace {

void expect_near(Rgb got, Rgb want, double tolerance) {
  EXPECT_NEAR(got.r, want.r, tolerance);
  EXPECT_NEAR(got.g, want.g, tolerance);
  EXPECT_NEAR(got.b, want.b, tolerance);
}

TEST(Colour, ViridisMatchesMatplotlibsTableAtItsAnchors) {
  // matplotlib's viridis at 0, 1/4 (#3b528b), 1/2, 3/4 and 1.
  expect_near(viridis(0.0), {0.267004f, 0.004874f, 0.329415f}, 0.015);
  expect_near(viridis(0.25), {59 / 255.0f, 82 / 255.0f, 139 / 255.0f}, 0.015);
  expect_near(viridis(128 / 255.0), {0.127568f, 0.566949f, 0.550556f}, 0.015);
  expect_near(viridis(192 / 255.0), {0.369214f, 0.788888f, 0.382914f}, 0.015);
  expect_near(viridis(1.0), {0.993248f, 0.906157f, 0.143936f}, 0.015);
  expect_near(viridis(-3.0), viridis(0.0), 0.0); // clamped
}

TEST(Colour, ViridisLightnessIncreasesMonotonically) {
  double previous = -1;
  for (int i = 0; i <= 50; ++i) {
    const Rgb c = viridis(i / 50.0);
    const double luma = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(luma, previous);
    previous = luma;
  }
}

TEST(Colour, RangeNormalisationClampsAndHandlesADegenerateRange) {
  const ValueRange r{-1.0, 3.0};
  EXPECT_DOUBLE_EQ(r.normalise(1.0), 0.5);
  EXPECT_DOUBLE_EQ(r.normalise(-5.0), 0.0);
  EXPECT_DOUBLE_EQ(r.normalise(7.0), 1.0);
  EXPECT_DOUBLE_EQ((ValueRange{2.0, 2.0}).normalise(2.0), 0.5);
}

TEST(Colour, ColourByValues) {
  EXPECT_DOUBLE_EQ(colour_value(ColourBy::speed, {3, 0, 4}), 5.0);
  // u = -v_z: a sphere moving toward -z, with the wave, has u > 0, as it adds to J.
  EXPECT_DOUBLE_EQ(colour_value(ColourBy::u, {3, 0, -4}), 4.0);
  EXPECT_EQ(parse_colour_by("speed"), ColourBy::speed);
  EXPECT_EQ(parse_colour_by("u"), ColourBy::u);
  EXPECT_FALSE(parse_colour_by("vz").has_value()); // refused by the command, naming u
  EXPECT_EQ(parse_colour_by("none"), ColourBy::none);
  EXPECT_FALSE(parse_colour_by("pressure").has_value());
  EXPECT_EQ(to_rgb8(kTransportedRed), (Rgb8{158, 18, 18}));
}

} // namespace
