// Scenes for the tests: the paper's scene, and a nearly straight tube (b ≈ 0) whose wall never
// touches spheres kept near the axis, for two-body and conservation checks.
#pragma once
#include <string>
#include <vector>

#include "sim/scene/scene.h"

namespace perigran::testing {

inline std::string paper_scene_path() {
  return std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
}

inline Scene paper_scene(const std::vector<std::string>& overrides = {}) {
  return load_scene_file(paper_scene_path(), overrides);
}

// w = 2a − 0.01: b = 0.005, wall sphere centres at radius 2 ± 0.005, so a sphere whose centre is
// within 0.99 of the axis never touches the wall.
inline Scene straight_tube(std::int64_t N, std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(), {"control.w=2.99", "control.N=" + std::to_string(N)});
  return load_scene_string("", overrides, "straight tube");
}

} // namespace perigran::testing
