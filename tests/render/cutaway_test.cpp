#include "render/cutaway.h"
#include "render/sphere_instances.h"
#include "synthetic_scene.h"

#include <gtest/gtest.h>

using namespace perigran::render;

namespace {

const SceneBounds kTube = tube_bounds(2.5, 50.0, 0.5);

TEST(Cutaway, SideViewRemovesExactlyTheViewersHalfOfTheWall) {
  const Camera c = preset_camera(ViewPreset::side, kTube, 1.0); // viewer on +x
  const Cutaway half{90.0};
  EXPECT_TRUE(is_cut_away(half, c, {2, 0, 10}));
  EXPECT_TRUE(is_cut_away(half, c, {0.1, 2, 10}));
  EXPECT_FALSE(is_cut_away(half, c, {-0.1, 2, 10}));
  EXPECT_FALSE(is_cut_away(half, c, {-2, 0, 10}));
  const Cutaway narrow{30.0};
  EXPECT_TRUE(is_cut_away(narrow, c, {2, 0.5, 10}));
  EXPECT_FALSE(is_cut_away(narrow, c, {2, 2, 10})); // 45° off the viewer's direction
  EXPECT_FALSE(is_cut_away(Cutaway{0.0}, c, {2, 0, 10}));
}

TEST(Cutaway, LookingDownTheAxisCutsNothing) {
  const Camera c = preset_camera(ViewPreset::end_on, kTube, 1.0);
  for (double angle = 0; angle < 6.3; angle += 0.5)
    EXPECT_FALSE(is_cut_away(Cutaway{90.0}, c, {2 * std::cos(angle), 2 * std::sin(angle), 10}));
}

TEST(Cutaway, PerspectiveUsesTheDirectionToTheEye) {
  Camera c = preset_camera(ViewPreset::side, kTube, 1.0, Projection::perspective);
  // A point at the tube's side (y = 2) is seen at an angle: the eye at x > 0 lies on its +x side.
  EXPECT_TRUE(is_cut_away(Cutaway{90.0}, c, {0.05, 2, 25}));
  EXPECT_FALSE(is_cut_away(Cutaway{90.0}, c, {-0.05, -2, 25}));
}

TEST(Cutaway, InstanceListKeepsTransportedSpheresAndTheFarWall) {
  const ParticleFrame frame = fixtures::make_paper_like_frame();
  const Camera c = preset_camera(ViewPreset::side, kTube, 1.0);
  SceneStyle style;
  const auto instances = build_instances(frame, c, style);
  std::size_t transported = 0, wall = 0;
  for (const SphereInstance& s : instances) {
    if (SphereCode::is_wall(s.code)) {
      ++wall;
      EXPECT_LE(s.centre[0], 1e-9); // never on the viewer's (+x) side
    } else {
      ++transported;
    }
  }
  EXPECT_EQ(transported, frame.transported.size());
  EXPECT_NEAR(double(wall), 0.5 * double(frame.wall.size()), 0.02 * double(frame.wall.size()));
  style.draw_wall = false;
  EXPECT_EQ(build_instances(frame, c, style).size(), frame.transported.size());
}

} // namespace
