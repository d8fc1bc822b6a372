// Writes a run folder as `perigran run` does (particles.pvd, wall.pvd, frames/*.vtp) from
// synthetic frames, so tests read through the same path users do.
#pragma once
#include "render/frame_reader.h"
#include "sim/io/frame_layout.h"
#include "sim/io/frame_writer.h"
#include "synthetic_scene.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace perigran::render::fixtures {

inline std::string frame_file_name(const char* kind, std::int64_t step) {
  return frame_layout::file_name(kind, step);
}

// Spheres as Eigen columns for the run's own frame writer (sim/io/frame_writer.h).
inline void write_spheres(FrameSeriesWriter& series, const SphereSet& set, const ParticleFrame& f) {
  const auto n = static_cast<Eigen::Index>(set.size());
  Eigen::Matrix3Xd position(3, n), velocity = Eigen::Matrix3Xd::Zero(3, n);
  Eigen::VectorXd diameters(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    position.col(i) << set.centres[i].x, set.centres[i].y, set.centres[i].z;
    if (!set.velocities.empty())
      velocity.col(i) << set.velocities[i].x, set.velocities[i].y, set.velocities[i].z;
    diameters[i] = 2 * set.radii[i];
  }
  series.write(f.step, f.time, f.j_over_jtilde, position, velocity, n ? set.radii[0] : 0.5,
               &diameters);
}

inline void write_fixture_run(const std::filesystem::path& dir,
                              const std::vector<ParticleFrame>& frames, bool with_wall = true) {
  FrameSeriesWriter particles(dir.string(), frame_layout::kParticles),
      walls(dir.string(), frame_layout::kWall);
  for (const ParticleFrame& f : frames) {
    write_spheres(particles, f.transported, f);
    if (with_wall) write_spheres(walls, f.wall, f);
  }
  particles.write_collection();
  if (with_wall) walls.write_collection();
}

// A short tube (L = 12, 40 rings of 24 wall spheres) with a few transported spheres: small
// enough for 320×240 golden images, and the wall phase advances with time like the paper's.
inline ParticleFrame make_small_frame(double time, std::int64_t step, std::uint64_t seed = 3) {
  TubeShape tube;
  tube.length = 12.0;
  tube.wavelength = 6.0;
  tube.phase_time = 0.3 * time;
  ParticleFrame f;
  f.wall = make_wall(tube, 40, 24);
  f.transported = make_transported(tube, 14, 0.8, seed);
  f.time = time;
  f.step = step;
  f.j_over_jtilde = 0.25 + 0.01 * time;
  f.has_j_over_jtilde = true;
  return f;
}

// A unique empty folder under the test binary's working directory.
inline std::filesystem::path fresh_folder(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::current_path() / "render_test_output" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

} // namespace perigran::render::fixtures
