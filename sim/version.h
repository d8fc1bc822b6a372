// perigran's version: the one place it is written. CMakeLists.txt reads PERIGRAN_VERSION_* from
// here for project(VERSION), perigranConfigVersion.cmake and `perigran --version`.
#pragma once
#include <string_view>

#define PERIGRAN_VERSION_MAJOR 0
#define PERIGRAN_VERSION_MINOR 1
#define PERIGRAN_VERSION_PATCH 0

namespace perigran {
inline constexpr std::string_view kVersion = "0.1.0";
// Bumped whenever the layout of run.h5 or the frame files changes.
inline constexpr int kFormatVersion = 1;
} // namespace perigran
