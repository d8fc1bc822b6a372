// A Scene is a plain, validated description of one run: tube, particles, contact law, run and
// outputs. Loading checks every key; derived coefficients (b, c, N, J̃, lattice counts) are
// computed once, here, from the user's parameters. Units: m = d = k = 1 (time in sqrt(m/k)).
#pragma once
#include <cmath>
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

// Each enum of a scene key with its names in the file, in the enum's order (to_string and the
// key's parser both read them: a name is written once).
enum class Integrator { ExplicitEuler, SemiImplicitEuler, VelocityVerlet };
inline constexpr const char* kIntegratorNames[] = {"explicit_euler", "semi_implicit_euler",
                                                   "velocity_verlet"};
enum class InitialCondition { Rest, Comoving };
inline constexpr const char* kInitialConditionNames[] = {"rest", "comoving"};
enum class SizeDistribution { Monodisperse, Uniform };
inline constexpr const char* kSizeDistributionNames[] = {"monodisperse", "uniform"};
// The wall models, in the order of the alternatives of sim/wall/wall_model.h's Wall, and their
// names in effects.wall (a new model adds one entry to each).
enum class WallModel { Lattice, Smooth };
inline constexpr const char* kWallModelNames[] = {"lattice", "smooth"};
inline constexpr const char* kWallModelHint =
    "\"lattice\" (the paper's wall of spheres) or \"smooth\"";

// The normal contact laws, in the order of sim/contact/contact_laws.h's NormalLaw, and their names
// in contact.law: the paper's linear spring and dashpot, or Hertz's (sim/contact/hertz.h).
enum class ContactLawKind { Linear, Hertz };
inline constexpr const char* kContactLawNames[] = {"linear", "hertz"};
inline constexpr const char* kContactLawHint =
    "\"linear\" (the paper's spring and dashpot) or \"hertz\" (k xi^{3/2} - eta xi^{1/2} v_n)";

const char* to_string(Integrator);
const char* to_string(InitialCondition);
const char* to_string(WallModel);
const char* to_string(ContactLawKind);
const char* to_string(SizeDistribution);

struct TubeParams {
  double a = 1.5;                // mean tube radius (wall surface), paper's a
  double length = 50.0;          // L, periodic along z
  double wavelength = 10.0;      // λ
  double lattice_constant = 0.3; // l
  // Radius whose circumference sets the spheres per layer, N'_w = floor(2π R_lat / l).
  // The default a + d reproduces the paper's N_w = 9984; the appendix formula is R_lat = a + d/2.
  double lattice_radius = 2.5;
  // Diameter of the wall spheres; their centres move on r(t; z) = a + d_w/2 + b sin(...), so the
  // wall surface stays at a while the wall–sphere contact distance is (d_i + d_w)/2. The paper
  // has d_w = d = 1; other values are a variant for docs/sensitivity.md (lattice wall only).
  double wall_diameter = 1.0;
};

struct ParticleParams {
  double diameter = 1.0; // d, the unit of length (the wall spheres' diameter)
  double mass = 1.0;     // m, the mass of a sphere of diameter d
  // Polydisperse spheres: diameters uniform in [diameter_min, diameter_max], mass m (d_i/d)³.
  SizeDistribution distribution = SizeDistribution::Monodisperse;
  double diameter_min = 0.8;
  double diameter_max = 1.2;
};

// The effects a scene declares; the Simulation composes only these (no per-pair test of an
// effect that is off).
struct EffectsParams {
  WallModel wall = WallModel::Lattice; // the paper's sphere lattice, or a smooth sinusoid
  double gravity[3] = {0, 0, 0};       // body acceleration (units d / (m/k)); zero: off
  bool friction = false; // tangential Cundall–Strack spring + Coulomb limit, rotation
  bool has_gravity() const { return gravity[0] != 0 || gravity[1] != 0 || gravity[2] != 0; }
};

// Guards that stop a run with a reason instead of producing garbage.
struct GuardParams {
  double max_overlap =
      0.999; // stop when an overlap ξ exceeds this share of σ_ij (centres nearly coincide)
  bool stop_on_escape = true;           // stop when a sphere's centre is beyond the wall
  std::int64_t escape_check_every = 10; // steps between escape checks (NaN/overlap: every step)
};

// What the wall–sphere dashpot damps: the velocity relative to the moving wall sphere (the
// paper's v_ij), or the sphere's own velocity (a variant for the sensitivity study).
enum class WallDamping { Relative, Sphere };
inline constexpr const char* kWallDampingNames[] = {"relative", "sphere"};
const char* to_string(WallDamping);

struct ContactParams {
  ContactLawKind law = ContactLawKind::Linear;
  double k = 1.0;       // spring constant
  double eta = 5.48e-3; // viscosity η of the normal dashpot
  WallDamping wall_damping = WallDamping::Relative;
  // Tangential friction (only with effects.friction): Cundall–Strack spring k_t, dashpot eta_t,
  // Coulomb limit |F_t| ≤ mu |F_n|.
  double mu = 0.5;
  double k_t = 2.0 / 7.0;
  double eta_t = 0.0;
};

struct ControlParams {
  double w = 2.0;             // bottleneck width, b = a − w/2
  double strain_rate = 0.183; // ε̇, c = ε̇ λ
  double density = 0.296;     // ρ̄, N = round(6 a² L ρ̄), unless N is given
  std::int64_t N = -1;        // > 0 when given directly
};

