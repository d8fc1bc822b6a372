#include "accuracy/accuracy_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>
#include <type_traits>
#include <variant>

#include "sim/contact/contact_forces.h"
#include "sim/contact/contact_laws.h"
#include "sim/observe/diagnostics.h"
#include "sim/run/simulation.h"
#include "sim/setup/random.h"
#include "sim/wall/wall_model.h"

namespace perigran::accuracy {

namespace {

std::string format(const char* fmt, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, value);
  return buffer;
}

// Prints a double with all its digits, so that the overrides set exactly the step asked for.
std::string exact(double value) {
  return format("%.17g", value);
}

// A run whose state is no longer a solution: NaN/Inf, or a sphere that moves more than a
// diameter in one step (contacts are then stepped over, and far beyond that the neighbour
// search would index outside the wall lattice). Returns the reason, empty if the state is sane.
std::string blow_up_reason(const ParticleState& s, double dt, double diameter) {
  const double p = s.position.sum(), v = s.velocity.sum();
  if (!std::isfinite(p) || !std::isfinite(v))
    return "NaN/Inf at t = " + format("%.4g", s.time) + " (step " + std::to_string(s.step) + ")";
  const double fastest = std::sqrt(s.velocity.colwise().squaredNorm().maxCoeff());
  if (fastest * dt > diameter)
    return "blew up at t = " + format("%.4g", s.time) + ": a sphere moved " +
           format("%.3g", fastest * dt) + " d in one step";
  return {};
}

// Radius of the wall spheres' centres at height z and time t, Eq. (sinusoidal motion):
// r_w = a + d/2 + b sin(2π(ct + z)/λ). The inner surface of the wall is r_w − d/2.
double wall_centre_radius(const Scene& scene, double z, double t) {
  return scene.wall_centre_radius(t, z);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Elastic energy of the mobile pairs and of the wall contacts, each the scene's contact law's own
// energy(g) (½ k ξ² for the paper's law), with the set of overlapping contacts (to count the
// collisions that began since the last call).
struct ElasticEnergy {
  double energy = 0;
  std::set<std::pair<std::int64_t, std::int64_t>> contacts; // (i, j) pairs; (i, −1 − wall key)
};

// The contact's geometry as the engine's loop computes it (at rest: energy needs no velocity).
template <class Law> PairGeometry geometry_at(const double* dx, double r2, double sigma) {
  PairGeometry g;
  const double dv[3] = {0, 0, 0};
  pair_geometry<Law>(g, dx, r2, sigma, dv, 0.5, 0.5, nullptr, nullptr);
  return g;
}

// The wall contacts come from the wall's own contact search, the one the engine's force loop
// uses, so the overlap is ξ = σ − |dx| for either wall model (dx: from the contact point or the
// wall sphere's centre to the sphere's centre).
template <class Law, class Model>
void add_wall_energy(const Law& law, const Model& wall, const ParticleState& s,
                     ElasticEnergy& out) {
  for (std::int64_t i = 0; i < s.size(); ++i) {
    const double x = s.position(0, i), y = s.position(1, i), z = s.position(2, i);
    wall.for_each_contact(
        x, y, z, s.diameter[i],
        [&](std::int64_t key, const double* dx, double r2, double sigma, const double*) {
          if (!(sigma - std::sqrt(r2) > 0)) return;
          PairGeometry g = geometry_at<Law>(dx, r2, sigma);
          // The smooth wall's contact stands for the lattice's springs (its weights).
          if constexpr (WeightedWallModel<Model, PairGeometry>) wall.weigh(g, x, y);
          out.energy += law.energy(g), out.contacts.emplace(i, -1 - key);
        });
  }
}

ElasticEnergy elastic_energy(const Scene& scene, const ParticleState& s, Wall& wall) {
  const double L = scene.tube.length;
  ElasticEnergy out;
  const NormalLaw normal =
      make_normal_law(scene.contact.law, scene.contact.k, scene.contact.eta, 1);
  std::visit(
      [&](const auto& law) {
        using Law = std::decay_t<decltype(law)>;
        const std::int64_t n = s.size();
        for (std::int64_t i = 0; i < n; ++i) {
          for (std::int64_t j = i + 1; j < n; ++j) {
            Eigen::Vector3d r = s.position.col(i) - s.position.col(j);
            r.z() -= L * std::round(r.z() / L); // minimum image along the periodic axis
            const double sigma = 0.5 * (s.diameter[i] + s.diameter[j]);
            if (!(sigma - r.norm() > 0)) continue;
            out.energy += law.energy(geometry_at<Law>(r.data(), r.squaredNorm(), sigma));
            out.contacts.emplace(i, j);
          }
        }
        visit_wall(wall, [&](auto& model) {
          model.update(s.time);
          add_wall_energy(law, model, s, out);
        });
      },
      normal);
  return out;
}

// A head-on collision of two free spheres of mass m at relative speed u under the scene's law, by
// RK4 of the overlap's equation (m/2) ξ'' = −F(ξ, ξ') (F: the law's normal force) at a step of
// 1e-4 of the linear contact time: the reference restitution of a law with no closed form
// (Hertz's), and how long the contact lasts.
struct Collision {
  double restitution = kNaN, duration = kNaN;
};
Collision two_body_collision(const Scene& scene, double u) {
  const double m = scene.particles.mass, sigma = scene.particles.diameter;
  const NormalLaw normal =
      make_normal_law(scene.contact.law, scene.contact.k, scene.contact.eta, 1);
  return std::visit(
      [&](const auto& law) {
        using Law = std::decay_t<decltype(law)>;
        auto acceleration = [&](double xi, double rate) {
          if (!(xi > 0)) return 0.0;
          const double dx[3] = {0, 0, sigma - xi}, dv[3] = {0, 0, -rate}; // v_n = −ξ'
          PairGeometry g;
          pair_geometry<Law>(g, dx, dx[2] * dx[2], sigma, dv, 0.5, 0.5, nullptr, nullptr);
          return -2.0 / m * law.evaluate(g).normal_force;
        };
        const double h = 1e-4 * M_PI / std::sqrt(2 * scene.contact.k / m);
        double xi = 0, rate = u, t = 0;
        for (std::int64_t step = 0; step < 100000000; ++step) {
          const double a1 = acceleration(xi, rate);
          const double a2 = acceleration(xi + 0.5 * h * rate, rate + 0.5 * h * a1);
          const double a3 = acceleration(xi + 0.5 * h * (rate + 0.5 * h * a1), rate + 0.5 * h * a2);
          const double a4 = acceleration(xi + h * (rate + 0.5 * h * a2), rate + h * a3);
          const double xi_next =
              xi + h * rate + h * h / 6 * (a1 + a2 + a3); // RK4 for x'' = a(x, x')
          const double rate_next = rate + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
          if (step > 0 && xi_next <= 0) {
            const double f = xi / (xi - xi_next);
            return Collision{-(rate + f * (rate_next - rate)) / u, t + f * h};
          }
          xi = xi_next, rate = rate_next, t += h;
        }
        return Collision{};
      },
      normal);
}

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  if (x.size() < 2) return kNaN;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

} // namespace

namespace {
// A plan over every integrator and case (each wall model, and the lattice with Hertz's law).
StudyPlan plan(const char* name, std::vector<double> dt_factors, int restitution_phases,
               std::int64_t energy_spheres, double energy_time, double flow_time, int flow_seeds) {
  StudyPlan p;
  p.name = name;
  p.dt_factors = std::move(dt_factors);
  p.integrators = {Integrator::ExplicitEuler, Integrator::SemiImplicitEuler,
                   Integrator::VelocityVerlet};
  p.walls.assign(std::begin(kWallModelNames), std::end(kWallModelNames));
  p.walls.push_back(kHertzCase);
  p.restitution_phases = restitution_phases;
  p.energy_spheres = energy_spheres;
  p.energy_time = energy_time;
  p.flow_time = flow_time;
  p.flow_seeds = flow_seeds;
  return p;
}
} // namespace

// Flow times in steps at dt: 40000 (full), 20000 (quick), 500 (tiny).
StudyPlan StudyPlan::full() {
  return plan("full", {0.25, 0.5, 1, 2, 4}, 16, 40, 2000, 2192, 4);
}
StudyPlan StudyPlan::quick() {
  return plan("quick", {0.5, 1, 2}, 12, 40, 1000, 1096, 4);
}
StudyPlan StudyPlan::tiny() {
  return plan("tiny", {0.5, 1, 2}, 4, 20, 50, 27.4, 1);
}

Scene BaseScene::load(const std::vector<std::string>& extra) const {
  std::vector<std::string> all = overrides;
  all.insert(all.end(), extra.begin(), extra.end());
  return load_scene_string(toml, all, name);
}

std::vector<std::string> case_overrides(Integrator integrator, double dt, const std::string& wall) {
  std::vector<std::string> o = {std::string("run.integrator=") + to_string(integrator),
                                "run.dt=" + exact(dt), "output.timeseries_every=0",
                                "output.frame_every=0", "output.frames_per_period=0"};
  if (wall == kHertzCase) // the lattice with Hertz's law, stiff enough to hold the paper's flow
    o.insert(o.end(), {"effects.wall=lattice", "contact.law=hertz",
                       "contact.k=" + exact(kHertzCaseStiffness)});
  else
    o.insert(o.end(), {"effects.wall=" + wall, "contact.law=linear", "contact.k=1"});
  return o;
}

RestitutionResult measure_restitution(const BaseScene& base, Integrator integrator, double dt,
                                      const std::string& wall, int phases) {
  RestitutionResult result;
  // A nearly straight tube, w = 2a − 0.01 (b = 0.005): spheres on the axis never reach the wall.
  Scene probe = base.load({});
  std::vector<std::string> o = case_overrides(integrator, dt, wall);
  o.push_back("control.w=" + exact(2 * probe.tube.a - 0.01));
  o.push_back("control.N=2");
  const Scene scene = base.load(o);
  const double v = 0.05, d = scene.particles.diameter, z0 = 0.5 * scene.tube.length;
  // The law's restitution: the paper's law's closed form (the same at every speed), else the
  // two-body equation integrated (Hertz's depends on the speed). The closed form's contact lasts
  // π/ω with ω = √(2k/m − (η/m)²) for the pair (reduced mass m/2).
  const Collision reference = two_body_collision(scene, 2 * v);
  const double e_exact =
      std::isfinite(scene.derived.restitution) ? scene.derived.restitution : reference.restitution;
  const double contact_time = reference.duration;
  double sum_e = 0, sum_error = 0, worst = 0;
  for (int p = 0; p < phases; ++p) {
    const double gap = 0.3 + (p / static_cast<double>(phases)) * 2 * v * dt;
    ParticleState s(2);
    s.position.col(0) << 0, 0, z0 - d / 2 - gap / 2;
    s.position.col(1) << 0, 0, z0 + d / 2 + gap / 2;
    s.velocity.col(0) << 0, 0, +v;
    s.velocity.col(1) << 0, 0, -v;
    Simulation sim(scene, s);
    sim.run(static_cast<std::int64_t>(std::ceil((gap / (2 * v) + contact_time + 1.0) / dt)));
    // A slow integrator may still be in contact: continue, one contact time at most.
    for (std::int64_t extra = 0; sim.contact_stats().contacts > 0 && extra * dt < contact_time;
         ++extra)
      sim.step();
    const auto& vel = sim.state().velocity;
    const double e = (vel(2, 1) - vel(2, 0)) / (2 * v);
    if (!std::isfinite(e) || sim.contact_stats().contacts > 0) {
      result.note = std::isfinite(e) ? "still in contact after twice the contact time" : "NaN/Inf";
      return result;
    }
    sum_e += e;
    sum_error += e - e_exact;
    worst = std::max(worst, std::fabs(e - e_exact));
  }
  result.mean_e = sum_e / phases;
  result.mean_error = sum_error / phases;
  result.worst_error = worst;
  return result;
}

EnergyResult measure_energy_drift(const BaseScene& base, Integrator integrator, double dt,
                                  const std::string& wall, std::int64_t spheres, double time) {
  EnergyResult result;
  // The paper's corrugated tube with the wall held still (strain rate 0: c = 0, so the wall
  // does no work) and elastic contacts (η = 0): a closed conservative system.
  std::vector<std::string> o = case_overrides(integrator, dt, wall);
  o.insert(o.end(), {"control.strain_rate=0", "contact.eta=0",
                     "control.N=" + std::to_string(spheres), "run.initial=rest"});
  const Scene scene = base.load(o);
  ParticleState start = Simulation(scene).state();
  // Random velocities, each component uniform in [−√3 σ, √3 σ] (RMS σ = 0.2 d/(m/k)^½): pair
  // overlaps of about 0.2–0.3 d, like the paper's flow at its slower spheres.
  SplitMix64 random(20240611);
  const double sigma = 0.2, half_width = std::sqrt(3.0) * sigma;
  for (std::int64_t i = 0; i < start.size(); ++i)
    for (int c = 0; c < 3; ++c)
      start.velocity(c, i) = half_width * (2 * random.uniform() - 1);
  Simulation sim(scene, start);

  auto kinetic = [&] {
    const ParticleState& st = sim.state();
    return 0.5 * (st.velocity.colwise().squaredNorm().transpose().array() * st.mass.array()).sum();
  };
  // Our own copy of the wall, for the energy: the engine keeps its wall at the time of its last
  // force evaluation.
  Wall wall_copy = make_wall(scene);
  ElasticEnergy elastic = elastic_energy(scene, sim.state(), wall_copy);
  const double e0 = kinetic() + elastic.energy;
  // Samples every 0.5 time units: shorter than any contact (π/√2 ≈ 2.2 for a pair), so every
  // collision is seen while it lasts.
  const auto sample_every = std::max<std::int64_t>(1, std::llround(0.5 / dt));
  const auto steps = static_cast<std::int64_t>(std::llround(time / dt));
  std::vector<double> t_samples{0.0}, relative{0.0};
  auto previous_contacts = elastic.contacts;
  std::vector<char> escaped(static_cast<std::size_t>(start.size()), 0);
  for (std::int64_t n = 1; n <= steps; ++n) {
    try {
      sim.step();
    } catch (const std::exception& e) {
      result.note = std::string("the engine stopped the run: ") + e.what();
      break;
    }
    const std::string reason = blow_up_reason(sim.state(), dt, scene.particles.diameter);
    if (!reason.empty()) {
      result.note = reason;
      break;
    }
    if (n % sample_every != 0 && n != steps) continue;
    elastic = elastic_energy(scene, sim.state(), wall_copy);
    for (const auto& c : elastic.contacts)
      result.collisions += previous_contacts.count(c) == 0;
    previous_contacts = std::move(elastic.contacts);
    const double e = kinetic() + elastic.energy;
    for (std::int64_t i = 0; i < sim.state().size(); ++i) {
      const auto& x = sim.state().position;
      if (!escaped[i] && std::hypot(x(0, i), x(1, i)) >
                             wall_centre_radius(scene, x(2, i), 0.0) + scene.particles.diameter)
        escaped[i] = 1, ++result.escapes;
    }
    t_samples.push_back(sim.state().time);
    relative.push_back((e - e0) / e0);
  }
  result.simulated_time = sim.state().time;
  if (result.escapes > 0 && result.note.empty())
    result.note = std::to_string(result.escapes) + " of " + std::to_string(spheres) +
                  " spheres got out through the wall (the gas was not closed to the end)";
  if (sim.state().step < steps) return result; // a run that stopped early has no drift to report
  result.drift_per_time = slope(t_samples, relative);
  result.relative_change = relative.back();
  return result;
}

std::vector<ParticleState> place_starts(const BaseScene& base, const std::string& wall, int count) {
  const Scene first = base.load(case_overrides(Integrator::SemiImplicitEuler, kPaperDt, wall));
  std::vector<ParticleState> starts;
  for (int k = 0; k < count; ++k) {
    std::vector<std::string> o = case_overrides(Integrator::SemiImplicitEuler, kPaperDt, wall);
    o.push_back("run.seed=" + std::to_string(first.run.seed + static_cast<std::uint64_t>(k)));
    starts.push_back(Simulation(base.load(o)).state());
  }
  return starts;
}

namespace {

struct OneFlow {
  double jst_over_jtilde = kNaN;
  double stepping_seconds = 0;
  double simulated_time = 0;
  std::int64_t penetrations = 0, escapes = 0;
  std::string note;
};

OneFlow one_flow(const Scene& scene, const ParticleState& start, double time,
                 std::int64_t check_every) {
  OneFlow result;
  const double dt = scene.run.dt;
  Simulation sim(scene, start);
  const auto steps = static_cast<std::int64_t>(std::llround(time / dt));
  const std::int64_t average_from = steps / 2; // J_st: the last half of the run
  const double J_tilde = scene.derived.J_tilde, d = scene.particles.diameter;
  double sum = 0;
  std::int64_t averaged = 0;
  std::vector<char> escaped(static_cast<std::size_t>(start.size()), 0);
  for (std::int64_t n = 1; n <= steps; ++n) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      sim.step();
    } catch (const std::exception& e) {
      result.note = std::string("the engine stopped the run: ") + e.what();
      break;
    }
    result.stepping_seconds += seconds_since(t0);
    const ParticleState& s = sim.state();
    const std::string reason = blow_up_reason(s, dt, d);
    if (!reason.empty()) {
      result.note = reason;
      break;
    }
    if (n > average_from) sum += flux(scene, s) / J_tilde, ++averaged;
    if (n % check_every == 0) {
      for (std::int64_t i = 0; i < s.size(); ++i) {
        const double r = std::hypot(s.position(0, i), s.position(1, i));
        const double r_wall = wall_centre_radius(scene, s.position(2, i), s.time);
        result.penetrations += r > r_wall;
        if (r > r_wall + d && !escaped[i]) escaped[i] = 1, ++result.escapes;
      }
    }
  }
  result.simulated_time = sim.state().time;
  if (result.note.empty() && averaged > 0) result.jst_over_jtilde = sum / averaged;
  return result;
}

} // namespace

