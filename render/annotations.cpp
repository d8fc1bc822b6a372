#include "render/annotations.h"

#include "render/bitmap_font.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace perigran::render {

namespace {
constexpr Rgb8 kInk{20, 20, 20};
constexpr Rgb8 kLabelBox{255, 255, 255};
} // namespace

std::string format_number(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v + 0.0); // + 0.0 turns -0 into 0
  return buffer;
}

std::string frame_label(double time, bool has_j_over_jtilde, double j_over_jtilde) {
  std::string label = "t = " + format_number(time, 6);
  if (has_j_over_jtilde) label += "  J/J~ = " + format_number(j_over_jtilde, 3);
  return label;
}

int label_scale(const Image& image) {
  return std::max(1, (image.height + 399) / 400);
}

void draw_corner_label(Image& image, const std::string& text) {
  const int scale = label_scale(image);
  const int pad = 2 * scale;
  // Too wide for the image: one line per double-space separated part (narrow montage tiles).
  std::vector<std::string> lines{text};
  if (text_width(text, scale) + 2 * pad > image.width) {
    lines.clear();
    std::size_t start = 0, cut;
    while ((cut = text.find("  ", start)) != std::string::npos) {
      lines.push_back(text.substr(start, cut - start));
      start = cut + 2;
    }
    lines.push_back(text.substr(start));
  }
  int box_w = 0;
  for (const std::string& line : lines)
    box_w = std::max(box_w, text_width(line, scale));
  const int line_h = text_height(scale) + 2 * scale;
  fill_rect(image, 0, 0, box_w + 2 * pad, int(lines.size()) * line_h + 2 * pad - 2 * scale,
            kLabelBox);
  for (std::size_t i = 0; i < lines.size(); ++i)
    draw_text(image, pad, pad + int(i) * line_h, lines[i], kInk, scale);
}

Image with_colour_bar_strip(const Image& image, const ValueRange& range, const std::string& title) {
  Image out(image.width + colour_bar_width(image.height), image.height, {255, 255, 255});
  blit(out, image, 0, 0);
  draw_colour_bar(out, range, title);
  return out;
}

int colour_bar_width(int image_height) {
  const int scale = std::max(1, (image_height + 399) / 400);
  return (12 + 8 * kGlyphAdvance + 8) * scale;
}

void draw_colour_bar(Image& image, const ValueRange& range, const std::string& title) {
  const int scale = label_scale(image);
  const int bar_w = 12 * scale;
  const int bar_x = image.width - colour_bar_width(image.height) + 4 * scale;
  const int top = text_height(scale) * 2 + 8 * scale;
  const int bottom = image.height - text_height(scale) - 8 * scale;
  if (bottom - top < 8) return;
  draw_text(image, bar_x, top - text_height(scale) - 4 * scale, title, kInk, scale);
  for (int y = top; y < bottom; ++y) {
    const double t = 1.0 - double(y - top) / double(bottom - top - 1);
    fill_rect(image, bar_x, y, bar_w, 1, to_rgb8(viridis(t)));
  }
  const int text_x = bar_x + bar_w + 3 * scale;
  draw_text(image, text_x, top, format_number(range.high, 3), kInk, scale);
  draw_text(image, text_x, bottom - text_height(scale), format_number(range.low, 3), kInk, scale);
}

} // namespace perigran::render
