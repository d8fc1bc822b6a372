#include "render/png_io.h"

#include "render/input_error.h"

#include <libdeflate.h>
#include <png.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace perigran::render {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors through longjmp by default; routing them into a C++ exception from the
// error callback is unsafe across libpng frames, so record the message and longjmp as designed.
struct ErrorState {
  std::string message;
  std::FILE* file = nullptr;
  bool truncated = false; // the file ended before the image did
};

// libpng's own reader says "Read Error" at the end of a truncated file; this one says why.
void read_from_file(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<ErrorState*>(png_get_io_ptr(png));
  if (std::fread(data, 1, length, state->file) != length) {
    state->truncated = std::feof(state->file) != 0;
    png_error(png, state->truncated ? "the file ends early" : "an I/O error");
  }
}

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<ErrorState*>(png_get_error_ptr(png));
  if (state) state->message = message;
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

void put32(std::uint8_t* at, std::uint32_t v) {
  at[0] = std::uint8_t(v >> 24), at[1] = std::uint8_t(v >> 16), at[2] = std::uint8_t(v >> 8),
  at[3] = std::uint8_t(v);
}

// One PNG chunk: length, type, data, and the CRC-32 of type and data, all big-endian.
bool write_chunk(std::FILE* file, const char* type, const std::uint8_t* data, std::size_t size) {
  std::uint8_t head[8], tail[4];
  put32(head, std::uint32_t(size));
  std::copy_n(type, 4, head + 4);
  std::uint32_t crc = libdeflate_crc32(0, head + 4, 4);
  if (size) crc = libdeflate_crc32(crc, data, size);
  put32(tail, crc);
  return std::fwrite(head, 1, 8, file) == 8 &&
         (!size || std::fwrite(data, 1, size, file) == size) && std::fwrite(tail, 1, 4, file) == 4;
}

struct CompressorCache {
  libdeflate_compressor* by_level[13] = {};
  ~CompressorCache() {
    for (libdeflate_compressor* c : by_level)
      if (c) libdeflate_free_compressor(c);
  }
};

} // namespace

// Written by hand around libdeflate rather than through libpng and zlib: libdeflate compresses a
// frame in about half zlib's time (zlib's Huffman stage alone takes longer than libdeflate's
// whole stream; docs/rendering.md has the timings), and the file is a tenth smaller at the same
// level. A PNG is the 8-byte signature and three chunks (IHDR, one IDAT holding the zlib stream
// of the filtered rows, IEND), each length + type + data + CRC-32.
void write_png(const std::filesystem::path& path, const Image& image, int compression_level) {
  if (image.width <= 0 || image.height <= 0)
    throw std::runtime_error("cannot write an empty image to " + path.string());
  const std::size_t row_bytes = std::size_t(image.width) * 3, stride = row_bytes + 1;
  if (stride * std::size_t(image.height) > 0x7fffffffu)
    throw std::runtime_error("an image of " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " is too large for one PNG chunk");
  // The sub filter (type 1: each byte minus the one three to its left) suits the flat
  // backgrounds and smooth shading at a fraction of the cost of an adaptive filter choice.
  // Buffers of the last frame are kept per thread: fresh megabytes would be zeroed and
  // faulted in page by page, which cost more than the compression.
  thread_local std::vector<std::uint8_t> filtered, idat;
  filtered.resize(stride * image.height);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* src = image.pixels.data() + std::size_t(y) * row_bytes;
    std::uint8_t* dst = filtered.data() + std::size_t(y) * stride;
    dst[0] = 1;
    std::copy_n(src, 3, dst + 1);
    for (std::size_t x = 3; x < row_bytes; ++x)
      dst[1 + x] = std::uint8_t(src[x] - src[x - 3]);
  }
  // A compressor holds its hash tables (megabytes, zeroed on allocation): one per thread and
  // level, kept, costs nothing per frame.
  const int level = std::clamp(compression_level, 0, 12);
  thread_local CompressorCache cache;
  libdeflate_compressor*& compressor = cache.by_level[level];
  if (!compressor) compressor = libdeflate_alloc_compressor(level);
  if (!compressor) throw std::runtime_error("libdeflate could not allocate a compressor");
  const std::size_t bound = libdeflate_zlib_compress_bound(compressor, filtered.size());
  if (idat.size() < bound) idat.resize(bound);
  const std::size_t packed = libdeflate_zlib_compress(compressor, filtered.data(), filtered.size(),
                                                      idat.data(), idat.size());
  if (packed == 0) throw std::runtime_error("libdeflate could not compress " + path.string());

  std::uint8_t ihdr[13] = {};
  put32(ihdr, std::uint32_t(image.width));
  put32(ihdr + 4, std::uint32_t(image.height));
  ihdr[8] = 8; // bit depth; then colour type 2 (RGB), deflate, filter method 0, no interlace
  ihdr[9] = 2;

  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) throw std::runtime_error("cannot open " + path.string() + " for writing");
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  bool ok = std::fwrite(kSignature, 1, 8, file.get()) == 8;
  ok = ok && write_chunk(file.get(), "IHDR", ihdr, sizeof ihdr);
  ok = ok && write_chunk(file.get(), "IDAT", idat.data(), packed);
  ok = ok && write_chunk(file.get(), "IEND", nullptr, 0);
  if (!ok || std::fflush(file.get()) != 0)
    throw std::runtime_error("writing " + path.string() + " failed");
}