FlowResult measure_flow(const BaseScene& base, Integrator integrator, double dt,
                        const std::string& wall, const std::vector<ParticleState>& starts,
                        double time, std::int64_t check_every) {
  FlowResult result;
  const Scene scene = base.load(case_overrides(integrator, dt, wall));
  std::vector<double> jst;
  double seconds = 0, simulated = 0;
  for (const ParticleState& start : starts) {
    const OneFlow one = one_flow(scene, start, time, check_every);
    seconds += one.stepping_seconds;
    simulated += one.simulated_time;
    result.penetrations += one.penetrations;
    result.escapes += one.escapes;
    result.simulated_time = one.simulated_time;
    ++result.runs;
    if (!one.note.empty()) {
      // One run that failed makes the mean meaningless: report the first failure.
      result.note = "run " + std::to_string(result.runs) + " of " + std::to_string(starts.size()) +
                    ": " + one.note;
      break;
    }
    jst.push_back(one.jst_over_jtilde);
  }
  if (simulated > 0) result.seconds_per_time_unit = seconds / simulated;
  if (!result.note.empty() || jst.empty()) return result;
  double mean = 0;
  for (double v : jst)
    mean += v;
  mean /= static_cast<double>(jst.size());
  result.jst_over_jtilde = mean;
  if (jst.size() > 1) {
    double ss = 0;
    for (double v : jst)
      ss += (v - mean) * (v - mean);
    const double variance = ss / static_cast<double>(jst.size() - 1);
    result.jst_standard_error = std::sqrt(variance / static_cast<double>(jst.size()));
  }
  return result;
}

