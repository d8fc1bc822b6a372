// PNG reading and writing through libpng. Errors throw std::runtime_error with the file name.
#pragma once
#include "render/image.h"

#include <filesystem>

namespace perigran::render {

// Writes 8-bit RGB. zlib level 1: a 800×800 frame then costs a few milliseconds instead of
// tens, and the files are still much smaller than raw.
void write_png(const std::filesystem::path& path, const Image& image, int compression_level = 1);

// Reads any PNG libpng understands (grey, palette, alpha, 16-bit) into 8-bit RGB; alpha is
// composited over white.
Image read_png(const std::filesystem::path& path);

} // namespace perigran::render