Image read_png(const std::filesystem::path& path) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw InputError("cannot open " + path.string());
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0)
    throw InputError(path.string() + " is not a PNG file");
  ErrorState state;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError("libpng could not allocate a reader");
  }
  Image image;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    if (state.truncated) {
      std::error_code ec;
      throw InputError(path.string() + ": the PNG is truncated (the file ends after " +
                       std::to_string(std::filesystem::file_size(path, ec)) +
                       " bytes, before the image does)");
    }
    throw InputError("reading " + path.string() + " failed: " + state.message);
  }
  state.file = file.get();
  png_set_read_fn(png, &state, read_from_file);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  // The header's size is checked against the file's before any pixel is allocated: deflate packs
  // at most 1032 bytes into one, so a file of S bytes cannot hold more than about 1032 S bytes of
  // pixels (a crafted IHDR claims 2^31 × 2^31 in a 100-byte file).
  {
    std::error_code ec;
    const auto file_size = static_cast<double>(std::filesystem::file_size(path, ec));
    const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    if (ec || double(w) * double(h) * 4 > 1100.0 * file_size + 65536) {
      png_destroy_read_struct(&png, &info, nullptr);
      throw InputError(path.string() + ": its header claims " + std::to_string(w) + " x " +
                       std::to_string(h) + " pixels, more than a file of " +
                       std::to_string(static_cast<long long>(file_size)) + " bytes can hold");
    }
  }
  const png_byte colour_type = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour_type == PNG_COLOR_TYPE_GRAY || colour_type == PNG_COLOR_TYPE_GRAY_ALPHA) {
    png_set_expand_gray_1_2_4_to_8(png);
    png_set_gray_to_rgb(png);
  }
  png_color_16 white{0, 255, 255, 255, 255};
  png_set_background(png, &white, PNG_BACKGROUND_GAMMA_SCREEN, 0, 1.0);
  png_set_strip_alpha(png);
  png_read_update_info(png, info);
  const int width = int(png_get_image_width(png, info)),
            height = int(png_get_image_height(png, info));
  if (png_get_rowbytes(png, info) != std::size_t(width) * 3) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path.string() + ": unsupported PNG layout");
  }
  image = Image(width, height);
  rows.resize(height);
  for (int y = 0; y < height; ++y)
    rows[y] = image.pixels.data() + std::size_t(y) * width * 3;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

} // namespace perigran::render