StudyResult run_study(const BaseScene& base, const StudyPlan& plan,
                      const std::function<void(const std::string&)>& log) {
  StudyResult study;
  study.plan = plan;
  const auto start_time = std::chrono::steady_clock::now();
  double load = 0;
  if (getloadavg(&load, 1) == 1) study.load_at_start = load;
  study.cores = std::thread::hardware_concurrency();
  const double smallest = *std::min_element(plan.dt_factors.begin(), plan.dt_factors.end());
  for (const std::string& wall : plan.walls) {
    // A wall model the engine does not know is skipped with a note (the scene loader says why).
    try {
      base.load(case_overrides(Integrator::SemiImplicitEuler, kPaperDt, wall));
    } catch (const SceneError& e) {
      study.notes.push_back("wall model '" + wall + "' skipped: the scene loader rejects it (" +
                            e.what() + ")");
      log(study.notes.back());
      continue;
    }
    log("wall " + wall + ": placing the paper's scene");
    const std::vector<ParticleState> starts = place_starts(base, wall, plan.flow_seeds);
    const std::size_t first_row = study.rows.size();
    for (const Integrator integrator : plan.integrators) {
      for (const double factor : plan.dt_factors) {
        AccuracyRow row;
        row.integrator = integrator;
        row.wall = wall;
        row.dt_factor = factor;
        row.dt = factor * kPaperDt;
        const auto t0 = std::chrono::steady_clock::now();
        row.restitution =
            measure_restitution(base, integrator, row.dt, wall, plan.restitution_phases);
        row.energy = measure_energy_drift(base, integrator, row.dt, wall, plan.energy_spheres,
                                          plan.energy_time);
        row.flow = measure_flow(base, integrator, row.dt, wall, starts, plan.flow_time,
                                plan.penetration_check_every);
        std::ostringstream line;
        line << "  " << wall << " " << to_string(integrator) << " dt = " << format("%.4g", row.dt)
             << ": e = " << format("%.5f", row.restitution.mean_e)
             << ", drift = " << format("%.3g", row.energy.drift_per_time)
             << "/time, J_st/J~ = " << format("%.4f", row.flow.jst_over_jtilde) << ", "
             << row.flow.penetrations << " penetrations, "
             << format("%.3g", row.flow.seconds_per_time_unit) << " s per time unit ("
             << format("%.1f", seconds_since(t0)) << " s)";
        log(line.str());
        for (const std::string* note : {&row.restitution.note, &row.energy.note, &row.flow.note})
          if (!note->empty()) log("    note: " + *note);
        study.rows.push_back(row);
      }
    }
    // The converged reference: velocity Verlet at the smallest step, else semi-implicit Euler.
    const AccuracyRow* reference = nullptr;
    for (const Integrator preferred : {Integrator::VelocityVerlet, Integrator::SemiImplicitEuler}) {
      for (std::size_t r = first_row; r < study.rows.size() && !reference; ++r)
        if (study.rows[r].integrator == preferred && study.rows[r].dt_factor == smallest &&
            std::isfinite(study.rows[r].flow.jst_over_jtilde))
          reference = &study.rows[r];
      if (reference) break;
    }
    if (!reference) {
      study.notes.push_back("wall " + wall + ": no finite reference run, J_st deviations are NaN");
      continue;
    }
    const std::string label =
        std::string(to_string(reference->integrator)) + " at dt = " + format("%.4g", reference->dt);
    study.notes.push_back("wall " + wall + ": J_st reference " + label +
                          ", J_st/J~ = " + format("%.5f", reference->flow.jst_over_jtilde) + " ± " +
                          format("%.1e", reference->flow.jst_standard_error) +
                          " (standard error over " + std::to_string(reference->flow.runs) +
                          " runs)");
    const double reference_value = reference->flow.jst_over_jtilde;
    const double reference_error = reference->flow.jst_standard_error;
    for (std::size_t r = first_row; r < study.rows.size(); ++r) {
      AccuracyRow& row = study.rows[r];
      row.jst_deviation = row.flow.jst_over_jtilde - reference_value;
      row.jst_deviation_error =
          &row == reference ? 0.0 : std::hypot(row.flow.jst_standard_error, reference_error);
      row.reference = label;
    }
  }
  study.total_seconds = seconds_since(start_time);
  if (getloadavg(&load, 1) == 1) study.load_at_end = load;
  return study;
}

} // namespace perigran::accuracy
