// The wall-power observer (output.wall_power, sim/io/wall_power.h) on real runs of the paper's
// tube: its axial force is the rate of change of the spheres' axial momentum to rounding (the
// wall is the only axial force in a periodic tube without gravity), the power is zero when the
// wall stands still and positive when it drives a stationary flow, a resumed run writes the same
// rows as an uninterrupted one, and a scene that does not ask for the table gets none.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numeric>

#include "cli_runner.h"
#include "sim/io/run_file.h"
#include "sim/io/wall_power.h"
#include "test_scenes.h"

namespace fs = std::filesystem;
using namespace perigran;
using perigran::testing::run_cli;

namespace {

enum Column { kT, kStep, kAxialForce, kPower };

std::vector<std::vector<double>> wall_power(const fs::path& dir) {
  const auto table = read_series_table((dir / "run.h5").string(), kWallPowerTable);
  EXPECT_TRUE(table.has_value()) << dir;
  return table.value_or(std::vector<std::vector<double>>(4));
}

std::string run_args(const fs::path& dir, const std::string& sets) {
  return "run " + perigran::testing::paper_scene_path() + " --out " + dir.string() +
         " --set output.wall_power=true --set output.frame_every=0 --set "
         "output.frames_per_period=0 " +
         sets;
}

} // namespace

TEST(WallPower, AxialForceIsTheRateOfChangeOfTheSpheresMomentum) {
  const fs::path dir = perigran::testing::fresh_dir("wall-power", "momentum");
  ASSERT_EQ(run_cli(run_args(dir, "--set control.w=2.8 --set run.steps=2000 "
                                  "--set output.timeseries_every=1")),
            0);
  const auto w = wall_power(dir);
  const RunFileContents c = read_run_file((dir / "run.h5").string());
  ASSERT_EQ(w[kT].size(), 2001u);
  ASSERT_EQ(c.J.size(), 2001u);
  const double dt = std::stod(c.attribute("dt")), L = std::stod(c.attribute("tube.length"));
  // Semi-implicit Euler: v(n+1) = v(n) + dt F(n), with F(n) the force at step n's state, the one
  // the observer sums at step n. p_z = m Σ v_z = −L J (J is along the wave, −z; m = 1).
  for (const auto& [k, l] : {std::pair{0, 2000}, {500, 1500}, {100, 101}}) {
    double impulse = 0;
    for (int n = k; n < l; ++n)
      impulse += w[kAxialForce][n] * dt;
    const double change = -L * (c.J[l] - c.J[k]);
    EXPECT_NEAR(impulse, change, 1e-10 * (1 + std::fabs(change))) << k << " ... " << l;
    EXPECT_GT(std::fabs(change), 1e-3) << "the wall pushes the spheres";
  }
  fs::remove_all(dir);
}

TEST(WallPower, APoweredFlowTakesPowerAndAStillWallGivesNone) {
  const fs::path driven = perigran::testing::fresh_dir("wall-power", "driven");
  const fs::path still = perigran::testing::fresh_dir("wall-power", "still");
  ASSERT_EQ(run_cli(run_args(driven, "--set control.w=2.8 --set run.steps=20000")), 0);
  ASSERT_EQ(run_cli(run_args(still, "--set control.strain_rate=0 --set run.steps=2000")), 0);
  const auto d = wall_power(driven), s = wall_power(still);
  // In a stationary flow the wall's power is what the dashpots dissipate: positive on average.
  const std::size_t half = d[kPower].size() / 2;
  const double mean_power =
      std::accumulate(d[kPower].begin() + half, d[kPower].end(), 0.0) / (d[kPower].size() - half);
  EXPECT_GT(mean_power, 0.01);
  for (const double p : s[kPower])
    EXPECT_EQ(p, 0.0); // a wall at rest does no work
  fs::remove_all(driven);
  fs::remove_all(still);
}

TEST(WallPower, InfoAndAnalyzeGiveTheTransportsCost) {
  const fs::path dir = perigran::testing::fresh_dir("wall-power", "cost");
  ASSERT_EQ(run_cli(run_args(dir, "--set control.w=2.8 --set run.steps=20000")), 0);
  const auto w = wall_power(dir);
  const RunFileContents c = read_run_file((dir / "run.h5").string());
  // The second half of the rows: <J> and <P> over the same times.
  const std::size_t n = w[kT].size(), first = n / 2;
  double J = 0, P = 0;
  for (std::size_t i = first; i < n; ++i)
    J += c.J[i], P += w[kPower][i];
  const double expected = J / P; // the same number of rows in both sums
  for (const std::string command : {"info ", "analyze "}) {
    std::string output;
    ASSERT_EQ(run_cli(command + dir.string(), &output), 0) << output;
    const auto at = output.find("J/<P> = ");
    ASSERT_NE(at, std::string::npos) << output;
    EXPECT_NEAR(std::stod(output.substr(at + 8)), expected, 1e-3 * expected) << output;
  }
  fs::remove_all(dir);
}

TEST(WallPower, AResumedRunWritesTheRowsOfAnUninterruptedOne) {
  const fs::path a = perigran::testing::fresh_dir("wall-power", "whole");
  const fs::path b = perigran::testing::fresh_dir("wall-power", "parts");
  const std::string sets = "--set run.steps=3000 --set output.checkpoint_every=1000";
  ASSERT_EQ(run_cli(run_args(a, sets)), 0);
  ASSERT_EQ(run_cli(run_args(b, sets + " --halt-after 1500")), 130);
  ASSERT_EQ(run_cli("run --resume " + b.string()), 0);
  const auto x = wall_power(a), y = wall_power(b);
  ASSERT_EQ(x[kT].size(), 301u);
  for (int k : {kT, kStep, kAxialForce, kPower})
    EXPECT_EQ(x[k], y[k]) << k; // bitwise
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(WallPower, IsWrittenOnlyWhenTheSceneAsksAndRefusedWithFriction) {
  const fs::path dir = perigran::testing::fresh_dir("wall-power", "off");
  const fs::path refused = perigran::testing::fresh_dir("wall-power", "refused");
  ASSERT_EQ(
      run_cli("run " + perigran::testing::paper_scene_path() + " --out " + dir.string() +
              " --set run.steps=100 --set output.frame_every=0 --set output.frames_per_period=0"),
      0);
  EXPECT_FALSE(read_series_table((dir / "run.h5").string(), kWallPowerTable).has_value());
  fs::remove_all(dir);
  std::string output;
  EXPECT_EQ(run_cli(run_args(refused, "--set effects.friction=true --set run.steps=100"), &output),
            2);
  EXPECT_NE(output.find("output.wall_power"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(refused / "run.h5"));
}
