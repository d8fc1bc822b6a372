#include "render/camera.h"

#include <gtest/gtest.h>

using namespace perigran::render;

namespace {

const SceneBounds kTube = tube_bounds(2.5, 50.0, 0.5);

TEST(Camera, ViewMatrixIsARigidMotionThatPutsTheEyeAtTheOrigin) {
  Camera c;
  c.eye = {3, -2, 7};
  c.target = {0, 1, 2};
  c.up = {0, 0, 1};
  const Mat4 v = view_matrix(c);
  const Vec4 eye = v * Vec4{3, -2, 7, 1};
  EXPECT_NEAR(eye.x, 0, 1e-12);
  EXPECT_NEAR(eye.y, 0, 1e-12);
  EXPECT_NEAR(eye.z, 0, 1e-12);
  const Vec4 target = v * Vec4{0, 1, 2, 1};
  EXPECT_NEAR(target.x, 0, 1e-12);
  EXPECT_NEAR(target.y, 0, 1e-12);
  EXPECT_NEAR(target.z, -length(Vec3{3, -3, 5}), 1e-12); // straight ahead is -z in view space
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = 0;
      for (int k = 0; k < 3; ++k)
        d += v.at(i, k) * v.at(j, k);
      EXPECT_NEAR(d, i == j ? 1.0 : 0.0, 1e-12);
    }
}

TEST(Camera, SideViewHasTheAxisVerticalWithSmallZAtTheTop) {
  // The paper's wave sin(2π(ct + z)/λ) travels toward −z; with up = −z it travels upward.
  const Camera c = preset_camera(ViewPreset::side, kTube, 0.5);
  const auto top = project_to_pixel(c, {0, 0, 5}, 400, 800);
  const auto bottom = project_to_pixel(c, {0, 0, 45}, 400, 800);
  EXPECT_LT(top.y, bottom.y);
  EXPECT_NEAR(top.x, 200, 1e-9);
  EXPECT_NEAR(bottom.x, 200, 1e-9);
  const auto centre = project_to_pixel(c, kTube.centre(), 400, 800);
  EXPECT_NEAR(centre.x, 200, 1e-9);
  EXPECT_NEAR(centre.y, 400, 1e-9);
  // The viewer sits on the +x side: +x is nearer (smaller depth) than −x.
  EXPECT_LT(project_to_pixel(c, {2, 0, 25}, 400, 800).depth,
            project_to_pixel(c, {-2, 0, 25}, 400, 800).depth);
}

TEST(Camera, PresetsFrameTheWholeTubeInsideTheImage) {
  for (ViewPreset preset : {ViewPreset::side, ViewPreset::end_on, ViewPreset::oblique})
    for (Projection projection : {Projection::orthographic, Projection::perspective})
      for (double aspect : {0.3, 1.0, 2.0}) {
        const int h = 300, w = int(aspect * h);
        const Camera c = preset_camera(preset, kTube, double(w) / h, projection);
        double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
        for (int corner = 0; corner < 8; ++corner) {
          const Vec3 p{(corner & 1) ? kTube.upper.x : kTube.lower.x,
                       (corner & 2) ? kTube.upper.y : kTube.lower.y,
                       (corner & 4) ? kTube.upper.z : kTube.lower.z};
          const auto px = project_to_pixel(c, p, w, h);
          EXPECT_GT(px.depth, 0.0);
          EXPECT_LT(px.depth, 1.0);
          min_x = std::min(min_x, px.x), max_x = std::max(max_x, px.x);
          min_y = std::min(min_y, px.y), max_y = std::max(max_y, px.y);
        }
        EXPECT_GE(min_x, -0.5) << int(preset) << " " << int(projection) << " " << aspect;
        EXPECT_LE(max_x, w + 0.5);
        EXPECT_GE(min_y, -0.5);
        EXPECT_LE(max_y, h + 0.5);
        // ...and fills it along one side: up to the 4 % margin for orthographic views; perspective
        // views frame the box's nearest face, so its far parts appear smaller.
        const double fill = std::max((max_x - min_x) / w, (max_y - min_y) / h);
        EXPECT_GT(fill, projection == Projection::orthographic ? 0.95 : 0.75)
            << int(preset) << " " << aspect;
      }
}

TEST(Camera, ZoomMagnifiesAboutTheTarget) {
  const Camera wide = preset_camera(ViewPreset::side, kTube, 1.0);
  const Camera close = preset_camera(ViewPreset::side, kTube, 1.0, Projection::orthographic, 4.0);
  EXPECT_NEAR(close.ortho_height * 4.0, wide.ortho_height, 1e-9);
  const auto a = project_to_pixel(wide, {0, 0, 30}, 500, 500),
             b = project_to_pixel(close, {0, 0, 30}, 500, 500);
  EXPECT_NEAR(b.y - 250, 4.0 * (a.y - 250), 1e-6);
}

TEST(Camera, PerspectiveMakesNearerThingsLarger) {
  const Camera c = preset_camera(ViewPreset::side, kTube, 1.0, Projection::perspective);
  const double near_span =
      project_to_pixel(c, {2, 0, 20}, 500, 500).y - project_to_pixel(c, {2, 0, 30}, 500, 500).y;
  const double far_span =
      project_to_pixel(c, {-2, 0, 20}, 500, 500).y - project_to_pixel(c, {-2, 0, 30}, 500, 500).y;
  EXPECT_GT(std::abs(near_span), std::abs(far_span) * 1.01);
}

TEST(Camera, ExplicitCameraKeepsItsDirectionAndRejectsAParallelUp) {
  const Camera c =
      explicit_camera({10, 10, 25}, {0, 0, 25}, {0, 0, -1}, Projection::orthographic, kTube, 1.0);
  const Vec3 f = forward_direction(c);
  EXPECT_NEAR(f.x, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(f.y, -std::sqrt(0.5), 1e-12);
  EXPECT_THROW(
      explicit_camera({0, 0, 60}, {0, 0, 25}, {0, 0, 1}, Projection::orthographic, kTube, 1.0),
      std::invalid_argument);
  EXPECT_THROW(
      explicit_camera({0, 0, 25}, {0, 0, 25}, {0, 0, 1}, Projection::orthographic, kTube, 1.0),
      std::invalid_argument);
}

TEST(Camera, ViewNamesParse) {
  EXPECT_EQ(parse_view_preset("side"), ViewPreset::side);
  EXPECT_EQ(parse_view_preset("end"), ViewPreset::end_on);
  EXPECT_EQ(parse_view_preset("oblique"), ViewPreset::oblique);
  EXPECT_FALSE(parse_view_preset("top").has_value());
}

} // namespace
