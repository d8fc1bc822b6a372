// Pieces shared by the subcommands that start runs: loading a scene with --set overrides and
// reporting bad input (exit status 2) the same way everywhere.
#pragma once
#include <string>
#include <vector>

#include "sim/scene/scene.h"

namespace perigran::cli {

// Returns false (after printing "perigran: <message>") if the scene is bad.
bool load_scene_or_report(const std::string& path, const std::vector<std::string>& overrides,
                          Scene& scene);

} // namespace perigran::cli
