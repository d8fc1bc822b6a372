// perigran's readers of each HDF5 file kind, as the commands call them (info, collect, analyze,
// run --resume), for the HDF5 fuzzer and its corpus replay. The contract: a damaged file gives a
// std::runtime_error (SweepError, SceneError and the readers' own errors derive from it) whose
// message names what is wrong; anything else (another exception, a crash, a sanitizer report, an
// allocation beyond what the file could hold) is a bug.
#pragma once
#include <filesystem>
#include <string>

#include "analysis/ensemble.h"
#include "analysis/flux_statistics.h"
#include "analysis/report.h"
#include "analysis/sweep_store.h"
#include "h5_mutations.h"
#include "sim/io/run_file.h"
#include "sim/scene/scene.h"
#include "sim/session/run_session.h"

namespace perigran::fuzz {

// The edited file is dir/<template name>; a checkpoint gets the template run.h5 beside it.
inline void read_with_perigran(H5Kind kind, const std::filesystem::path& templates,
                               const std::filesystem::path& dir) {
  switch (kind) {
  case H5Kind::Run: {
    const std::string path = (dir / "run.h5").string();
    (void)read_run_file(path);              // info
    (void)read_run_fields(path, 0.5, 8.0);  // kymograph (a window of rows)
    (void)analysis::summarize_runs({path}); // collect, ensemble
    break;
  }
  case H5Kind::Ensemble:
    (void)analysis::read_ensemble_file((dir / "ensemble.h5").string()); // info, analyze
    break;
  case H5Kind::Sweep: {
    const analysis::SweepResults results =
        analysis::read_sweep_file((dir / "sweep.h5").string()); // analyze
    (void)analysis::analyze_results(results);
    break;
  }
  case H5Kind::Checkpoint: { // run --resume
    std::filesystem::copy_file(templates / "run.h5", dir / "run.h5",
                               std::filesystem::copy_options::overwrite_existing);
    const Checkpoint checkpoint = read_checkpoint((dir / "checkpoint.h5").string());
    const Scene scene = load_scene_string(checkpoint.scene_toml, {}, "checkpoint.h5");
    auto session = RunSession::resume(scene, dir);
    session->close();
    break;
  }
  }
}

} // namespace perigran::fuzz
