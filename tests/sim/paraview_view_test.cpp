// perigran paraview DIR writes DIR/view.py. Without ParaView (on Debian 12 python3-paraview and
// libvtk9-dev exclude each other) the test checks that the script is valid Python holding the
// settings the README used to list by hand; where pvbatch works (PATH, or PERIGRAN_PVBATCH, run
// under xvfb-run when that works; tests/probe.h runs a tiny render with it first) it renders a
// screenshot and checks that it shows something. A pvbatch that is there but cannot render (one
// that cannot import paraview.simple) skips the test with the probe's reason.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.h"
#include "test_scenes.h"
#include "tests/probe.h"

namespace fs = std::filesystem;
using perigran::testing::run_cli;
using perigran::testing::shell_quoted;

namespace {
std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string pvbatch() {
  if (const char* e = std::getenv("PERIGRAN_PVBATCH")) return e;
  return "pvbatch";
}
} // namespace

TEST(ParaviewView, WritesAScriptThatOpensTheFramesAsRenderShowsThem) {
  const fs::path dir = perigran::testing::fresh_dir("paraview", "run");
  ASSERT_EQ(
      run_cli("run " + perigran::testing::paper_scene_path() + " --out " + dir.string() +
              " --set run.steps=100 --set output.frames_per_period=12 --set output.frames_from=0"),
      0);
  std::string out;
  ASSERT_EQ(run_cli("paraview " + dir.string(), &out), 0) << out;
  const fs::path script = dir / "view.py";
  ASSERT_TRUE(fs::exists(script));
  const std::string text = read_text(script);
  for (const char* setting :
       {"\"particles.pvd\"", "\"wall.pvd\"", "SetRepresentationType(\"Point Gaussian\")",
        "ShaderPreset = \"Sphere\"", "ScaleByArray = 1", "SetScaleArray = [\"POINTS\", \"radius\"]",
        "UseScaleFunction = 0", "Function = \"-velocity_Z\"", "ClipType = \"Plane\"",
        "CameraViewUp = [0.0, 0.0, -1.0]", "TUBE_LENGTH = 50", "WAVE_SPEED = 1.83",
        "WALL = \"lattice\"", "--screenshot", "--time"})
    EXPECT_NE(text.find(setting), std::string::npos) << setting;

  if (const std::string why = perigran::testing::python_unusable("/usr/bin/python3", "py_compile");
      !why.empty()) {
    fs::remove_all(dir);
    GTEST_SKIP() << why << "; the script was checked as text only";
  }
  EXPECT_EQ(
      std::system(("/usr/bin/python3 -m py_compile " + shell_quoted(script.string())).c_str()), 0);

  const std::string launcher = perigran::testing::xvfb_run_unusable().empty() ? "xvfb-run -a " : "";
  const std::string pv = pvbatch();
  if (const std::string why = perigran::testing::pvbatch_unusable(pv, launcher); !why.empty()) {
    fs::remove_all(dir);
    GTEST_SKIP() << why << "; the script was checked as text only";
  }
  const fs::path png = dir / "view.png";
  const std::string command = launcher + shell_quoted(pv) + " " + script.string() +
                              " --screenshot " + png.string() + " --size 400x400 >" +
                              (dir / "pvbatch.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_text(dir / "pvbatch.log");
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 5000u) << "more than a blank picture";
  fs::remove_all(dir);
}

TEST(ParaviewView, ARunWithoutFramesIsRefusedWithWhatToSet) {
  const fs::path dir = perigran::testing::fresh_dir("paraview", "no-frames");
  ASSERT_EQ(run_cli("run " + perigran::testing::paper_scene_path() + " --out " + dir.string() +
                    " --set run.steps=10 --set output.frame_every=0"),
            0);
  std::string out;
  EXPECT_EQ(run_cli("paraview " + dir.string(), &out), 2);
  EXPECT_NE(out.find("no particles.pvd"), std::string::npos) << out;
  EXPECT_NE(out.find("output.frames_per_period"), std::string::npos) << out;
  // Frames scheduled, but none before the run ended.
  const fs::path late = perigran::testing::fresh_dir("paraview", "frames-too-late");
  ASSERT_EQ(run_cli("run " + perigran::testing::paper_scene_path() + " --out " + late.string() +
                    " --set run.steps=10"),
            0);
  EXPECT_EQ(run_cli("paraview " + late.string(), &out), 2);
  EXPECT_NE(out.find("lists no frames"), std::string::npos) << out;
  fs::remove_all(late);
  fs::remove_all(dir);
}
