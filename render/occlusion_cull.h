// Occlusion culling on the CPU: spheres that no pixel of the image can show are left out of the
// draw list before the GPU (llvmpipe) shades them. Looking down the tube (the end view) puts ~190
// rings of wall spheres behind one another, and llvmpipe shades every fragment of every one of
// them (the impostors write their depth, which defeats early depth tests): culling makes the
// end view as cheap as the side view.
//
// The test is conservative, so the image is exactly what drawing every sphere gives. A coarse
// grid of cells (kCellPixels on a side) records, per cell, a depth that some sphere already drawn
// covers the whole cell nearer than: the centre depth of a sphere whose inscribed square holds
// the cell (orthographic: the front surface lies nearer than the centre; perspective: centre
// depth + r, a bound for any point of the sphere). Spheres are visited nearest first, and one is
// left out when every cell its bounding square touches is covered nearer than its nearest point.
#pragma once
#include "render/camera.h"
#include "render/sphere_instances.h"

#include <vector>

namespace perigran::render {

inline constexpr int kCellPixels = 4;

// The spheres of `instances` that may show in a width × height image, in their original order.
std::vector<SphereInstance> cull_hidden(const std::vector<SphereInstance>& instances,
                                        const Camera& camera, int width, int height);

} // namespace perigran::render
