// Checks before a run, beyond what scene validation rejects: how close the time step is to the
// stability bound of the stiffest contact (Derived::dt_stable, 2/ω of a sphere pressed 0.2 d into
// the wall plus six neighbours), and the restitution the chosen integrator actually gives at the
// chosen step, measured on a two-sphere head-on collision (explicit Euler is super-elastic here).
#pragma once
#include <string>
#include <vector>

#include "sim/scene/scene.h"

namespace perigran {

struct Preflight {
  double restitution = 0;       // measured with the scene's integrator and dt
  double dt_share_of_bound = 0; // dt / dt_stable
  std::vector<std::string> warnings;
};

Preflight preflight(const Scene& scene);

} // namespace perigran
