// Draws spheres as ray-cast impostors into an off-screen framebuffer: one instanced quad per
// sphere, the exact sphere surface and depth computed in the fragment shader, Phong lighting
// with per-sphere directional ambient occlusion. Owns the GL context.
#pragma once
#include "render/camera.h"
#include "render/image.h"
#include "render/particle_frame.h"
#include "render/scene_style.h"

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace perigran::render {

// Per-pixel sphere codes of an id pass (see SphereCode), top row first.
struct IdImage {
  int width = 0, height = 0;
  std::vector<std::uint32_t> codes;
};

struct VisibleSpheres {
  std::set<std::size_t> transported; // indices into frame.transported
  std::set<std::size_t> wall;        // indices into frame.wall
};
VisibleSpheres visible_spheres(const IdImage& ids);

class SphereRenderer {
public:
  // Creates the off-screen context; throws std::runtime_error if there is none.
  SphereRenderer();
  ~SphereRenderer();
  SphereRenderer(const SphereRenderer&) = delete;
  SphereRenderer& operator=(const SphereRenderer&) = delete;

  // Largest width or height render() accepts.
  int max_image_size() const;
  // GL_RENDERER and GL_VERSION of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string gl_renderer() const;
  std::string gl_version() const;

  // On by default: spheres are drawn only where they may show (occlusion_cull.h). Off draws
  // every sphere whole, for tests that compare the two and for measuring what culling saves.
  void set_occlusion_culling(bool on);

  // Throws InputError if width or height is below 1 or beyond max_image_size().
  Image render(const ParticleFrame& frame, const Camera& camera, int width, int height,
               const SceneStyle& style);
  IdImage render_ids(const ParticleFrame& frame, const Camera& camera, int width, int height,
                     const SceneStyle& style);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace perigran::render
