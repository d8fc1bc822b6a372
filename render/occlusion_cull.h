// Occlusion culling on the CPU, per tile of the image: each sphere is drawn only over the tiles
// where some pixel of it can show, before the GPU (llvmpipe) shades it. Looking down the tube
// (the end view) puts ~190 rings of wall spheres behind one another at 130 pixels per unit, and
// llvmpipe shades every fragment of every one of them: the impostors write their depth, which
// defeats early depth tests. Most of those rings are not hidden whole: each shows a thin
// crescent where the wall's radius grows or shrinks along the axis, so leaving out whole
// spheres removes only half of the work (88 million fragments a frame at 800 × 800). Drawing
// each sphere as rectangles over the tiles where it may show leaves the crescents and drops the
// rest (1.4 million fragments remain).
//
// The test is conservative, so the image is exactly what drawing every sphere whole gives
// (IdPass.CullingChangesNotOnePixelInAnyView compares the two bit for bit). Spheres are visited
// nearest point first over a grid of tiles (kCellPixels on a side). Per tile and sphere, from the
// distances δ between the projected centre and the tile's nearest and farthest points:
//   - nearest: no pixel of the tile shows the sphere nearer (along the view axis) than
//       orthographic  d_c − sqrt(r² − ρ²), ρ = δ_near in units;
//       perspective   d_c − ℓ sin φ − sqrt(r² − ℓ²), ℓ = D sin(δ_near cos²φ / f), φ bounding the
//                     angle of the tile's rays off the view axis (derivation in the .cpp);
//   - farthest, when the tile lies wholly inside the silhouette: every pixel shows the sphere no
//     farther than d_c − sqrt(r² − ρ_far²), or d_c + ℓ_far sin φ − sqrt(r² − ℓ_far²) cos φ.
// A tile remembers the nearest "farthest" of the spheres that covered it whole; a sphere is left
// out of the tile when that is nearer than its "nearest". Where silhouettes end (the rims, which
// no single sphere covers whole), a tile also remembers which of its 64 pixels are covered, and
// how near at worst: a sphere whose pixels there are all covered nearer is left out too. Blocks
// of 8 × 8 tiles keep their tiles' largest cover, to skip spheres hidden whole at once. Every
// pixel distance has `slack` (0.02 pixels and more for large scenes) against the GPU's single
// precision, every depth a margin of 1e-5 of the depth range.
#pragma once
#include "render/camera.h"
#include "render/sphere_instances.h"

#include <cstdint>
#include <vector>

namespace perigran::render {

inline constexpr int kCellPixels = 8;

// A rectangle of whole pixels, [x0, x1) × [y0, y1), in window coordinates (x right, y up from
// the bottom row, as GL counts them), over which one instance may show.
struct SpherePiece {
  std::uint32_t instance = 0; // index into the instances given
  bool rectangle = true;      // false: draw the whole quad (a sphere reaching behind the eye)
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The pieces of `instances` that may show in a width × height image, grouped by instance in
// the original order. Tiles a sphere may show in are merged into rows, and equal rows of
// successive tile rows into one rectangle.
std::vector<SpherePiece> visible_pieces(const std::vector<SphereInstance>& instances,
                                        const Camera& camera, int width, int height);

// The spheres of `instances` with at least one piece, in their original order.
std::vector<SphereInstance> cull_hidden(const std::vector<SphereInstance>& instances,
                                        const Camera& camera, int width, int height);

} // namespace perigran::render
