#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "sim/observe/diagnostics.h"
#include "sim/run/simulation.h"
#include "sim/setup/placement.h"
#include "test_scenes.h"

using namespace perigran;
using perigran::testing::paper_scene;

namespace {

// Largest distance from the axis a centre may have at (t, z) and still be inside the wall's
// inner surface: r(t; z) − d/2 (the wall spheres' inner surface), with a margin for overlaps.
bool inside_tube(const Scene& scene, const WallLattice& wall, const ParticleState& s,
                 double margin) {
  for (std::int64_t i = 0; i < s.size(); ++i) {
    const double r = std::hypot(s.position(0, i), s.position(1, i));
    if (!(r <
          wall.radius_formula(s.time, s.position(2, i)) - 0.5 * scene.particles.diameter + margin))
      return false;
  }
  return true;
}

} // namespace

TEST(Placement, WorksWithoutTuningFrom50To600Spheres) {
  for (int N : {50, 200, 300, 400, 600}) {
    const Scene scene = paper_scene({"control.N=" + std::to_string(N)});
    const Placement p = place_spheres(scene);
    const WallLattice wall(scene);
    ASSERT_EQ(p.state.size(), N);
    EXPECT_TRUE(p.state.position.allFinite());
    EXPECT_TRUE(inside_tube(scene, wall, p.state, 0.0)) << "N = " << N;
    for (std::int64_t i = 0; i < N; ++i) {
      EXPECT_GE(p.state.position(2, i), 0.0);
      EXPECT_LT(p.state.position(2, i), 50.0);
    }
    if (N <= 300) { // ρ̄ ≤ 0.44: hard spheres fit, the relaxation removes every overlap
      EXPECT_TRUE(p.converged) << "N = " << N << ": largest overlap " << p.max_overlap;
      EXPECT_LT(p.max_overlap, scene.setup.relax_tolerance);
    } else {
      // ρ̄ = 0.59 and 0.89 are beyond what hard spheres can pack in this tube: the relaxation
      // ends in a jammed soft packing whose overlaps stay a fraction of d.
      EXPECT_FALSE(p.converged);
      EXPECT_LT(p.max_overlap, 0.35) << "N = " << N;
    }
  }
}

TEST(Placement, InitialConditions) {
  const Scene rest = paper_scene({"run.initial=rest"});
  const Scene moving = paper_scene({"run.initial=comoving"});
  Simulation a(rest), b(moving);
  EXPECT_EQ(flux(rest, a.state()), 0.0); // J(0) = 0
  // J(0) = J̃, to the rounding of a sum of N = 200 equal momenta (a few ulps of J̃).
  EXPECT_NEAR(flux(moving, b.state()) / moving.derived.J_tilde, 1.0, 200 * 2.3e-16);
  // Same seed: the same positions whatever the velocities.
  EXPECT_EQ(a.state().position, b.state().position);
}

TEST(Simulation, SameSeedSameBitsDifferentSeedDifferentRun) {
  auto run = [](int seed) {
    Simulation sim(paper_scene({"run.seed=" + std::to_string(seed)}));
    sim.run(1500);
    return sim.state();
  };
  const ParticleState a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a.position, b.position); // bitwise
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.image, b.image);
  EXPECT_NE(a.position, c.position);
}

TEST(Simulation, JammedFlowMovesWithTheWave) {
  // A narrow bottleneck, started with the wave: the spheres stay stuck in the wall's pockets and
  // ride with it, J/J̃ → 1 (measured along the wave's direction, −z).
  const Scene scene = paper_scene({"control.w=1.4", "run.initial=comoving"});
  Simulation sim(scene);
  double sum = 0;
  int samples = 0;
  for (int k = 0; k < 40; ++k) {
    sim.run(100);
    if (k >= 20) sum += flux(scene, sim.state()) / scene.derived.J_tilde, ++samples;
  }
  EXPECT_NEAR(sum / samples, 1.0, 0.05);
  const WallLattice& wall = std::get<WallLattice>(sim.wall());
  EXPECT_TRUE(inside_tube(scene, wall, sim.state(), 0.3));
}

