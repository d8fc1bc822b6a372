// What accuracy costs: for each integrator, wall model and time step, four errors and one cost,
// each measured through the real engine (Simulation), never through a copy of its formulas.
//
//  restitution   Two spheres on the axis of a nearly straight tube (the wall never touches them)
//                collide head-on at relative speed 2v = 0.1. Measured e = (v₂' − v₁')/(2v); the
//                exact value of the linear spring–dashpot is e = exp(−πη/√(2 − η²)) (m = k = 1).
//                The error depends on where within a step the contact begins, so the collision
//                is repeated for P contact phases (the initial gap grows by 2v·dt/P each time):
//                we report the mean measured e, the mean signed error and the worst |error|.
//  energy drift  A closed, elastic (η = 0) gas in the paper's corrugated tube with the wall held
//                still (strain rate 0, so the wall does no work): N_E spheres placed as for a run,
//                given random velocities (RMS speed 0.2 per component), many pair and wall
//                collisions. E = Σ ½ m v² + Σ_contacts ½ k ξ² (pairs and wall contacts) is then
//                exactly conserved by the equations of motion. Reported: the drift per unit time,
//                the least-squares slope of (E(t) − E(0))/E(0) against t (units 1/time), and the
//                relative change over the run, (E(T) − E(0))/E(0).
//  J_st          The paper's scene (rest start) for T_flow time units; J_st/J̃ = mean of J(t)/J̃
//                over the last half of the run (J sampled every step), averaged over R runs from
//                R placements (seeds run.seed + 0 … R − 1; the same placements for every
//                integrator and step). The flow is chaotic, so J_st of one run scatters by about
//                2e-3 whatever the step: the standard error over the R runs, s/√R, is reported
//                with it. Its deviation is J_st/J̃ − (J_st/J̃)_ref, the reference being velocity
//                Verlet at the smallest time step of the study, same wall model, with the error
//                √(SE² + SE_ref²): a deviation within about twice that is not resolved.
//  penetrations  In the same run, every 10 steps: a sphere whose centre is farther from the axis
//                than the wall's sphere centres at its height, r_i > a + d/2 + b sin(2π(ct + z)/λ)
//                (more than its radius d/2 beyond the wall's inner surface a + b sin(…)), counts
//                one penetration per sample; a sphere whose centre gets a whole diameter beyond
//                that, r_i > a + 3d/2 + b sin(…), has escaped the tube (counted once per sphere).
//  cost          Wall-clock seconds of the stepping of that run divided by its simulated time
//                (seconds per unit of simulated time, one core, no outputs).
// A run that produces NaN/Inf, or that the engine stops (e.g. a guard), is recorded as such
// (NaN in the affected columns and a note), never a crash.
#pragma once
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "sim/scene/scene.h"
#include "sim/state/particle_state.h"

namespace perigran::accuracy {

inline constexpr double kPaperDt = 5.48e-2;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A case of the study beside the wall models: the lattice with contact.law = "hertz" at
// contact.k = kHertzCaseStiffness (at k = 1 Hertz's k ξ^{3/2} is so soft at the paper's overlaps
// that spheres of the paper's flow pass through the lattice; 10 keeps them inside).
inline constexpr const char* kHertzCase = "lattice-hertz";
inline constexpr double kHertzCaseStiffness = 10;

// How much to measure. full(): dt/4 … 4dt; quick(): dt/2, dt, 2dt with shorter runs; tiny():
// the same three steps with runs short enough for a unit test.
struct StudyPlan {
  std::string name;
  std::vector<double> dt_factors; // time steps as multiples of kPaperDt
  std::vector<Integrator> integrators;
  std::vector<std::string> walls;   // cases: values of the scene key effects.wall, or kHertzCase
  int restitution_phases = 16;      // contact phases per head-on collision
  std::int64_t energy_spheres = 40; // N_E of the elastic gas
  double energy_time = 1000;        // simulated time of the elastic gas
  double flow_time = 1096;          // T_flow of the paper's scene (20000 steps at dt)
  std::int64_t penetration_check_every = 10; // steps between penetration samples
  int flow_seeds = 3;                        // R placements of the paper's scene

