// Replays the committed fuzz corpus through the ordinary (gcc, Release) build: every valid
// example must load, every broken_* one must be rejected with the input-error type, and nothing
// may throw anything else. The regression inputs the fuzzers found stay here
// (broken_unknown_type.vtp crashed VTK's reader before render/frame_reader.cpp checked the
// DataArray tags).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/scene/scene.h"
#ifdef PERIGRAN_HAVE_RENDER
#include "render/frame_reader.h"
#include "render/input_error.h"
#endif

namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = fs::path(PERIGRAN_SOURCE_DIR) / "tests/fuzz/corpus";

std::string read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

bool is_broken(const fs::path& file) {
  return file.filename().string().rfind("broken_", 0) == 0;
}

} // namespace

TEST(FuzzCorpus, ScenesLoadOrAreRejectedWithSceneError) {
  int valid = 0, broken = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus / "scene")) {
    const std::string input = read_all(entry.path());
    // The harness's format: TOML, then optionally "%%" and one override per line.
    std::string text = input;
    std::vector<std::string> overrides;
    if (const auto split = input.find("\n%%\n"); split != std::string::npos) {
      text = input.substr(0, split);
      std::istringstream lines(input.substr(split + 4));
      for (std::string line; std::getline(lines, line);)
        if (!line.empty()) overrides.push_back(line);
    }
    if (is_broken(entry.path())) {
      ++broken;
      EXPECT_THROW(perigran::load_scene_string(text, overrides, entry.path().string()),
                   perigran::SceneError)
          << entry.path();
    } else {
      ++valid;
      EXPECT_NO_THROW({
        const perigran::Scene scene =
            perigran::load_scene_string(text, overrides, entry.path().string());
        const perigran::Scene again =
            perigran::load_scene_string(scene.to_toml(), {}, "round trip");
        EXPECT_EQ(again.resolved(), scene.resolved()) << entry.path();
      }) << entry.path();
    }
  }
  EXPECT_GE(valid, 4);
  EXPECT_GE(broken, 8);
}

#ifdef PERIGRAN_HAVE_RENDER
TEST(FuzzCorpus, FramesReadOrAreRejectedWithInputError) {
  using perigran::render::InputError;
  int valid = 0, broken = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus / "frame")) {
    const fs::path file = entry.path();
    const bool collection = file.extension() == ".pvd";
    auto read = [&] {
      if (collection)
        return static_cast<std::size_t>(perigran::render::read_collection(file).size());
      return perigran::render::read_sphere_file(file).size();
    };
    if (is_broken(file)) {
      ++broken;
      EXPECT_THROW(read(), InputError) << file;
    } else {
      ++valid;
      std::size_t count = 0;
      EXPECT_NO_THROW(count = read()) << file;
      EXPECT_GT(count, 0u) << file;
    }
  }
  EXPECT_GE(valid, 3);
  EXPECT_GE(broken, 6);
}
#endif
