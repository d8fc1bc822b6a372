// Fields along the tube: how many sphere centres lie in each of B equal bins of z over [0, L),
// and their mean velocity along the wave, u = kWaveDirection · v_z (the sign of J: positive where
// spheres move with the wave). Rows of these, one per observation, make the space–time diagram
// (perigran kymograph). Every centre is in exactly one bin, so a row's counts sum to N.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "sim/observe/diagnostics.h"
#include "sim/state/particle_state.h"

namespace perigran {

struct TubeFields {
  double t = 0;
  std::vector<std::int32_t> count;
  std::vector<double> mean_vz; // NaN where a bin is empty
};

// Bin k holds z in [k L / B, (k + 1) L / B). Centres are kept in [0, L) by the step loop; one
// rounded onto L (or a little past it) counts in the last bin, one below 0 in the first.
inline void bin_along_tube(const ParticleState& s, double length, std::int64_t bins,
                           TubeFields& out) {
  out.t = s.time;
  out.count.assign(static_cast<std::size_t>(bins), 0);
  out.mean_vz.assign(static_cast<std::size_t>(bins), 0.0);
  const double per_length = static_cast<double>(bins) / length;
  for (std::int64_t i = 0; i < s.size(); ++i) {
    const double scaled = s.position(2, i) * per_length;
    std::int64_t k = scaled >= 0 ? static_cast<std::int64_t>(scaled) : 0;
    if (k >= bins) k = bins - 1;
    ++out.count[static_cast<std::size_t>(k)];
    out.mean_vz[static_cast<std::size_t>(k)] += kWaveDirection * s.velocity(2, i);
  }
  const std::int32_t* count = out.count.data();
  double* mean = out.mean_vz.data();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // The division runs in every bin (by 1 in an empty one), so that the loop has no branch.
#pragma omp simd
  for (std::int64_t k = 0; k < bins; ++k) {
    const double quotient = mean[k] / std::max(count[k], std::int32_t{1});
    mean[k] = count[k] > 0 ? quotient : nan;
  }
}

} // namespace perigran
