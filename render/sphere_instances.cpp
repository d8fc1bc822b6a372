#include "render/sphere_instances.h"

#include "render/ambient_occlusion.h"
#include "sim/wave_direction.h"

namespace perigran::render {

double colour_value(ColourBy colour_by, Vec3 velocity) {
  switch (colour_by) {
  case ColourBy::speed:
    return length(velocity);
  case ColourBy::u:
    return along_wave(velocity.z);
  case ColourBy::none:
    break;
  }
  return 0.0;
}

namespace {

SphereInstance make_instance(Vec3 centre, double radius, Rgb colour, Vec3 occlusion,
                             std::uint32_t code) {
  const Rgb8 c = to_rgb8(colour);
  return {{float(centre.x), float(centre.y), float(centre.z)},
          float(radius),
          {c.r, c.g, c.b, 255},
          {float(occlusion.x), float(occlusion.y), float(occlusion.z)},
          code};
}

} // namespace

std::vector<SphereInstance> build_instances(const ParticleFrame& frame, const Camera& camera,
                                            const SceneStyle& style) {
  ParticleFrame shaded;
  OcclusionVectors occlusion;
  if (style.ambient_occlusion) {
    if (style.draw_wall) {
      occlusion = estimate_occlusion(frame);
    } else {
      shaded.transported = frame.transported;
      occlusion = estimate_occlusion(shaded);
    }
  }
  const SphereSet& moving = frame.transported;
  const SphereSet& wall = frame.wall;
  std::vector<SphereInstance> instances;
  instances.reserve(moving.size() + (style.draw_wall ? wall.size() : 0));
  const bool colour_mapped =
      style.colour_by != ColourBy::none && moving.velocities.size() == moving.size();
  for (std::size_t i = 0; i < moving.size(); ++i) {
    const Rgb colour = colour_mapped ? viridis(style.colour_range.normalise(
                                           colour_value(style.colour_by, moving.velocities[i])))
                                     : style.transported_colour;
    const Vec3 occ = occlusion.transported.empty() ? Vec3{} : occlusion.transported[i];
    instances.push_back(
        make_instance(moving.centres[i], moving.radii[i], colour, occ, SphereCode::transported(i)));
  }
  if (style.draw_wall)
    for (std::size_t j = 0; j < wall.size(); ++j) {
      if (is_cut_away(style.cutaway, camera, wall.centres[j])) continue;
      const Vec3 occ = occlusion.wall.empty() ? Vec3{} : occlusion.wall[j];
      instances.push_back(make_instance(wall.centres[j], wall.radii[j], style.wall_colour, occ,
                                        SphereCode::wall(j)));
    }
  return instances;
}

} // namespace perigran::render
