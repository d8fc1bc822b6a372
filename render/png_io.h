// PNG reading through libpng, writing through libdeflate. Errors throw std::runtime_error with the
// file name.
#pragma once
#include "render/image.h"

#include <filesystem>

namespace perigran::render {

// Writes 8-bit RGB, compressed by libdeflate at `compression_level` (0 stores, 12 packs
// hardest). Level 1: an 800×800 frame costs ~9 ms on this machine's core, and the file is
// still a fifth of the raw size.
void write_png(const std::filesystem::path& path, const Image& image, int compression_level = 1);

// Reads any PNG libpng understands (grey, palette, alpha, 16-bit) into 8-bit RGB; alpha is
// composited over white.
Image read_png(const std::filesystem::path& path);

} // namespace perigran::render
