// An 8-bit RGB raster, top row first (the PNG row order). The 2-D work — labels, colour bar,
// montage, side-by-side and diff images — happens on these after read-back, without GL.
#pragma once
#include "render/colour.h"

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace perigran::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels; // width * height * 3, row-major, top row first

  Image() = default;
  Image(int w, int h, Rgb8 fill = {255, 255, 255}) : width(w), height(h) {
    if (w < 0 || h < 0) throw std::invalid_argument("negative image size");
    pixels.resize(std::size_t(w) * std::size_t(h) * 3);
    for (std::size_t i = 0; i < pixels.size(); i += 3) {
      pixels[i] = fill.r;
      pixels[i + 1] = fill.g;
      pixels[i + 2] = fill.b;
    }
  }

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  Rgb8 at(int x, int y) const {
    const std::size_t o = (std::size_t(y) * width + x) * 3;
    return {pixels[o], pixels[o + 1], pixels[o + 2]};
  }
  void set(int x, int y, Rgb8 c) {
    if (!contains(x, y)) return;
    const std::size_t o = (std::size_t(y) * width + x) * 3;
    pixels[o] = c.r;
    pixels[o + 1] = c.g;
    pixels[o + 2] = c.b;
  }
};

// Copies src into dst with src's top-left corner at (x, y), clipped to dst.
inline void blit(Image& dst, const Image& src, int x, int y) {
  for (int row = 0; row < src.height; ++row)
    for (int column = 0; column < src.width; ++column)
      dst.set(x + column, y + row, src.at(column, row));
}

inline void fill_rect(Image& image, int x, int y, int w, int h, Rgb8 c) {
  for (int row = y; row < y + h; ++row)
    for (int column = x; column < x + w; ++column)
      image.set(column, row, c);
}

} // namespace perigran::render
