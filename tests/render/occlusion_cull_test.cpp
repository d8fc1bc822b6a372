// The CPU occlusion culling (render/occlusion_cull.h) leaves out only spheres no pixel can show:
// exact cases in an orthographic view along −z. (That the pictures do not change is the golden
// images' part: Golden.EndOnView is drawn through it.)
#include "render/occlusion_cull.h"

#include <gtest/gtest.h>

using namespace perigran::render;

namespace {

SphereInstance sphere(float x, float y, float z, float r, std::uint32_t code) {
  SphereInstance s{};
  s.centre[0] = x, s.centre[1] = y, s.centre[2] = z;
  s.radius = r;
  s.code = code;
  return s;
}

Camera looking_down_z() {
  Camera c;
  c.projection = Projection::orthographic;
  c.eye = {0, 0, 10};
  c.target = {0, 0, 0};
  c.up = {0, 1, 0};
  c.ortho_height = 10;
  c.near_plane = 0.1;
  c.far_plane = 100;
  return c;
}

std::vector<std::uint32_t> codes(const std::vector<SphereInstance>& v) {
  std::vector<std::uint32_t> out;
  for (const auto& s : v)
    out.push_back(s.code);
  return out;
}

} // namespace

TEST(OcclusionCull, ASphereWhollyBehindABiggerOneIsLeftOutAndOnePeekingOutIsKept) {
  const Camera camera = looking_down_z();
  // 80 pixels per unit at 800 × 800. Big sphere in front (z = 2, r = 2), small ones behind it.
  const std::vector<SphereInstance> in = {
      sphere(0.0f, 0.0f, -3.0f, 0.5f, 1),  // behind, within the inscribed square: hidden
      sphere(0, 0, 2, 2, 2),               // the occluder
      sphere(1.9f, 0.0f, -3.0f, 0.5f, 3),  // behind but reaching past the occluder's edge
      sphere(0.5f, 0.5f, 3.5f, 0.3f, 4),   // in front of the occluder
      sphere(30.0f, 0.0f, 0.0f, 0.5f, 5)}; // off the image
  const auto kept = codes(cull_hidden(in, camera, 800, 800));
  EXPECT_EQ(kept, (std::vector<std::uint32_t>{2, 3, 4})) << "original order kept";
}

TEST(OcclusionCull, NothingIsLeftOutWhenNothingCoversIt) {
  const Camera camera = looking_down_z();
  std::vector<SphereInstance> in;
  for (int i = 0; i < 5; ++i)
    in.push_back(sphere(-4.0f + 2.0f * i, 0, -float(i), 0.4f, std::uint32_t(i + 1)));
  EXPECT_EQ(cull_hidden(in, camera, 800, 800).size(), in.size());
  // Too small to cover a whole cell: a sphere of 2 pixels never hides another.
  const std::vector<SphereInstance> tiny = {sphere(0, 0, 1, 0.02f, 1), sphere(0, 0, 0, 0.01f, 2)};
  EXPECT_EQ(cull_hidden(tiny, camera, 800, 800).size(), 2u);
}
