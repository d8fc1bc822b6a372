#pragma once
#include <string_view>

namespace perigran {
inline constexpr std::string_view kVersion = "0.1.0";
// Bumped whenever the layout of run.h5 or the frame files changes.
inline constexpr int kFormatVersion = 1;
} // namespace perigran
