#include "render/image_compare.h"

#include "render/montage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace perigran::render {

std::string CompareResult::summary() const {
  if (!same_size) return "sizes differ";
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "rms %.3f, share %.5f", rms, share);
  return buffer;
}

CompareResult compare_images(const Image& a, const Image& b, int pixel_threshold) {
  CompareResult result;
  result.same_size = a.width == b.width && a.height == b.height;
  if (!result.same_size) return result;
  const std::size_t pixels = std::size_t(a.width) * a.height;
  if (pixels == 0) return result;
  double squares = 0.0;
  std::size_t beyond = 0;
  for (std::size_t p = 0; p < pixels; ++p) {
    int largest = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(a.pixels[3 * p + c]) - int(b.pixels[3 * p + c]));
      squares += double(d) * d;
      largest = std::max(largest, d);
    }
    if (largest > pixel_threshold) ++beyond;
  }
  result.rms = std::sqrt(squares / double(3 * pixels));
  result.share = double(beyond) / double(pixels);
  return result;
}

Image difference_image(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("difference of images of different sizes");
  Image diff(a.width, a.height);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const Rgb8 p = a.at(x, y), q = b.at(x, y);
      const int d = std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b)});
      const int fade = 255 - std::min(255, 4 * d);
      diff.set(x, y, {255, std::uint8_t(fade), std::uint8_t(fade)});
    }
  return diff;
}

Image comparison_panel(const Image& a, const Image& b, const std::string& a_caption,
                       const std::string& b_caption) {
  std::vector<Image> tiles{a, b};
  std::vector<std::string> captions{a_caption, b_caption};
  if (a.width == b.width && a.height == b.height) {
    tiles.push_back(difference_image(a, b));
    captions.push_back("diff (x4)");
  }
  return compose_row(tiles, 6, {235, 235, 235}, captions);
}

} // namespace perigran::render
