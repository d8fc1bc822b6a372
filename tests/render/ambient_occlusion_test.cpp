#include "render/ambient_occlusion.h"

#include <gtest/gtest.h>

using namespace perigran::render;

namespace {

SphereSet spheres(std::vector<Vec3> centres) {
  SphereSet s;
  s.centres = centres;
  s.radii.assign(centres.size(), 0.5);
  s.ids.resize(centres.size());
  return s;
}

TEST(AmbientOcclusion, ShareIsTheSolidAngleFadedWithTheGap) {
  // Touching equal spheres: the neighbour covers (1 - cos 30°) / 2 of the sky.
  EXPECT_NEAR(occlusion_share(0.5, 0.5, 1.0), 0.5 * (1 - std::sqrt(0.75)), 1e-12);
  EXPECT_NEAR(occlusion_share(0.5, 0.5, 1.25), 0.5 * 0.5 * (1 - std::sqrt(1 - 0.16)), 1e-12);
  EXPECT_EQ(occlusion_share(0.5, 0.5, 1.6), 0.0); // gap beyond one radius
}

TEST(AmbientOcclusion, VectorsPointTowardTheNeighbours) {
  ParticleFrame frame;
  frame.transported = spheres({{0, 0, 0}, {1, 0, 0}, {10, 0, 0}});
  frame.wall = spheres({{0, 0, -1}, {0, 0.3, -1}, {10, 10, 10}});
  const OcclusionVectors o = estimate_occlusion(frame);
  ASSERT_EQ(o.transported.size(), 3u);
  EXPECT_GT(o.transported[0].x, 0.0); // toward its neighbour at +x
  EXPECT_LT(o.transported[0].z, 0.0); // and toward the wall below
  EXPECT_LT(o.transported[1].x, 0.0);
  EXPECT_EQ(length(o.transported[2]), 0.0); // alone
  EXPECT_GT(o.wall[0].z, 0.0);              // the wall sphere is occluded from above
  EXPECT_EQ(length(o.wall[2]), 0.0);
}

TEST(AmbientOcclusion, WallSpheresDoNotOccludeEachOther) {
  ParticleFrame frame;
  frame.wall = spheres({{0, 0, 0}, {0.3, 0, 0}});
  const OcclusionVectors o = estimate_occlusion(frame);
  EXPECT_EQ(length(o.wall[0]), 0.0);
  EXPECT_EQ(length(o.wall[1]), 0.0);
}

} // namespace
