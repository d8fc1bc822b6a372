// Numbers in messages: the shortest text that reads back to the same double ("1074", "0.296",
// "12.5", never "1074.000000"), and durations on a clock ("0:03:20"). Every folder may include
// this file, as it may sim/version.h.
#pragma once
#include <charconv>
#include <cstdio>
#include <string>

namespace perigran {

inline std::string shortest(double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

// A number to `digits` significant digits ("%.4g"): for values a fit or a sum of steps makes
// (5.265 periods, t = 32825.2), where the shortest round-trip text would show the noise.
inline std::string significant(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

// A duration as H:MM:SS, rounded to the second; "?" when unknown (negative, NaN or > 3 years).
inline std::string clock_text(double seconds) {
  if (!(seconds >= 0) || seconds > 1e8) return "?";
  char text[32];
  const auto s = static_cast<long long>(seconds + 0.5);
  std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  return text;
}

} // namespace perigran
