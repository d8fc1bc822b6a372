// Per-sphere directional ambient occlusion, estimated on the CPU from the neighbours.
//
// Screen-space AO costs several texture reads per pixel, which llvmpipe on one core cannot
// afford at 20 frames/s. Instead every sphere gets a vector o = Σ_j Ω_j d̂_j over its
// neighbours j (Ω_j: share of the sky the neighbour covers seen from the centre, faded with the
// surface gap; d̂_j: unit direction to it). The fragment shader darkens the ambient term by
// max(0, n·o), so the side of a sphere pressed against others is darker, at one dot product
// per fragment. Wall–wall pairs are left out: the wall is a dense sheet of overlapping spheres
// whose self-occlusion is uniform over its inner face and would only dim it.
#pragma once
#include "render/particle_frame.h"

#include <vector>

namespace perigran::render {

struct OcclusionVectors {
  std::vector<Vec3> transported;
  std::vector<Vec3> wall;
};

OcclusionVectors estimate_occlusion(const ParticleFrame& frame);

// Ω of a sphere of radius r at centre distance d, as a share of the full sphere of directions,
// faded linearly to zero as the surface gap grows to one radius of the receiving sphere.
double occlusion_share(double receiver_radius, double occluder_radius, double distance);

} // namespace perigran::render
