// PNG reading through libpng, writing through libdeflate. Errors throw std::runtime_error with the
// file name.
#pragma once
#include "render/image.h"

#include <filesystem>

namespace perigran::render {

// Writes 8-bit RGB, compressed by libdeflate at `compression_level` (0 stores, 12 packs
// hardest). Level 1, the default, is libdeflate's fastest that still compresses: a rendered frame
// comes out at about a fifth of its raw size (timings in docs/rendering.md).
void write_png(const std::filesystem::path& path, const Image& image, int compression_level = 1);

// Reads any PNG libpng understands (grey, palette, alpha, 16-bit) into 8-bit RGB; alpha is
// composited over white.
Image read_png(const std::filesystem::path& path);

} // namespace perigran::render
