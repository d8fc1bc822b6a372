// The size text prints at, measured on a written PNG: the height in pixels of a line of digits
// (DejaVu Sans, pngcairo's "sans": digits and capitals are 0.729 em tall), turned into points for
// the width the image is printed at (85 mm: one journal column; 175 mm: the full page width).
#pragma once
#include <algorithm>

#include "render/image.h"

namespace perigran::testing {

inline constexpr double kColumnMm = 85, kFullWidthMm = 175;
inline constexpr double kDigitEm = 0.729; // DejaVu Sans: digit height / em
inline constexpr double kPointMm = 25.4 / 72;

// The font size (pt) of digits `digit_px` tall in an image `width_px` wide printed `print_mm` wide.
inline double printed_points(double digit_px, int width_px, double print_mm) {
  return digit_px / kDigitEm * (print_mm / width_px) / kPointMm;
}

// A pixel of text: darker than mid-grey (the edge of an anti-aliased glyph counts when half
// covered).
inline bool inked(const render::Image& im, int x, int y) {
  const auto c = im.at(x, y);
  return (c.r + c.g + c.b) < 3 * 128;
}

// The first band of inked rows at or below `from` (and above `to`) within columns [left, right)
// that is at least 5 rows tall (thinner ones are lines: a frame, a tick, their anti-aliased edges):
// its height in rows, 0 if there is none. Under an axis, the band is the row of tick numbers.
inline int ink_band_height(const render::Image& im, int left, int right, int from, int to) {
  left = std::max(left, 0), right = std::min(right, im.width);
  from = std::max(from, 0), to = std::min(to, im.height);
  auto row_inked = [&](int y) {
    for (int x = left; x < right; ++x)
      if (inked(im, x, y)) return true;
    return false;
  };
  for (int y = from; y < to;) {
    while (y < to && !row_inked(y))
      ++y;
    const int top = y;
    while (y < to && row_inked(y))
      ++y;
    if (y - top >= 5) return y - top;
  }
  return 0;
}

} // namespace perigran::testing