  static StudyPlan full();
  static StudyPlan quick();
  static StudyPlan tiny();
};

struct RestitutionResult {
  double mean_e = kNaN;      // mean measured restitution over the contact phases
  double mean_error = kNaN;  // mean of (e_measured − e_exact)
  double worst_error = kNaN; // max |e_measured − e_exact|
  std::string note;          // why a value is missing
};

struct EnergyResult {
  double drift_per_time = kNaN;  // slope of (E − E0)/E0 against t, 1/time unit
  double relative_change = kNaN; // (E(T) − E0)/E0
  double simulated_time = 0;     // T actually reached
  std::int64_t collisions = 0;   // contacts that began (pairs and wall), summed over samples
  std::int64_t escapes = 0; // spheres that got out through the wall (the gas is then not closed)
  std::string note;
};

struct FlowResult {
  double jst_over_jtilde = kNaN; // mean over the runs of the mean J/J̃ over each run's last half
  double jst_standard_error = kNaN;    // s/√R over the R runs (NaN for R = 1)
  double seconds_per_time_unit = kNaN; // stepping seconds / simulated time, all runs together
  std::int64_t penetrations = 0; // (sample, sphere) pairs beyond the wall sphere centres, all runs
  std::int64_t escapes = 0;      // spheres a diameter beyond them, all runs
  double simulated_time = 0;     // T of one run (less than planned if a run stopped)
  int runs = 0;
  std::string note;
};

struct AccuracyRow {
  Integrator integrator = Integrator::SemiImplicitEuler;
  std::string wall;
  double dt_factor = 1;
  double dt = kPaperDt;
  RestitutionResult restitution;
  EnergyResult energy;
  FlowResult flow;
  double jst_deviation = kNaN;       // flow.jst_over_jtilde − reference (same wall)
  double jst_deviation_error = kNaN; // √(SE² + SE_ref²)
  std::string reference;             // which run the deviation is taken against
};

// The scene every measurement starts from: TOML text (empty: the built-in defaults, which are
// the paper's parameters) and its name for messages.
struct BaseScene {
  std::string toml;
  std::string name = "paper scene (built-in defaults)";
  std::vector<std::string> overrides; // the user's --set, applied before each measurement's own
  Scene load(const std::vector<std::string>& extra) const;
};

// Overrides that select an integrator, a time step and a wall model (always set, so that a
// --scene that chose the other wall model does not leak into the lattice rows).
std::vector<std::string> case_overrides(Integrator integrator, double dt, const std::string& wall);

RestitutionResult measure_restitution(const BaseScene& base, Integrator integrator, double dt,
                                      const std::string& wall, int phases);

EnergyResult measure_energy_drift(const BaseScene& base, Integrator integrator, double dt,
                                  const std::string& wall, std::int64_t spheres, double time);

// The placed initial states (rest) of the base scene with this wall model, for seeds
// run.seed + 0 … count − 1. Placement does not depend on the integrator or the time step, so it
// is done once per wall model, outside the timing.
std::vector<ParticleState> place_starts(const BaseScene& base, const std::string& wall, int count);

// One run of the paper's scene from each start.
FlowResult measure_flow(const BaseScene& base, Integrator integrator, double dt,
                        const std::string& wall, const std::vector<ParticleState>& starts,
                        double time, std::int64_t check_every);

struct StudyResult {
  StudyPlan plan;
  std::vector<AccuracyRow> rows;
  std::vector<std::string> notes; // skipped wall models, stopped runs, the reference chosen
  double total_seconds = 0;
  // 1-minute load averages at the start and the end: the costs are wall-clock times on a
  // machine that may be shared, so the table says how busy it was.
  double load_at_start = kNaN, load_at_end = kNaN;
  unsigned cores = 0;
};

// Runs the whole plan. log(line) receives progress lines.
StudyResult run_study(const BaseScene& base, const StudyPlan& plan,
                      const std::function<void(const std::string&)>& log);

} // namespace perigran::accuracy
