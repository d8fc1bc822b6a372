// Occlusion culling on the CPU, per tile of the image: each sphere is drawn only over the tiles
// where some pixel of it can show, before the GPU (llvmpipe) shades it. Looking down the tube
// (the end view) puts ~190 rings of wall spheres behind one another at 130 pixels per unit, and
// llvmpipe shades every fragment of every one of them: the impostors write their depth, which
// defeats early depth tests. Most of those rings are not hidden whole: each shows a thin
// crescent where the wall's radius grows or shrinks along the axis, so leaving out whole
// spheres removes only half of the work (88 million fragments a frame at 800 × 800). Clipping
// each sphere's quad to the tiles where it may show leaves the crescents and drops the rest.
//
// The test is conservative, so the image is exactly what drawing every sphere whole gives
// (SphereRenderer's tests compare the two bit for bit). A grid of tiles (kCellPixels on a side)
// records, per tile, a distance along the view axis that some sphere already visited covers
// every pixel of the tile nearer than. A sphere covers the tiles that lie wholly inside its
// silhouette shrunk by 1.5 pixels, at the distance of its farthest visible point there:
//   orthographic:  d_c − sqrt(r² − ρ²), ρ the tile corner farthest from the centre (in units);
//   perspective:   d_c + r sin θ, θ the angle between the view axis and the eye→centre line
//                  (every visible point p has (p − c)·u ≤ −r²/D along u = (c − e)/D, so its
//                  depth is at most d_c + r sin θ).
// Spheres are visited nearest point first; a tile of a sphere's bounding square is left out
// when it is covered nearer than the sphere's nearest point d_c − r.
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
  bool clipped = true;        // false: draw the whole quad (a sphere reaching behind the eye)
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
