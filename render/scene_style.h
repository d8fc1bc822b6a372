// How a frame is drawn: palette, colouring, cutaway and shading switches.
#pragma once
#include "render/colour.h"
#include "render/cutaway.h"

namespace perigran::render {

struct SceneStyle {
  Rgb transported_colour = kTransportedRed;
  Rgb wall_colour = kWallGreen;
  Rgb background = kBackgroundWhite;
  ColourBy colour_by = ColourBy::none;
  ValueRange colour_range{0.0, 1.0};
  Cutaway cutaway{};
  bool draw_wall = true;
  bool ambient_occlusion = true;
};

} // namespace perigran::render
