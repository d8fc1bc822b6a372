// The layout of the VTK frames `perigran run` writes and `perigran render` reads, in one place for
// both sides (sim/io/frame_writer.h writes it, render/frame_reader.h reads it):
//
//   DIR/particles.pvd, DIR/wall.pvd      ParaView collections: one <DataSet timestep file> per
//                                        frame
//   DIR/frames/<series>_<step>.vtp       VTK XML PolyData (sim/io/vtp_spheres.h, or VTK's writer),
//                                        appended raw binary, UInt64 headers, uncompressed
//                                        (readers refuse other layouts)
//   point arrays   id (Int32), radius (Float64, or Float32 for the wall), velocity (3 components)
//   cells          one Verts cell per sphere (Int32 connectivity and offsets); a continuous
//                  wall's surface is Polys (triangles, Int64) with velocity but no id or radius
//   field data     TIME (Float64), step (Int64), J_over_Jtilde (Float64)
#pragma once
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace perigran::frame_layout {

inline constexpr const char* kParticles = "particles"; // series names: <series>.pvd
inline constexpr const char* kWall = "wall";
inline constexpr const char* kFolder = "frames";

inline constexpr const char* kId = "id";
inline constexpr const char* kRadius = "radius";
inline constexpr const char* kVelocity = "velocity";

inline constexpr const char* kTime = "TIME"; // the name ParaView reads as the dataset's time
inline constexpr const char* kStep = "step";
inline constexpr const char* kJOverJTilde = "J_over_Jtilde";

// frames/<series>_<step, 10 digits>.vtp, relative to the run folder.
inline std::string file_name(const std::string& series, std::int64_t step) {
  char name[96];
  std::snprintf(name, sizeof name, "%s/%s_%010lld.vtp", kFolder, series.c_str(),
                static_cast<long long>(step));
  return name;
}

inline std::string collection_name(const std::string& series) {
  return series + ".pvd";
}

// Frames `spacing` apart (time units) show the wave, period T, at a phase that moves by
// spacing / T mod 1 periods a frame: within 3 % of a whole number of periods the wave looks frozen
// in montages and movies. Returns a warning saying so, or "" (also when T is not finite).
inline std::string aliasing_warning(double spacing, double period) {
  if (!(spacing > 0) || !(period > 0) || !std::isfinite(period)) return "";
  const double periods = spacing / period, whole = std::nearbyint(periods);
  if (whole < 1 || std::fabs(periods - whole) >= 0.03) return "";
  char text[320];
  std::snprintf(
      text, sizeof text,
      "frames %.4g time units apart are %.4f wave periods (T = %.4g): each shows the wave "
      "at almost the same phase, so montages and movies look frozen; set "
      "output.frames_per_period (12, say) for frames that follow the wave",
      spacing, periods, period);
  return text;
}

} // namespace perigran::frame_layout
