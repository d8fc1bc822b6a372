// Parsing of the render command's compound option values ("800x600", "1,0,-2", "0,0.5").
// GL-free and throwing InputError, so bad values become exit status 2 with a clear message.
#pragma once
#include "render/input_error.h"
#include "render/vec_math.h"

#include <charconv>
#include <string>
#include <utility>
#include <vector>

namespace perigran::render {

inline std::vector<double> parse_number_list(const std::string& text, char separator,
                                             const std::string& option) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    const std::string part =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (part.empty() || used != part.size())
      throw InputError(option + " \"" + text + "\": \"" + part + "\" is not a number");
    values.push_back(v);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return values;
}

// "WxH" with positive integer sides. Zero or negative sides are rejected here; the upper
// limit depends on the GL implementation and is checked by the renderer.
inline std::pair<int, int> parse_image_size(const std::string& text) {
  const std::size_t x = text.find_first_of("xX");
  auto side = [&](const std::string& part) {
    int v = 0;
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (part.empty() || error != std::errc() || end != part.data() + part.size())
      throw InputError("--size \"" + text + "\" is not WIDTHxHEIGHT in pixels");
    if (v < 1)
      throw InputError("--size \"" + text + "\": width and height must be at least 1 pixel");
    return v;
  };
  if (x == std::string::npos)
    throw InputError("--size \"" + text + "\" is not WIDTHxHEIGHT in pixels");
  return {side(text.substr(0, x)), side(text.substr(x + 1))};
}

inline Vec3 parse_vector(const std::string& text, const std::string& option) {
  const std::vector<double> v = parse_number_list(text, ',', option);
  if (v.size() != 3)
    throw InputError(option + " \"" + text + "\" needs three comma-separated numbers x,y,z");
  return {v[0], v[1], v[2]};
}

} // namespace perigran::render
