// libFuzzer harness for the sweep file reader (analysis/sweep_plan.h, `perigran sweep FILE.toml`):
// any text either loads into a plan or throws SweepError or SceneError (its base scene's errors).
// The sweep's base scene is a valid paper scene beside it (scene = "scene.toml").
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "analysis/sweep_plan.h"
#include "sim/scene/scene.h"

namespace fs = std::filesystem;

namespace {
fs::path work_dir;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  work_dir = fs::temp_directory_path() / ("perigran-fuzz-sweep-" + std::to_string(::getpid()));
  fs::create_directories(work_dir);
  fs::copy_file(PERIGRAN_FUZZ_SCENE, work_dir / "scene.toml", fs::copy_options::overwrite_existing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path sweep = work_dir / "sweep.toml";
  {
    std::ofstream out(sweep, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const perigran::analysis::SweepPlan plan = perigran::analysis::load_sweep_file(sweep.string());
    // What a plan promises: at least one point and a fingerprint that identifies it.
    if (plan.points.empty() || plan.fingerprint.empty() || plan.runs < 1) {
      std::fprintf(stderr,
                   "fuzz_sweep: invariant violated: a plan without points, runs or fingerprint\n");
      std::abort();
    }
  } catch (const perigran::analysis::SweepError&) {
  } catch (const perigran::SceneError&) {
  }
  return 0;
}
