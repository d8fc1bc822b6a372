// Writes a run folder as `perigran run` does (particles.pvd, wall.pvd, frames/*.vtp) from
// synthetic frames, so tests read through the same path users do.
#pragma once
#include "render/frame_series.h"
#include "synthetic_scene.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace perigran::render::fixtures {

inline std::string frame_file_name(const char* kind, std::int64_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "frames/%s_%010lld.vtp", kind, static_cast<long long>(step));
  return name;
}

inline void write_fixture_run(const std::filesystem::path& dir, const std::vector<ParticleFrame>& frames,
                              bool with_wall = true) {
  std::filesystem::create_directories(dir / "frames");
  std::vector<CollectionEntry> particles, walls;
  for (const ParticleFrame& f : frames) {
    const std::string p = frame_file_name("particles", f.step), w = frame_file_name("wall", f.step);
    write_sphere_file(dir / p, f.transported, f.time, f.step, f.j_over_jtilde);
    particles.push_back({f.time, p});
    if (with_wall) {
      write_sphere_file(dir / w, f.wall, f.time, f.step, f.j_over_jtilde);
      walls.push_back({f.time, w});
    }
  }
  write_collection(dir / "particles.pvd", particles);
  if (with_wall) write_collection(dir / "wall.pvd", walls);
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