TEST(Simulation, WideTubeFromRestStaysSlow) {
  // A wide bottleneck (w = 2.9, b = 0.05) barely pushes the spheres: J stays far below J̃.
  const Scene scene = paper_scene({"control.w=2.9"});
  Simulation sim(scene);
  sim.run(3000);
  EXPECT_LT(std::fabs(flux(scene, sim.state()) / scene.derived.J_tilde), 0.2);
}

TEST(Simulation, DenseAndNarrowCasesStayFiniteAndInside) {
  for (const auto& overrides : std::vector<std::vector<std::string>>{
           {"control.N=600"}, {"control.w=1.2"}, {"control.strain_rate=0.0456"}}) {
    const Scene scene = paper_scene(overrides);
    Simulation sim(scene);
    sim.run(3000);
    EXPECT_TRUE(sim.state().position.allFinite()) << overrides[0];
    EXPECT_TRUE(sim.state().velocity.allFinite()) << overrides[0];
    EXPECT_TRUE(inside_tube(scene, std::get<WallLattice>(sim.wall()), sim.state(), 0.5))
        << overrides[0];
    // Bounded energy: below that of every sphere moving at 3 c.
    EXPECT_LT(kinetic_energy(scene, sim.state()),
              0.5 * scene.derived.N * std::pow(3 * scene.derived.c, 2));
  }
}

// The step loop calls an observer at Schedule::next_due's steps instead of asking due() every
// step: both must name the same steps, for steps schedules and for schedules in time.
TEST(Schedule, NextDueNamesExactlyTheStepsDueAccepts) {
  const std::vector<Schedule> schedules = {
      {1, 0, 0},   {7, 0, 0},     {100, 0, 35}, {3, 0, 1000}, {0, 0, 0},
      {1, 8.3, 0}, {1, 99.7, 40}, {1, 1.0, 0},  {1, 2.5, 3},  {1, 1234.5678, 0}};
  for (const Schedule& s : schedules) {
    std::vector<std::int64_t> by_due, by_next;
    for (std::int64_t step = 1; step <= 5000; ++step)
      if (s.due(step)) by_due.push_back(step);
    for (std::int64_t step = s.next_due(0); step <= 5000; step = s.next_due(step))
      by_next.push_back(step);
    EXPECT_EQ(by_next, by_due) << "period " << s.period << ", steps_apart " << s.steps_apart
                               << ", from_step " << s.from_step;
    if (s.period == 0 && s.steps_apart == 0) {
      EXPECT_TRUE(by_due.empty());
      EXPECT_EQ(s.next_due(0), std::numeric_limits<std::int64_t>::max());
    } else {
      EXPECT_FALSE(by_due.empty());
    }
  }
}

// An attached observer sees step 0 (from_step permitting) and then exactly the due steps, over
// runs of several calls.
TEST(Schedule, AnAttachedObserverSeesTheDueStepsOverSeveralCalls) {
  struct Steps : Observer {
    std::vector<std::int64_t> seen;
    void observe(const Snapshot& snap) override { seen.push_back(snap.state.step); }
  };
  for (const Schedule& schedule : {Schedule{7, 0, 0}, Schedule{1, 8.3, 20}}) {
    Simulation sim(paper_scene({}));
    auto steps = std::make_shared<Steps>();
    sim.attach(steps, schedule);
    ASSERT_FALSE(sim.run(40));
    ASSERT_FALSE(sim.run(1));
    ASSERT_FALSE(sim.run(59));
    std::vector<std::int64_t> expected;
    if (schedule.from_step == 0) expected.push_back(0);
    for (std::int64_t step = 1; step <= 100; ++step)
      if (schedule.due(step)) expected.push_back(step);
    EXPECT_EQ(steps->seen, expected) << "period " << schedule.period;
  }
}
