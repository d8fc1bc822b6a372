// The image metric shared by `perigran compare` and the golden-image tests: the RMS of the
// per-channel differences (0–255 scale) over all pixels, and the share of pixels whose largest
// channel difference exceeds a threshold. RMS catches a global shift (lighting, colour), the
// share catches a local change (a missing sphere) that RMS would average away.
#pragma once
#include "render/image.h"

#include <string>

namespace perigran::render {

struct CompareTolerance {
  double max_rms = 2.0;     // on the 0–255 scale
  double max_share = 0.002; // of pixels beyond pixel_threshold
  int pixel_threshold = 32; // largest channel difference that still counts as equal
};

struct CompareResult {
  bool same_size = false;
  double rms = 0.0;
  double share = 0.0; // of pixels differing by more than the threshold
  bool within(const CompareTolerance& t) const {
    return same_size && rms <= t.max_rms && share <= t.max_share;
  }
  std::string summary() const; // "rms 0.41, share 0.00012" or "sizes differ"
};

CompareResult compare_images(const Image& a, const Image& b, int pixel_threshold);

// White where the images agree, darkening red with the size of the difference (amplified 4×
// so small shifts show). Sizes must agree.
Image difference_image(const Image& a, const Image& b);

// A | B | diff in one row with the captions above each panel.
Image comparison_panel(const Image& a, const Image& b, const std::string& a_caption,
                       const std::string& b_caption);

} // namespace perigran::render
