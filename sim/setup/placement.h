// Initial placement of the mobile spheres, without hand tuning for any N the scene allows:
//  1. random insertion: z with probability ∝ r_free(z)², where r_free(z) = r(0; z) − d is the
//     largest distance of a centre from the axis that clears the wall at t = 0, then a point
//     uniform in the disc of radius r_free(z);
//  2. soft relaxation with the wall frozen at t = 0: steepest descent on the elastic energy,
//     x ← x + α F (α = 0.1, at most 0.05 d per iteration), until the largest overlap is below
//     setup.relax_tolerance or setup.relax_iterations is reached (at ρ̄ near 0.9 overlaps remain:
//     that is denser than hard spheres can pack here, and the soft contacts carry it);
//  3. velocities reset: zero (`rest`, J(0) = 0) or (0, 0, −c), the wave's velocity (`comoving`,
//     J(0) = J̃).
// Everything depends on run.seed only: same seed, same scene → the same bits.
#pragma once
#include <string>

#include "sim/scene/scene.h"
#include "sim/state/particle_state.h"
#include "sim/wall/wall_lattice.h"

namespace perigran {

struct Placement {
  ParticleState state;
  int iterations = 0;     // relaxation iterations done
  double max_overlap = 0; // largest overlap left
  bool converged = false;
};

Placement place_spheres(const Scene& scene);

// Sets every velocity from the initial condition (rest or comoving).
void reset_velocities(const Scene& scene, ParticleState& state);

} // namespace perigran
