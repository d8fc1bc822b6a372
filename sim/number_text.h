// Numbers in messages: the shortest text that reads back to the same double ("1074", "0.296",
// "12.5", never "1074.000000"). Every folder may include this file, as it may sim/version.h.
#pragma once
#include <charconv>
#include <string>

namespace perigran {

inline std::string shortest(double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

} // namespace perigran
