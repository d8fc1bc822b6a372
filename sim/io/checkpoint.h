// Checkpoints: DIR/checkpoint.h5, everything a run needs to continue bit-identically: the resolved
// scene (as TOML), the state arrays (positions, velocities, force, periodic images, sizes, masses,
// rotation), the friction springs, the crossing observer's memory, the jam watch's memory, the lengths of run.h5's datasets
// and the frame series written so far. Written to checkpoint.h5.tmp and renamed, so a crash while
// writing leaves the previous checkpoint intact.
#pragma once
#include <string>
#include <vector>

#include "sim/contact/contact_history.h"
#include "sim/io/run_file.h"
#include "sim/io/vtk_frames.h"
#include "sim/observe/jam_watch.h"
#include "sim/observe/section_crossings.h"
#include "sim/state/particle_state.h"

namespace perigran {

struct Checkpoint {
  std::string scene_toml;
  ParticleState state;
  ContactStats stats;
  std::vector<std::pair<std::int64_t, TangentialSpring>> springs;
  std::int64_t friction_evaluation = 0;
  SectionCrossings::Memory crossings;
  RunFile::Lengths run_file;
  FrameSeries::Entries particle_frames, wall_frames;
  JamWatch::Memory jam_watch; // empty window: the run has no jam watch (run.stop_when = "never")
};

void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);
// Throws std::runtime_error naming the file and what is wrong with it.
Checkpoint read_checkpoint(const std::string& path);

} // namespace perigran
