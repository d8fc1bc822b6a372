// libFuzzer harness for the frame reader the renderer uses (render/frame_reader.h). The contract:
// a bad file is reported as render::InputError; a file that reads is consistent. Anything else
// (another exception, a crash, a sanitizer report) is a bug.
//
// Each input is written once as a .vtp and read with read_sphere_file, and once as a run
// folder's particles.pvd and read with list_run_frames and, for the frames that point into the
// folder (the input itself, frame.vtp), read_frame.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <vtkObject.h>

#include "render/frame_reader.h"
#include "render/input_error.h"

namespace fs = std::filesystem;
using perigran::render::InputError;

namespace {

fs::path work_dir;

[[noreturn]] void violated(const char* what) {
  std::fprintf(stderr, "fuzz_frame: invariant violated: %s\n", what);
  std::abort();
}

void write_file(const fs::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

void check_spheres(const perigran::render::SphereSet& set) {
  if (set.radii.size() != set.size() || set.ids.size() != set.size())
    violated("one radius and id per centre");
  if (!set.velocities.empty() && set.velocities.size() != set.size())
    violated("one velocity per centre or none");
  for (std::size_t i = 0; i < set.size(); ++i)
    if (!std::isfinite(set.radii[i]) || set.radii[i] < 0) violated("finite radii >= 0");
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  vtkObject::GlobalWarningDisplayOff(); // VTK's own messages would flood the fuzzer's output
  work_dir = fs::temp_directory_path() / ("perigran-fuzz-frame-" + std::to_string(::getpid()));
  fs::create_directories(work_dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path vtp = work_dir / "frame.vtp";
  write_file(vtp, data, size);
  try {
    perigran::render::ParticleFrame labels;
    check_spheres(perigran::render::read_sphere_file(vtp, &labels));
  } catch (const InputError&) {
  }

  const fs::path pvd = work_dir / "particles.pvd";
  write_file(pvd, data, size);
  try {
    for (const auto& frame : perigran::render::list_run_frames(work_dir)) {
      // Only files inside the work folder: an input may name any path (/dev/zero, /proc/...).
      const fs::path file = frame.particles.lexically_normal();
      if (file != vtp.lexically_normal() && file != pvd.lexically_normal()) continue;
      const auto read = perigran::render::read_frame(frame);
      check_spheres(read.transported);
    }
  } catch (const InputError&) {
  }
  fs::remove(pvd);
  return 0;
}
