// The CPU occlusion culling (render/occlusion_cull.h) leaves out only what no pixel can show:
// exact cases in an orthographic view along −z, 80 pixels per unit at 800 × 800. (That the
// pictures do not change by one bit is IdPass.CullingChangesNotOnePixelInAnyView.)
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

double piece_area(const std::vector<SpherePiece>& pieces, std::uint32_t instance) {
  double area = 0;
  for (const SpherePiece& p : pieces)
    if (p.instance == instance) area += double(p.x1 - p.x0) * (p.y1 - p.y0);
  return area;
}

TEST(OcclusionCull, ASphereRightBehindAnEqualOneIsLeftOutThoughTheirSilhouettesCoincide) {
  // The end view's rings: equal spheres one behind the other. Their rims share every pixel, so
  // no tile on the rim is wholly inside either; the rim's pixel masks still hide the one behind.
  const Camera camera = looking_down_z();
  const std::vector<SphereInstance> in = {sphere(0.3f, 0.2f, 0.0f, 0.5f, 1),
                                          sphere(0.3f, 0.2f, -0.6f, 0.5f, 2),
                                          sphere(0.3f, 0.2f, -2.0f, 0.5f, 3)};
  EXPECT_EQ(codes(cull_hidden(in, camera, 800, 800)), (std::vector<std::uint32_t>{1}));
  // Moved outward by two pixels, the one behind shows a crescent: kept, over its rim only.
  const std::vector<SphereInstance> shifted = {sphere(0.3f, 0.2f, 0.0f, 0.5f, 1),
                                               sphere(0.325f, 0.2f, -0.3f, 0.5f, 2)};
  const auto pieces = visible_pieces(shifted, camera, 800, 800);
  EXPECT_EQ(codes(cull_hidden(shifted, camera, 800, 800)), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_LT(piece_area(pieces, 1), 0.4 * piece_area(pieces, 0)) << "the crescent, not the disc";
}

TEST(OcclusionCull, NeighboursCoverTogetherWhatNeitherCoversAlone) {
  // Two overlapping spheres side by side; a small one behind, where they meet: every tile it
  // touches holds the edges of both, covered only by their union.
  const Camera camera = looking_down_z();
  const std::vector<SphereInstance> in = {sphere(-0.3f, 0.0f, 0.0f, 0.5f, 1),
                                          sphere(0.3f, 0.0f, 0.0f, 0.5f, 2),
                                          sphere(0.0f, 0.0f, -1.0f, 0.15f, 3)};
  EXPECT_EQ(codes(cull_hidden(in, camera, 800, 800)), (std::vector<std::uint32_t>{1, 2}));
}

TEST(OcclusionCull, APartlyHiddenSphereIsDrawnOnlyWhereItMayShow) {
  const Camera camera = looking_down_z();
  // A big sphere in front hides the left half of one behind it.
  const std::vector<SphereInstance> in = {sphere(-1.0f, 0.0f, 1.0f, 1.0f, 1),
                                          sphere(0.0f, 0.0f, -1.0f, 0.5f, 2)};
  const auto pieces = visible_pieces(in, camera, 800, 800);
  const double whole = 2 * 0.5 * 80 + 3; // its bounding square's side, in pixels
  EXPECT_LT(piece_area(pieces, 1), 0.85 * whole * whole);
  EXPECT_GT(piece_area(pieces, 1), 0.3 * whole * whole);
  for (const SpherePiece& p : pieces) {
    EXPECT_LT(p.x0, p.x1);
    EXPECT_LT(p.y0, p.y1);
    EXPECT_TRUE(p.x0 >= 0 && p.y0 >= 0 && p.x1 <= 800 && p.y1 <= 800);
  }
}

TEST(OcclusionCull, InPerspectiveTooASphereBehindAnotherIsLeftOut) {
  Camera camera = looking_down_z();
  camera.projection = Projection::perspective;
  camera.fov_y_degrees = 30;
  // Off the axis, so the bounds' angles matter; the one behind is farther along the same ray.
  const std::vector<SphereInstance> in = {sphere(1.0f, 0.5f, 0.0f, 0.5f, 1),
                                          sphere(1.2f, 0.6f, -2.0f, 0.5f, 2),
                                          sphere(-1.5f, 0.0f, 0.0f, 0.3f, 3)};
  EXPECT_EQ(codes(cull_hidden(in, camera, 800, 800)), (std::vector<std::uint32_t>{1, 3}));
}

TEST(OcclusionCull, NothingIsLeftOutWhenNothingCoversIt) {
  const Camera camera = looking_down_z();
  std::vector<SphereInstance> in;
  for (int i = 0; i < 5; ++i)
    in.push_back(sphere(-4.0f + 2.0f * i, 0, -float(i), 0.4f, std::uint32_t(i + 1)));
  EXPECT_EQ(cull_hidden(in, camera, 800, 800).size(), in.size());
  // Spheres of a few pixels: one hides another whose pixels it all covers (at 1-pixel
  // resolution, though it covers no whole tile), not one moved by two pixels.
  const std::vector<SphereInstance> tiny = {sphere(0, 0, 1, 0.02f, 1), sphere(0, 0, 0, 0.01f, 2)};
  EXPECT_EQ(codes(cull_hidden(tiny, camera, 800, 800)), (std::vector<std::uint32_t>{1}));
  const std::vector<SphereInstance> beside = {sphere(0, 0, 1, 0.02f, 1),
                                              sphere(0.025f, 0, 0, 0.01f, 2)};
  EXPECT_EQ(cull_hidden(beside, camera, 800, 800).size(), 2u);
}
