// What driving the tube costs (output.wall_power = true): per row of /wall_power, the axial force
// the wall exerts on the spheres, F_z = Σ F_z, and the power it puts into them,
// P = Σ F · v_wall, summed over every wall contact (F: the contact law's force on the sphere,
// v_wall: the wall element's velocity at the contact), at the state's time. In a stationary
// state P is what the contacts' dashpots dissipate, and J / ⟨P⟩ is the transport's cost in
// spheres per unit time per unit power (perigran info, analyze). ⟨F_z⟩ is the rate of change of
// the spheres' axial momentum: it averages to zero in a stationary state (in a periodic tube the
// wall is the only axial force), so its fluctuations are what it shows.
// Frictionless runs only: friction's tangential forces live in the run's contact history, which
// observers do not see (the scene refuses output.wall_power with effects.friction).
#pragma once
#include <type_traits>
#include <variant>

#include "sim/contact/contact_forces.h"
#include "sim/contact/contact_laws.h"
#include "sim/io/run_file.h"
#include "sim/run/observer.h"

namespace perigran {

inline constexpr run_layout::Column kWallPowerColumns[] = {
    {"t", run_layout::ColumnType::f64, "d/sqrt(m/k)"},
    {"step", run_layout::ColumnType::i64, "1"},
    {"axial_force", run_layout::ColumnType::f64, "k d"},
    {"power", run_layout::ColumnType::f64, "k d^2/(d/sqrt(m/k))"},
};
inline constexpr run_layout::SeriesTable kWallPowerTable{"wall_power", kWallPowerColumns,
                                                         "wall_power_rows"};

class WallPowerRecorder : public Observer {
public:
  WallPowerRecorder(const Scene& scene, RunFile::Series& series)
      : law_(make_normal_law(scene.contact.law, scene.contact.k, scene.contact.eta,
                             scene.contact.wall_damping == WallDamping::Relative ? 1.0 : 0.0)),
        series_(series) {}

  void observe(const Snapshot& snap) override {
    double axial = 0, power = 0;
    const ParticleState& s = snap.state;
    std::visit(
        [&](const auto& law) {
          using Law = std::decay_t<decltype(law)>;
          visit_wall(snap.wall(), [&](const auto& wall) {
            using Model = std::decay_t<decltype(wall)>;
            for (std::int64_t i = 0; i < s.size(); ++i) {
              const double x = s.position(0, i), y = s.position(1, i);
              wall.for_each_contact(
                  x, y, s.position(2, i), s.diameter[i],
                  [&](std::int64_t, const double* dx, double r2, double sigma, const double* vw) {
                    // As the force loop: v_i − share · v_wall, the wall's weights where it has
                    // them.
                    const double share = law.wall_velocity_share;
                    const double dv[3] = {s.velocity(0, i) - share * vw[0],
                                          s.velocity(1, i) - share * vw[1],
                                          s.velocity(2, i) - share * vw[2]};
                    PairGeometry g;
                    pair_geometry<Law>(g, dx, r2, sigma, dv, 0.5 * s.diameter[i], 0.0, nullptr,
                                       nullptr);
                    if constexpr (WeightedWallModel<Model, PairGeometry>) wall.weigh(g, x, y);
                    const ContactResult c = law.evaluate(g);
                    axial += c.force[2];
                    power += c.force[0] * vw[0] + c.force[1] * vw[1] + c.force[2] * vw[2];
                  });
            }
          });
        },
        law_);
    const RunFile::Value row[] = {s.time, s.step, axial, power};
    series_.append(row);
  }

private:
  NormalLaw law_;
  RunFile::Series& series_;
};

} // namespace perigran
