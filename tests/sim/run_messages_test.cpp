// What perigran run and bench say and accept. `--print-scene` prints the resolved scene as a scene
// file: for every example scene, what it prints loads back to the same scene (every key's value),
// and runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.h"
#include "sim/scene/scene.h"

namespace fs = std::filesystem;
using perigran::testing::fresh_dir;
using perigran::testing::run_cli;

TEST(PrintScene, WhatItPrintsLoadsBackToTheSameSceneAndRuns) {
  int scenes = 0;
  for (const auto& entry :
       fs::directory_iterator(fs::path(PERIGRAN_SOURCE_DIR) / "examples/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++scenes;
    const fs::path dir = fresh_dir("print-scene", entry.path().stem().string());
    fs::create_directories(dir);
    std::string printed;
    const fs::path log = dir / "printed.toml";
    ASSERT_EQ(std::system(("'" + std::string(PERIGRAN_EXECUTABLE) + "' run '" +
                           entry.path().string() + "' --print-scene > '" + log.string() + "'")
                              .c_str()),
              0);
    const perigran::Scene original = perigran::load_scene_file(entry.path().string());
    perigran::Scene again;
    ASSERT_NO_THROW(again = perigran::load_scene_file(log.string()));
    auto a = original.resolved(), b = again.resolved();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (a[k].first == "source") continue; // the file it was read from
      EXPECT_EQ(a[k], b[k]);
    }
    std::string output;
    EXPECT_EQ(run_cli("run '" + log.string() + "' --out '" + (dir / "run").string() +
                          "' --set run.steps=20",
                      &output),
              0)
        << output;
    fs::remove_all(dir);
  }
  EXPECT_GE(scenes, 2);
}

// A short run of a scene whose frames start later says so once, with its numbers in their
// shortest form and what to set.
TEST(PrintScene, AShortRunSaysOnceThatItWritesNoFrames) {
  const fs::path dir = fresh_dir("print-scene", "short");
  std::string output;
  ASSERT_EQ(run_cli("run '" + std::string(PERIGRAN_SOURCE_DIR) +
                        "/examples/scenes/paper.toml' --out '" + dir.string() +
                        "' --set run.steps=100",
                    &output),
            0)
      << output;
  const auto first = output.find("writes no frames");
  ASSERT_NE(first, std::string::npos) << output;
  EXPECT_EQ(output.find("writes no frames", first + 1), std::string::npos) << output;
  EXPECT_NE(output.find("output.frames_from = 1074 "), std::string::npos) << output;
  EXPECT_NE(output.find("t = 5.48,"), std::string::npos) << output;
  EXPECT_EQ(output.find(".000000"), std::string::npos) << output;
  fs::remove_all(dir);
}

// --halt-after is for tests: accepted, not shown in run --help.
TEST(RunHelp, ShowsNoOptionMeantForTests) {
  std::string help;
  ASSERT_EQ(run_cli("run --help", &help), 0);
  EXPECT_NE(help.find("--resume"), std::string::npos) << help;
  EXPECT_EQ(help.find("--halt-after"), std::string::npos) << help;
}

// bench's default scene is found from any folder, not only the repository's root.
TEST(Bench, RunsItsDefaultSceneFromAnyFolder) {
  const fs::path dir = fresh_dir("bench", "elsewhere");
  fs::create_directories(dir);
  std::string output;
  EXPECT_EQ(run_cli("bench --steps 200 --outputs-off-only --later-from 0", &output, dir.string()),
            0)
      << output;
  EXPECT_NE(output.find("steps/s"), std::string::npos) << output;
  fs::remove_all(dir);
}

// A misspelt scene key is named with the nearest known one, in a file and in --set; a boolean key
// takes true or false, not 1.
TEST(SceneKeys, AMisspeltKeyGetsADidYouMeanAndABooleanTakesOnlyABoolean) {
  try {
    perigran::load_scene_string("[control]\nstrainrate = 0.2\n", {}, "s.toml");
    ADD_FAILURE() << "a misspelt key was accepted";
  } catch (const perigran::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'control.strain_rate'?"), std::string::npos)
        << e.what();
  }
  try {
    perigran::load_scene_string("", {"run.stpes=10"}, "s.toml");
    ADD_FAILURE() << "a misspelt --set key was accepted";
  } catch (const perigran::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'run.steps'?"), std::string::npos)
        << e.what();
  }
  for (const std::string value : {"1", "0", "\"yes\""}) {
    SCOPED_TRACE(value);
    EXPECT_THROW(perigran::load_scene_string("[effects]\nfriction = " + value + "\n", {}, "s.toml"),
                 perigran::SceneError);
  }
  EXPECT_TRUE(
      perigran::load_scene_string("[effects]\nfriction = true\n", {}, "s.toml").effects.friction);
}
