#include "sim/session/output_estimate.h"

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace perigran {

namespace {

constexpr double kSeriesRow = 7 * 8;                 // t, step, J, J/J~, energy, overlap, contacts
constexpr double kCrossing = 8 + 8 + 1;              // t, sphere, direction
constexpr double kSphereFrame = 85, kWallFrame = 40; // bytes a sphere of a .vtp frame
constexpr double kFrameHeader = 1000, kWallHeader = 2000;
constexpr double kCheckpointSphere = 150;

std::string count_text(std::int64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

} // namespace

std::string human_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000 && u < 5)
    bytes /= 1000, ++u;
  char text[32];
  std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
  return text;
}

std::string OutputEstimate::describe() const {
  return human_bytes(total()) + " (time series " + human_bytes(timeseries) + ", /fields " +
         human_bytes(fields) + ", crossings " + human_bytes(crossings) + ", " +
         count_text(frame_count) + " frames " + human_bytes(frames) + ", checkpoint " +
         human_bytes(checkpoint) + ")";
}

OutputEstimate estimate_outputs(const Scene& scene, std::int64_t first_step) {
  const OutputParams& o = scene.output;
  const auto steps = static_cast<double>(std::max<std::int64_t>(0, scene.run.steps - first_step));
  const double dt = scene.run.dt, duration = steps * dt;
  const double N = static_cast<double>(scene.derived.N);
  OutputEstimate e;
  if (o.timeseries_every > 0) e.timeseries = (steps / o.timeseries_every + 1) * kSeriesRow;
  // /wall_power: four 8-byte columns a row, on the time series' schedule.
  if (o.wall_power && o.timeseries_every > 0)
    e.timeseries += (steps / o.timeseries_every + 1) * 4 * 8.0;
  if (o.fields_every > 0) {
    // Whole chunks of up to 512 rows (run_file.cpp's create_table), allocated as they start.
    const double rows = steps / o.fields_every + 1;
    const double chunk =
        std::max(1.0, std::min(512.0, std::floor(131072.0 / static_cast<double>(o.field_bins))));
    e.fields = std::ceil(rows / chunk) * chunk * (8 + static_cast<double>(o.field_bins) * (4 + 8));
  }
  e.crossings = 2 * std::fabs(scene.derived.J_tilde) * duration * kCrossing;
  double frames = 0;
  if (o.frame_every > 0) frames = steps / o.frame_every;
  if (o.frames_per_period > 0 && scene.derived.period > 0) {
    const double t0 = static_cast<double>(first_step) * dt;
    const double from = std::max(t0, o.frames_from), to = t0 + duration;
    if (to > from) frames = (to - from) / scene.derived.period * o.frames_per_period;
  }
  e.frame_count = static_cast<std::int64_t>(std::ceil(frames));
  e.frames = frames * (N * kSphereFrame + kFrameHeader);
  if (o.wall_frames && frames > 0) {
    // At most one wall file a grid phase when wall frames are reused (frame_layout.h).
    const double phases =
        scene.derived.c > 0 ? std::ceil(scene.tube.wavelength / (scene.derived.c * dt)) : frames;
    // n frames a period fall on n phases of the wave; frames every S steps on at most M.
    const double distinct = o.frames_per_period > 0
                                ? std::min(phases, static_cast<double>(o.frames_per_period))
                                : phases;
    const double wall_files = o.reuse_wall_frames ? std::min(frames, distinct) : frames;
    e.frames += wall_files * (static_cast<double>(scene.derived.N_wall) * kWallFrame + kWallHeader);
  }
  e.checkpoint = N * kCheckpointSphere + 4096 + 16.0 * frames; // the frames' list grows with them
  return e;
}

double free_bytes(const std::filesystem::path& path) {
  std::filesystem::path probe = path;
  std::error_code ec;
  while (!probe.empty() && !std::filesystem::exists(probe, ec))
    probe = probe.parent_path();
  if (probe.empty()) probe = ".";
  struct statvfs fs {};
  if (statvfs(probe.c_str(), &fs) != 0) return -1;
  return static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
}

} // namespace perigran
