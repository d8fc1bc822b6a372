// libFuzzer harness for the PNG reader `perigran compare` uses (render/png_io.h): any bytes either
// read into a consistent image or give render::InputError. Anything else is a bug.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "render/input_error.h"
#include "render/png_io.h"

namespace fs = std::filesystem;

namespace {
fs::path work_dir;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  work_dir = fs::temp_directory_path() / ("perigran-fuzz-png-" + std::to_string(::getpid()));
  fs::create_directories(work_dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path png = work_dir / "image.png";
  {
    std::ofstream out(png, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const perigran::render::Image image = perigran::render::read_png(png);
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() !=
            3u * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
      std::fprintf(stderr, "fuzz_png: invariant violated: the pixels do not match the size\n");
      std::abort();
    }
  } catch (const perigran::render::InputError&) {
  }
  return 0;
}
