// A Scene is a plain, validated description of one run: tube, particles, contact law, run and
// outputs. Loading checks every key; derived coefficients (b, c, N, J̃, lattice counts) are
// computed once, here, from the user's parameters. Units: m = d = k = 1 (time in sqrt(m/k)).
#pragma once
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace perigran {

// Bad input: the message names the key, its value and what was expected.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Integrator { ExplicitEuler, SemiImplicitEuler, VelocityVerlet };
enum class InitialCondition { Rest, Comoving };

const char* to_string(Integrator);
const char* to_string(InitialCondition);

struct TubeParams {
  double a = 1.5;                // mean tube radius (wall surface), paper's a
  double length = 50.0;          // L, periodic along z
  double wavelength = 10.0;      // λ
  double lattice_constant = 0.3; // l
  // Radius whose circumference sets the spheres per layer, N'_w = floor(2π R_lat / l).
  // The default a + d reproduces the paper's N_w = 9984; the appendix formula is R_lat = a + d/2.
  double lattice_radius = 2.5;
};

struct ParticleParams {
  double diameter = 1.0; // d (monodisperse)
  double mass = 1.0;     // m
};

struct ContactParams {
  double k = 1.0;       // spring constant
  double eta = 5.48e-3; // viscosity η of the normal dashpot
};

struct ControlParams {
  double w = 2.0;             // bottleneck width, b = a − w/2
  double strain_rate = 0.183; // ε̇, c = ε̇ λ
  double density = 0.296;     // ρ̄, N = round(6 a² L ρ̄), unless N is given
  std::int64_t N = -1;        // > 0 when given directly
};

struct RunParams {
  std::int64_t steps = 20000;
  double dt = 5.48e-2;
  std::uint64_t seed = 1;
  InitialCondition initial = InitialCondition::Rest;
  Integrator integrator = Integrator::SemiImplicitEuler;
};

struct SetupParams {
  int relax_iterations = 4000;     // at most, steepest descent with the wall frozen
  double relax_tolerance = 1.0e-3; // stop once the largest overlap is below this (in d)
};

struct OutputParams {
  std::int64_t timeseries_every = 10; // steps between time-series rows (0: none)
  std::int64_t frame_every = 0;       // steps between VTK frames (0: no frames)
  bool wall_frames = true;            // write wall.pvd beside particles.pvd
  double flush_seconds = 2.0;         // wall-clock interval between flushes of run.h5
  double section_z = 0.0;             // z' of the section whose crossings are logged
};

// Quantities that follow from the parameters; computed once in derive().
struct Derived {
  double b = 0;          // wall amplitude
  double c = 0;          // wave speed
  std::int64_t N = 0;    // mobile spheres
  double J_tilde = 0;    // N c / L, flux of a plug moving with the wall
  double rho_bar = 0;    // N / (6 a² L)
  double phi = 0;        // b / a
  int per_layer = 0;     // N'_w
  int layers = 0;        // N_l
  std::int64_t N_wall = 0;
  double restitution = 0; // e = exp(−πη/√(2 − η²)) of a mobile pair
  double dt_stable = 0;   // stability bound of the stiffest contact (see derive())
  double period = 0;      // T = λ / c
};

struct Scene {
  TubeParams tube;
  ParticleParams particles;
  ContactParams contact;
  ControlParams control;
  RunParams run;
  SetupParams setup;
  OutputParams output;
  Derived derived;
  std::string source; // where it came from, for the log

  // Every resolved parameter as (key, printable value), in a stable order, for /scene.
  std::vector<std::pair<std::string, std::string>> resolved() const;
};

// Loads a TOML scene, applies "section.key=value" overrides, validates and derives.
Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scene load_scene_string(const std::string& toml_text, const std::vector<std::string>& overrides = {},
                        const std::string& source_name = "<string>");
// Validates the parameters and fills scene.derived; throws SceneError.
void validate_and_derive(Scene& scene);

} // namespace perigran
