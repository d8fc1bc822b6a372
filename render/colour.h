// Colours: the paper's palette and the viridis colour map used by --color-by. GL-free.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

namespace perigran::render {

struct Rgb {
  float r = 0, g = 0, b = 0;
};

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb8&) const = default;
};

inline std::uint8_t to_byte(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}
inline Rgb8 to_rgb8(Rgb c) {
  return {to_byte(c.r), to_byte(c.g), to_byte(c.b)};
}

// Fig. 1 of the paper: transported spheres dark red, wall spheres light green.
inline constexpr Rgb kTransportedRed{0.62f, 0.07f, 0.07f};
inline constexpr Rgb kWallGreen{0.62f, 0.88f, 0.55f};
inline constexpr Rgb kBackgroundWhite{1.0f, 1.0f, 1.0f};

// Viridis (matplotlib's default map) as a degree-6 polynomial fit; within 0.01 of the table
// over [0, 1], which is well below what a PNG byte resolves in the colour bar.
inline Rgb viridis(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double c[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                          {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                          {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                          {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                          {6.228269936347081, 14.17993336680509, 56.69055260068105},
                          {4.776384997670288, -13.74514537774601, -65.35303263337234},
                          {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
  double out[3];
  for (int k = 0; k < 3; ++k) {
    double v = c[6][k];
    for (int i = 5; i >= 0; --i)
      v = c[i][k] + t * v;
    out[k] = std::clamp(v, 0.0, 1.0);
  }
  return {float(out[0]), float(out[1]), float(out[2])};
}

// Which per-particle quantity colours the transported spheres: |v|, or u = −v_z, the velocity
// along the wave, with the sign J, the kymograph and ParaView's view.py use (sim/wave_direction.h).
enum class ColourBy { none, speed, u };

inline std::optional<ColourBy> parse_colour_by(std::string_view name) {
  if (name == "none") return ColourBy::none;
  if (name == "speed") return ColourBy::speed;
  if (name == "u") return ColourBy::u;
  return std::nullopt;
}

struct ValueRange {
  double low = 0, high = 1;
  // Position of v in the range as a colour-map coordinate; a degenerate range maps to 0.5.
  double normalise(double v) const {
    return high > low ? std::clamp((v - low) / (high - low), 0.0, 1.0) : 0.5;
  }
};

} // namespace perigran::render
