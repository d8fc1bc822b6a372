// `perigran run SCENE --print-scene` prints the resolved scene as a scene file: for every example
// scene, what it prints loads back to the same scene (every key's value), and runs.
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
