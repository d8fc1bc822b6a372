// A program outside perigran that runs a scene through the installed library (perigran::sim):
// loads the scene, steps it, and prints J/J~ as it goes. Usage: consumer SCENE.toml [STEPS]
#include "sim/observe/diagnostics.h"
#include "sim/run/simulation.h"
#include "sim/scene/scene.h"
#include "sim/version.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: consumer SCENE.toml [STEPS]\n");
    return 2;
  }
  try {
    const long steps = argc > 2 ? std::atol(argv[2]) : 2000;
    const perigran::Scene scene = perigran::load_scene_file(argv[1]);
    perigran::Simulation sim(scene);
    std::printf("perigran %s: N = %lld, J~ = %.4g\n", std::string(perigran::kVersion).c_str(),
                static_cast<long long>(scene.derived.N), scene.derived.J_tilde);
    const perigran::GuardTrip trip = sim.run(steps, [&](const perigran::ParticleState& s) {
      std::printf("step %lld  t = %.4g  J/J~ = %.4f\n", static_cast<long long>(s.step), s.time,
                  perigran::flux(scene, s) / scene.derived.J_tilde);
      return true;
    });
    if (trip) {
      std::fprintf(stderr, "stopped by a guard at step %lld: %s\n",
                   static_cast<long long>(trip.step), trip.what.c_str());
      return 3;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
  }
}
