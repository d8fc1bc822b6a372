// What a run will write, estimated from its scene before it starts, so that a run that would fill
// the disk says so (and is refused) instead of failing hours in. Sizes in bytes, from the file
// layouts (sim/io/run_file.h, frame_layout.h) and the sizes of frames perigran writes: a sphere
// frame about 85 bytes a sphere plus 1 kB, a wall frame about 40 bytes a wall sphere plus 2 kB,
// the crossings twice the net flux's count (a sphere crosses back and forth), a checkpoint 150
// bytes a sphere (one file, rewritten in place).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "sim/scene/scene.h"

namespace perigran {

struct OutputEstimate {
  double timeseries = 0, fields = 0, crossings = 0, frames = 0, checkpoint = 0;
  std::int64_t frame_count = 0; // particle frames (and wall frames, at most one a grid phase)
  double total() const { return timeseries + fields + crossings + frames + checkpoint; }
  // "12.3 GB (time series 1.2 MB, /fields 96 MB, crossings 13 MB, 49,730 frames 11.9 GB,
  // checkpoint 30 kB)"
  std::string describe() const;
};

// For the run's steps from `first_step` (a resumed run writes only the rest) to run.steps.
OutputEstimate estimate_outputs(const Scene& scene, std::int64_t first_step = 0);

// Bytes free for an unprivileged writer on the file system that holds `path` (or its nearest
// existing parent); -1 if it cannot be found.
double free_bytes(const std::filesystem::path& path);

// "1.2 GB", "340 kB": bytes in decimal units, three significant figures.
std::string human_bytes(double bytes);

} // namespace perigran
