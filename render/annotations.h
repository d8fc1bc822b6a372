// Bitmap-text labels and the colour bar, drawn on the read-back image.
#pragma once
#include "render/colour.h"
#include "render/image.h"

#include <string>

namespace perigran::render {

// "t = 123.5  J/J~ = 0.432" (J/J̃ left out if the frame has none).
std::string frame_label(double time, bool has_j_over_jtilde, double j_over_jtilde);

// Text scale that keeps labels readable: 1 up to 400 px of image height, then 2, 3, ...
int label_scale(const Image& image);

// Draws text in the top-left corner on a light box so it reads over spheres too; text wider
// than the image is broken into lines at its double spaces.
void draw_corner_label(Image& image, const std::string& text);

// Pixel width the colour bar claims at the right edge of an image of this height.
int colour_bar_width(int image_height);

// A vertical viridis bar at the right edge, high value at the top, with the range ends and a
// title (e.g. "speed") as bitmap text.
void draw_colour_bar(Image& image, const ValueRange& range, const std::string& title);

// The image with a white strip added at the right holding the colour bar (montages, where a
// bar per tile would cover the narrow tiles).
Image with_colour_bar_strip(const Image& image, const ValueRange& range, const std::string& title);

// Formats v with `digits` significant digits, in the shortest of fixed and scientific form.
std::string format_number(double v, int digits = 4);

} // namespace perigran::render
