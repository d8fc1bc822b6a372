// A fixed 5×7 bitmap font for printable ASCII, drawn on the CPU after read-back. Labels are
// therefore identical on every machine and golden images stay stable (no font rasteriser,
// no hinting, no system fonts).
#pragma once
#include "render/image.h"

#include <string_view>

namespace perigran::render {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = 6; // one column of spacing

// True where glyph c has ink at (column, row); characters outside printable ASCII draw as '?'.
bool glyph_pixel(char c, int column, int row);

// Width and height in pixels of text drawn at the given integer scale.
inline int text_width(std::string_view text, int scale = 1) {
  return text.empty() ? 0 : (int(text.size()) * kGlyphAdvance - 1) * scale;
}
inline int text_height(int scale = 1) {
  return kGlyphHeight * scale;
}

// Draws text with its top-left corner at (x, y), clipped to the image.
void draw_text(Image& image, int x, int y, std::string_view text, Rgb8 colour, int scale = 1);

} // namespace perigran::render
