// Tiles in one row, in time order, like Fig. 1(b) of the paper; also the side-by-side image of
// two runs and the A | B | diff image of `perigran compare`. GL-free.
#pragma once
#include "render/image.h"

#include <string>
#include <vector>

namespace perigran::render {

struct TileRect {
  int x, y, width, height;
};

struct RowLayout {
  int width = 0, height = 0;
  std::vector<TileRect> tiles;
};

// n tiles of tile_width × tile_height in a row, `gap` pixels between and around them, and
// `caption_height` pixels above each tile for its caption.
RowLayout row_layout(int n, int tile_width, int tile_height, int gap, int caption_height = 0);

// Places the images left to right (each centred in its slot if sizes differ), with optional
// captions above them.
Image compose_row(const std::vector<Image>& tiles, int gap, Rgb8 background,
                  const std::vector<std::string>& captions = {});

} // namespace perigran::render
