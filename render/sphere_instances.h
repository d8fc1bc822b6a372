// Per-sphere instance data as uploaded to the GPU: one record per drawn sphere, with the
// cutaway already applied (wall spheres facing the viewer are simply not in the list, so they
// cost nothing per fragment). GL-free, so the tests check the list directly.
#pragma once
#include "render/camera.h"
#include "render/particle_frame.h"
#include "render/scene_style.h"

#include <cstdint>
#include <vector>

namespace perigran::render {

// The code an id pass writes per pixel: 0 for background, else which set and which index.
struct SphereCode {
  static constexpr std::uint32_t kWallBit = 0x80000000u;
  static std::uint32_t transported(std::size_t index) { return std::uint32_t(index + 1); }
  static std::uint32_t wall(std::size_t index) { return kWallBit | std::uint32_t(index + 1); }
  static bool is_wall(std::uint32_t code) { return (code & kWallBit) != 0; }
  static std::size_t index(std::uint32_t code) { return std::size_t(code & ~kWallBit) - 1; }
};

struct SphereInstance {
  float centre[3];
  float radius;
  std::uint8_t colour[4];
  float occlusion[3]; // world-space occlusion vector, see ambient_occlusion.h
  std::uint32_t code;
};
static_assert(sizeof(SphereInstance) == 36, "instance layout is uploaded as is");

// Transported spheres first, then the wall spheres the cutaway keeps.
std::vector<SphereInstance> build_instances(const ParticleFrame& frame, const Camera& camera,
                                            const SceneStyle& style);

// The per-particle value --color-by maps, for the colour range and the colour bar.
double colour_value(ColourBy colour_by, Vec3 velocity);

} // namespace perigran::render