// When a run may end before run.steps: "never", or "jammed" once J/J̃, smoothed over one wave
// period, has stayed at or above run.jammed_level for run.stop_hold_periods periods.
enum class StopWhen { Never, Jammed };
inline constexpr const char* kStopWhenNames[] = {"never", "jammed"};
const char* to_string(StopWhen);

struct RunParams {
  std::int64_t steps = 20000;
  double dt = 5.48e-2;
  std::uint64_t seed = 1;
  InitialCondition initial = InitialCondition::Rest;
  Integrator integrator = Integrator::SemiImplicitEuler;
  StopWhen stop_when = StopWhen::Never;
  double stop_hold_periods = 20; // periods at the jammed level before a "jammed" stop
  double jammed_level = 0.8;     // J/J̃ at or above it is jammed flow (stop and analysis)
};

struct SetupParams {
  int relax_iterations = 4000;     // at most, steepest descent with the wall frozen
  double relax_tolerance = 1.0e-3; // stop once the largest overlap is below this (in d)
};

struct OutputParams {
  std::int64_t timeseries_every = 10; // steps between time-series rows (0: none)
  std::int64_t frame_every = 0;       // steps between VTK frames (0: no frames)
  // Frames in time instead: n frames per wave period T, at t = k T / n rounded to steps (0: off;
  // set at most one of frame_every and frames_per_period).
  std::int64_t frames_per_period = 0;
  double frames_from = 0; // frames_per_period's first time (skip the start-up from rest, say)
  std::int64_t fields_every = 10; // steps between rows of /fields (0: none)
  std::int64_t field_bins = 200;  // bins of /fields over [0, L)
  bool compress_fields = false;   // shuffle and deflate /fields (smaller, dearer)
  bool wall_power = false; // /wall_power: the wall's axial force and power, every timeseries_every
  bool wall_frames = true; // write wall.pvd beside particles.pvd
  // The wall is periodic in time: wall frames are written at ⌈λ / (c dt)⌉ grid phases only, each
  // frame shows the one nearest its phase (ct mod λ; within half a step's advance), and a frame at
  // a grid phase already written is listed in wall.pvd with that file (sim/io/frame_writer.cpp).
  bool reuse_wall_frames = true;
  bool frame_thread = true; // VTK frames on a writer thread (off, or on 1 CPU: in the step loop)
  std::int64_t checkpoint_every = 50000; // steps between checkpoints (0: only on SIGINT/SIGTERM)
  double flush_seconds = 2.0;            // wall-clock interval between flushes of run.h5
  double section_z = 0.0;                // z' of the section whose crossings are logged
};

// Quantities that follow from the parameters; computed once in derive().
struct Derived {
  double b = 0;       // wall amplitude
  double c = 0;       // wave speed
  std::int64_t N = 0; // mobile spheres
  double J_tilde = 0; // N c / L, flux of a plug moving with the wall
  double rho_bar = 0; // N / (6 a² L)
  double phi = 0;     // b / a
  int per_layer = 0;  // N'_w
  int layers = 0;     // N_l
  std::int64_t N_wall = 0;
  double restitution = 0;  // e = exp(−πη/√(2 − η²)) of a mobile pair
  double dt_stable = 0;    // stability bound of the stiffest contact (see derive())
  double period = 0;       // T = λ / c
  double mean_mass = 1;    // ⟨m⟩ of the size distribution (1 for monodisperse)
  double max_diameter = 1; // largest sphere diameter (the cell size)
};

struct Scene {
  TubeParams tube;
  ParticleParams particles;
  ContactParams contact;
  EffectsParams effects;
  GuardParams guards;
  ControlParams control;
  RunParams run;
  SetupParams setup;
  OutputParams output;
  Derived derived;
  std::string source; // where it came from, for the log
  // The scene file gives both control.density and control.N: they must agree. (A --set of
  // either wins over the file's other one: density clears N, N overrides the density.)
  bool density_and_N_in_file = false;

  // Every resolved parameter as (key, printable value), in a stable order, for /scene.
  std::vector<std::pair<std::string, std::string>> resolved() const;
  // The resolved scene as TOML text that loads back to the same Scene (for --resume).
  std::string to_toml() const;
  // to_toml() headed by the derived quantities as comments (N, N_w, b, c, J̃, ρ̄, φ, T, e, the
  // stability bound): what `perigran run --print-scene` prints and run.h5 keeps in /scene.
  std::string annotated_toml() const;
  // Eq. (sinusoidal motion): the distance from the axis of the wall spheres' centres at height z
  // and time t, r(t; z) = (a + d_w/2) + b sin(2π(ct + z)/λ); the inner surface is r − d_w/2.
  double wall_centre_radius(double t, double z) const {
    return (tube.a + tube.wall_diameter / 2) +
           derived.b * std::sin(2 * M_PI * (derived.c * t + z) / tube.wavelength);
  }
};

// Loads a TOML scene, applies "section.key=value" overrides, validates and derives.
Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scene load_scene_string(const std::string& toml_text,
                        const std::vector<std::string>& overrides = {},
                        const std::string& source_name = "<string>");
// TOML text as perigran hands it to toml++ (Debian 12's 3.3.0 has defects reachable from
// non-ASCII input): non-ASCII characters in comments become spaces, anywhere else they are refused
// (SceneError naming source and line). Every TOML reader calls it (scenes, --set, sweep files).
std::string check_toml_text(const std::string& text, const std::string& source);
// Validates the parameters and fills scene.derived; throws SceneError.
void validate_and_derive(Scene& scene);

} // namespace perigran
