#include "render/png_io.h"

#include "render/input_error.h"

#include <png.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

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
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<ErrorState*>(png_get_error_ptr(png));
  if (state) state->message = message;
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

} // namespace

void write_png(const std::filesystem::path& path, const Image& image, int compression_level) {
  if (image.width <= 0 || image.height <= 0)
    throw std::runtime_error("cannot write an empty image to " + path.string());
  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) throw std::runtime_error("cannot open " + path.string() + " for writing");
  ErrorState state;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng could not allocate a writer");
  }
  std::vector<png_bytep> rows(image.height);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("writing " + path.string() + " failed: " + state.message);
  }
  png_init_io(png, file.get());
  png_set_compression_level(png, compression_level);
  // The sub filter suits the flat backgrounds and smooth shading at a fraction of the cost of
  // libpng's adaptive filter choice.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>(image.pixels.data() + std::size_t(y) * image.width * 3);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(file.get()) != 0)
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
    throw InputError("reading " + path.string() + " failed: " + state.message);
  }
  png_init_io(png, file.get());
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
