#include "render/montage.h"

#include "render/bitmap_font.h"

#include <algorithm>
#include <stdexcept>

namespace perigran::render {

RowLayout row_layout(int n, int tile_width, int tile_height, int gap, int caption_height) {
  if (n < 0 || tile_width < 0 || tile_height < 0 || gap < 0 || caption_height < 0)
    throw std::invalid_argument("negative montage dimension");
  RowLayout layout;
  if (n == 0) return layout;
  layout.width = n * tile_width + (n + 1) * gap;
  layout.height = tile_height + caption_height + 2 * gap;
  for (int i = 0; i < n; ++i)
    layout.tiles.push_back(
        {gap + i * (tile_width + gap), gap + caption_height, tile_width, tile_height});
  return layout;
}

Image compose_row(const std::vector<Image>& tiles, int gap, Rgb8 background,
                  const std::vector<std::string>& captions) {
  int tile_w = 0, tile_h = 0;
  for (const Image& t : tiles) {
    tile_w = std::max(tile_w, t.width);
    tile_h = std::max(tile_h, t.height);
  }
  const int scale = std::max(1, (tile_h + 399) / 400);
  const int caption_h = captions.empty() ? 0 : text_height(scale) + 2 * scale;
  const RowLayout layout = row_layout(int(tiles.size()), tile_w, tile_h, gap, caption_h);
  Image out(layout.width, layout.height, background);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const TileRect& r = layout.tiles[i];
    blit(out, tiles[i], r.x + (r.width - tiles[i].width) / 2,
         r.y + (r.height - tiles[i].height) / 2);
    if (i < captions.size()) draw_text(out, r.x, r.y - caption_h, captions[i], {20, 20, 20}, scale);
  }
  return out;
}

} // namespace perigran::render
