// Semantic tests on the id pass: which spheres are visible, independent of shading.
#include "render/input_error.h"
#include "render/sphere_instances.h"
#include "render/sphere_renderer.h"
#include "synthetic_scene.h"

#include <gtest/gtest.h>

using namespace perigran::render;

namespace {

SphereRenderer& shared_renderer() {
  static SphereRenderer renderer;
  return renderer;
}

// The paper-sized scene with one transported sphere placed on the axis at mid-length.
ParticleFrame scene_with_marker(std::size_t& marker) {
  ParticleFrame frame = fixtures::make_paper_like_frame();
  marker = frame.transported.size();
  frame.transported.centres.push_back({0, 0, 25});
  frame.transported.radii.push_back(0.5);
  frame.transported.ids.push_back(9999);
  frame.transported.velocities.push_back({0, 0, 0});
  return frame;
}

const SceneBounds kTube = tube_bounds(2.5, 50.0, 0.5);

TEST(IdPass, NoWallSphereOnTheViewersSideIsVisibleAndTheInnerSphereIs) {
  std::size_t marker = 0;
  const ParticleFrame frame = scene_with_marker(marker);
  for (Projection projection : {Projection::orthographic, Projection::perspective})
    for (ViewPreset preset : {ViewPreset::side, ViewPreset::oblique}) {
      const Camera camera = preset_camera(preset, kTube, 240.0 / 480.0, projection);
      const VisibleSpheres visible =
          visible_spheres(shared_renderer().render_ids(frame, camera, 240, 480, SceneStyle{}));
      ASSERT_FALSE(visible.wall.empty());
      for (std::size_t j : visible.wall) {
        const Vec3 c = frame.wall.centres[j];
        const Vec3 view = toward_viewer(camera, c);
        EXPECT_LE(c.x * view.x + c.y * view.y, 1e-9) << "wall sphere " << j << " faces the viewer";
      }
      EXPECT_TRUE(visible.transported.count(marker)) << "the sphere on the axis is hidden";
    }
}

TEST(IdPass, WithoutTheCutawayTheWallHidesTheInside) {
  std::size_t marker = 0;
  const ParticleFrame frame = scene_with_marker(marker);
  const Camera camera = preset_camera(ViewPreset::side, kTube, 0.5);
  SceneStyle closed;
  closed.cutaway.half_angle_degrees = 0.0;
  const VisibleSpheres visible =
      visible_spheres(shared_renderer().render_ids(frame, camera, 240, 480, closed));
  EXPECT_FALSE(visible.transported.count(marker));
  bool near_side_wall_seen = false;
  for (std::size_t j : visible.wall)
    near_side_wall_seen |= frame.wall.centres[j].x > 1.0;
  EXPECT_TRUE(near_side_wall_seen);
}

TEST(IdPass, NearerSphereWinsTheDepthTest) {
  ParticleFrame frame;
  frame.transported.centres = {{-1, 0, 25}, {1, 0, 25}}; // side view: +x is nearer
  frame.transported.radii = {0.5, 0.5};
  frame.transported.ids = {0, 1};
  const Camera camera = preset_camera(ViewPreset::side, kTube, 1.0);
  const IdImage ids = shared_renderer().render_ids(frame, camera, 200, 200, SceneStyle{});
  EXPECT_EQ(ids.codes[100 * 200 + 100], SphereCode::transported(1));
  const VisibleSpheres visible = visible_spheres(ids);
  EXPECT_EQ(visible.transported, (std::set<std::size_t>{1}));
}

TEST(EmptyScene, RendersTheBackgroundOnly) {
  const ParticleFrame empty;
  const Camera camera = preset_camera(ViewPreset::side, kTube, 4.0 / 3.0);
  SceneStyle style;
  style.background = {0.2f, 0.4f, 0.6f};
  const Image image = shared_renderer().render(empty, camera, 64, 48, style);
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x)
      ASSERT_EQ(image.at(x, y), (Rgb8{51, 102, 153}));
  EXPECT_TRUE(
      visible_spheres(shared_renderer().render_ids(empty, camera, 64, 48, style)).wall.empty());
}

TEST(ImageSize, ZeroOrBeyondTheLimitIsBadInput) {
  SphereRenderer& r = shared_renderer();
  const ParticleFrame empty;
  const Camera camera = preset_camera(ViewPreset::side, kTube, 1.0);
  EXPECT_GE(r.max_image_size(), 4096);
  EXPECT_THROW(r.render(empty, camera, 0, 10, SceneStyle{}), InputError);
  EXPECT_THROW(r.render(empty, camera, 10, -1, SceneStyle{}), InputError);
  EXPECT_THROW(r.render(empty, camera, r.max_image_size() + 1, 10, SceneStyle{}), InputError);
  EXPECT_EQ(r.render(empty, camera, 1, 1, SceneStyle{}).width, 1); // the smallest size works
  EXPECT_FALSE(r.gl_renderer().empty());
}

} // namespace

// Occlusion culling (occlusion_cull.h) may leave out only what no pixel shows: every view of the
// paper-sized scene, both projections, gives the same bytes with it as without it, in colour
// and in sphere codes. (Shading reads the pixel's ray from the pixel alone, so the pieces
// cannot change a bit, and ties between equally near spheres go the same way.)
TEST(IdPass, CullingChangesNotOnePixelInAnyView) {
  SphereRenderer& renderer = shared_renderer();
  for (std::uint64_t seed : {11u, 12u}) {
    const ParticleFrame frame = fixtures::make_paper_like_frame(seed);
    for (Projection projection : {Projection::orthographic, Projection::perspective})
      for (ViewPreset preset : {ViewPreset::side, ViewPreset::end_on, ViewPreset::oblique}) {
        const Camera camera = preset_camera(preset, kTube, 1.0, projection);
        SCOPED_TRACE(std::string(preset == ViewPreset::side     ? "side"
                                 : preset == ViewPreset::end_on ? "end"
                                                                : "oblique") +
                     (projection == Projection::orthographic ? ", orthographic" : ", perspective") +
                     ", seed " + std::to_string(seed));
        renderer.set_occlusion_culling(false);
        const Image whole = renderer.render(frame, camera, 800, 800, SceneStyle{});
        const IdImage whole_ids = renderer.render_ids(frame, camera, 800, 800, SceneStyle{});
        renderer.set_occlusion_culling(true);
        const Image culled = renderer.render(frame, camera, 800, 800, SceneStyle{});
        const IdImage culled_ids = renderer.render_ids(frame, camera, 800, 800, SceneStyle{});
        std::size_t colour_differs = 0, code_differs = 0;
        for (std::size_t k = 0; k < whole.pixels.size(); ++k)
          colour_differs += whole.pixels[k] != culled.pixels[k];
        for (std::size_t k = 0; k < whole_ids.codes.size(); ++k)
          code_differs += whole_ids.codes[k] != culled_ids.codes[k];
        EXPECT_EQ(colour_differs, 0u);
        EXPECT_EQ(code_differs, 0u);
        // Not a vacuous comparison: the picture shows both wall and transported spheres.
        const VisibleSpheres visible = visible_spheres(culled_ids);
        EXPECT_GT(visible.wall.size(), 100u);
        EXPECT_FALSE(visible.transported.empty());
      }
  }
  renderer.set_occlusion_culling(true);
}
