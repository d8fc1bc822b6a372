// perigran export-lammps: data.lammps holds the spheres as perigran placed them and the wall at
// t = 0 on r(0; z) = (a + d/2) + b sin(2π z/λ); in.lammps moves the wall by that law, with
// mass-independent damping (η, not η·m_eff); scenes with effects LAMMPS's input would not carry are
// refused with exit 2. (The LAMMPS run itself is examples/lammps/compare.sh, not part of ctest.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_runner.h"
#include "sim/run/simulation.h"
#include "test_scenes.h"

namespace fs = std::filesystem;
using namespace perigran;

namespace {

using perigran::testing::run_cli;
} // namespace

TEST(ExportLammps, DataHoldsThePlacedSpheresAndTheWallAtTimeZero) {
  const fs::path dir =
      fs::temp_directory_path() / ("perigran-export-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string out;
  ASSERT_EQ(run_cli("export-lammps " + perigran::testing::paper_scene_path() + " --out " +
                        dir.string() + " --set control.w=2.6",
                    &out),
            0)
      << out;
  const Scene scene = perigran::testing::paper_scene({"control.w=2.6"});
  const Simulation sim(scene); // the same placement (same seed)
  std::ifstream data(dir / "data.lammps");
  std::string line;
  std::int64_t atoms = 0, mobile = 0, wall = 0;
  double worst_mobile = 0, worst_wall = 0;
  bool in_atoms = false;
  while (std::getline(data, line)) {
    if (line.find(" atoms") != std::string::npos && !in_atoms) atoms = std::stoll(line);
    if (line.rfind("Atoms", 0) == 0) {
      in_atoms = true;
      continue;
    }
    if (line.rfind("Velocities", 0) == 0) break;
    if (!in_atoms || line.empty()) continue;
    std::istringstream fields(line);
    std::int64_t id, type;
    double diameter, density, x, y, z;
    fields >> id >> type >> diameter >> density >> x >> y >> z;
    EXPECT_DOUBLE_EQ(diameter, 1.0);
    EXPECT_NEAR(density * M_PI / 6, 1.0, 1e-12); // unit mass
    if (type == 1) {
      const auto i = id - 1;
      const double L = scene.tube.length;
      const double dz = std::remainder(z - sim.state().position(2, i), L);
      worst_mobile = std::max({worst_mobile, std::abs(x - sim.state().position(0, i)),
                               std::abs(y - sim.state().position(1, i)), std::abs(dz)});
      ++mobile;
    } else {
      const double r = std::hypot(x, y);
      const double expected =
          scene.tube.a + 0.5 + scene.derived.b * std::sin(2 * M_PI * z / scene.tube.wavelength);
      worst_wall = std::max(worst_wall, std::abs(r - expected));
      ++wall;
    }
  }
  EXPECT_EQ(mobile, scene.derived.N);
  EXPECT_EQ(wall, scene.derived.N_wall);
  EXPECT_EQ(atoms, mobile + wall);
  EXPECT_LT(worst_mobile, 1e-12);
  EXPECT_LT(worst_wall, 1e-12);
  std::ifstream in(dir / "in.lammps");
  const std::string input((std::istreambuf_iterator<char>(in)), {});
  for (const char* needed :
       {"damping velocity", "tangential linear_nohistory 0.0 0.0", "boundary f f p",
        "fix wallmove wall move variable v_dx v_dy v_zero v_vx v_vy v_zero", "timestep 0.0548",
        "run 20000", "exclude type 2 2", "file flux.txt"})
    EXPECT_NE(input.find(needed), std::string::npos) << needed;
  // A second export into the same folder needs --force.
  EXPECT_EQ(
      run_cli("export-lammps " + perigran::testing::paper_scene_path() + " --out " + dir.string(),
              &out),
      2);
  EXPECT_NE(out.find("--force"), std::string::npos) << out;
  fs::remove_all(dir);
}

TEST(ExportLammps, EffectsLammpsWouldNotCarryAreRefused) {
  std::string out;
  const std::string dir =
      (fs::temp_directory_path() / ("perigran-export-bad-" + std::to_string(::getpid()))).string();
  EXPECT_EQ(run_cli("export-lammps " + perigran::testing::paper_scene_path() + " --out " + dir +
                        " --set effects.wall=smooth --set effects.friction=true",
                    &out),
            2);
  EXPECT_NE(out.find("effects.wall = \"smooth\""), std::string::npos) << out;
  EXPECT_NE(out.find("effects.friction = true"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "in.lammps"));
  // Not translatable either: the other wall dashpot, and a wave at rest (J~ = 0).
  EXPECT_EQ(run_cli("export-lammps " + perigran::testing::paper_scene_path() + " --out " + dir +
                        " --set contact.wall_damping=sphere --set control.strain_rate=0 --set "
                        "output.frames_per_period=0",
                    &out),
            2);
  EXPECT_NE(out.find("contact.wall_damping = \"sphere\""), std::string::npos) << out;
  EXPECT_NE(out.find("control.strain_rate = 0"), std::string::npos) << out;
  // What LAMMPS does its own way is said: the integrator, and a stop_when that is not exported.
  EXPECT_EQ(run_cli("export-lammps " + perigran::testing::paper_scene_path() + " --out " + dir +
                        " --set run.stop_when=jammed",
                    &out),
            0)
      << out;
  EXPECT_NE(out.find("LAMMPS integrates with velocity Verlet"), std::string::npos) << out;
  EXPECT_NE(out.find("run.stop_when is not exported"), std::string::npos) << out;
  fs::remove_all(dir);
}
