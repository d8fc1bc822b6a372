// `perigran bench`: steps/s on one core, outputs off (at the start-up and later, where the
// paper's scene has jammed) and outputs on in layers (time series every step, crossings, VTK frames
// of particles and wall every frame_every steps, in the step loop or on a writer thread), each
// against an outputs-off run from the same state in alternating blocks, and the peak resident
// memory.
#pragma once
#include <cstdint>
#include <cstdio>

#include "sim/scene/scene.h"

namespace perigran {

struct BenchOptions {
  std::int64_t steps = 100000;
  std::int64_t frame_every = 100;
  bool outputs_off_only = false;   // the step loop's rate alone (the cost-with-N table)
  std::int64_t later_from = 60000; // the second outputs-off figure starts here (0: none)
  std::int64_t block = 10000;      // steps per block when outputs on and off alternate
};

// Prints the figures to out; a run the guards stop is said on stderr. Returns 0, or 1 when a
// measured run stopped; throws std::runtime_error on an output it cannot write.
int run_bench(const Scene& scene, const BenchOptions& options, std::FILE* out);

} // namespace perigran
