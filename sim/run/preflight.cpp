#include "sim/run/preflight.h"

#include <cmath>
#include <cstdio>

#include "sim/run/simulation.h"

namespace perigran {

Preflight preflight(const Scene& scene) {
  Preflight p;
  p.dt_share_of_bound = scene.run.dt / scene.derived.dt_stable;
  char buffer[240];
  if (!(scene.derived.J_tilde > 0))
    p.warnings.emplace_back(
        "control.strain_rate = 0: the wall does not move and J~ = N c / L = 0, so every "
        "J/J~ (run.h5 /timeseries/J_over_Jtilde, frames) is written as NaN; J itself is kept");
  if (p.dt_share_of_bound > 0.5) {
    std::snprintf(buffer, sizeof buffer,
                  "run.dt = %g is %.0f%% of the stability bound %.4g of the stiffest contact "
                  "(2/omega, a sphere pressed 0.2 d into the wall)",
                  scene.run.dt, 100 * p.dt_share_of_bound, scene.derived.dt_stable);
    p.warnings.emplace_back(buffer);
  }
  // Two spheres on the axis of a straight tube, approaching at ±0.05, with the scene's contact
  // law, integrator and step.
  Scene pair = scene;
  pair.control.w = 2 * scene.tube.a - 0.01;
  pair.control.N = 2;
  pair.density_and_N_in_file = false; // N replaces the scene's density here, whatever its file gave
  pair.effects = EffectsParams{};
  pair.particles.distribution = SizeDistribution::Monodisperse;
  pair.tube.length = 50;
  validate_and_derive(pair);
  ParticleState s(2);
  const double v = 0.05;
  s.position.col(0) << 0, 0, 24.35;
  s.position.col(1) << 0, 0, 25.65;
  s.velocity.col(0) << 0, 0, v;
  s.velocity.col(1) << 0, 0, -v;
  Simulation sim(pair, s);
  sim.run(static_cast<std::int64_t>(std::ceil((3.0 + 4.5) / scene.run.dt)));
  p.restitution = (sim.state().velocity(2, 1) - sim.state().velocity(2, 0)) / (2 * v);
  if (!(p.restitution < 1)) {
    std::snprintf(buffer, sizeof buffer,
                  "%s is super-elastic at dt = %g: a head-on collision comes out with restitution "
                  "%.4f (> 1; the contact law's is %.4f)",
                  to_string(scene.run.integrator), scene.run.dt, p.restitution,
                  scene.derived.restitution);
    p.warnings.emplace_back(buffer);
  }
  return p;
}

} // namespace perigran
