// The ParaView script perigran paraview writes (render/paraview_view.py, embedded at build time):
// every field filled, the wall in render's colour, valid Python.
#include "render/colour.h"
#include "render/paraview_view.h"
#include "tests/probe.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

using namespace perigran::render;
namespace fs = std::filesystem;

TEST(ParaviewScript, FillsEveryFieldFromTheRun) {
  ParaviewViewSettings settings;
  settings.tube_length = "20";
  settings.wave_speed = "0.5";
  settings.wall = "smooth";
  const std::string script = paraview_view_script(settings);
  EXPECT_EQ(script.find('@'), std::string::npos) << "an unfilled @FIELD@ is left";
  EXPECT_NE(script.find("TUBE_LENGTH = 20 "), std::string::npos);
  EXPECT_NE(script.find("WAVE_SPEED = 0.5 "), std::string::npos);
  EXPECT_NE(script.find("WALL = \"smooth\""), std::string::npos);
  // The colour perigran render draws the wall in (kWallGreen), not a grey of the script's own.
  EXPECT_NE(script.find("WALL_RGB = [0.62, 0.88, 0.55]"), std::string::npos);
  EXPECT_FLOAT_EQ(kWallGreen.r, 0.62f);
  EXPECT_FLOAT_EQ(kWallGreen.g, 0.88f);
  EXPECT_FLOAT_EQ(kWallGreen.b, 0.55f);
  EXPECT_NE(script.find("DiffuseColor = WALL_RGB"), std::string::npos);
  // Colours by u = -v_z, the sign of J and of render --color-by u.
  EXPECT_NE(script.find("along.Function = \"-velocity_Z\""), std::string::npos);
}

TEST(ParaviewScript, IsValidPython) {
  if (const std::string why = perigran::testing::python_unusable("/usr/bin/python3", "ast");
      !why.empty())
    GTEST_SKIP() << why;
  const fs::path file = fs::temp_directory_path() /
                        ("perigran_paraview_script_" + std::to_string(::getpid()) + ".py");
  { std::ofstream(file) << paraview_view_script({}); }
  const std::string command = "/usr/bin/python3 -c \"import ast, sys; "
                              "ast.parse(open(sys.argv[1]).read())\" " +
                              file.string();
  EXPECT_EQ(std::system(command.c_str()), 0) << file;
  fs::remove(file);
}
