// Replays the committed fuzz corpus through the ordinary (gcc, Release) build: every valid
// example must load, every broken_* one must be rejected with the input-error type, and nothing
// may throw anything else. The regression inputs the fuzzers found stay here
// (broken_unknown_type.vtp crashed VTK's reader before render/frame_reader.cpp checked the
// DataArray tags).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <typeinfo>

#include "analysis/sweep_plan.h"
#include "h5_readers.h"
#include "sim/scene/scene.h"
#ifdef PERIGRAN_HAVE_RENDER
#include "render/frame_reader.h"
#include "render/input_error.h"
#include "render/png_io.h"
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

TEST(FuzzCorpus, SweepsLoadOrAreRejectedWithSweepOrSceneError) {
  // Each input is a sweep file beside a valid scene.toml, as the harness (fuzz_sweep) lays it out.
  const fs::path dir =
      fs::temp_directory_path() / ("perigran-corpus-sweep-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(fs::path(PERIGRAN_SOURCE_DIR) / "examples/scenes/paper.toml", dir / "scene.toml",
                fs::copy_options::overwrite_existing);
  int valid = 0, broken = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus / "sweep")) {
    fs::copy_file(entry.path(), dir / "sweep.toml", fs::copy_options::overwrite_existing);
    auto load = [&] { return perigran::analysis::load_sweep_file((dir / "sweep.toml").string()); };
    if (is_broken(entry.path())) {
      ++broken;
      try {
        load();
        ADD_FAILURE() << entry.path() << " loaded";
      } catch (const perigran::analysis::SweepError&) {
      } catch (const perigran::SceneError&) {
      }
    } else {
      ++valid;
      EXPECT_NO_THROW(EXPECT_FALSE(load().points.empty())) << entry.path();
    }
  }
  EXPECT_GE(valid, 2);
  EXPECT_GE(broken, 6);
  fs::remove_all(dir);
}

TEST(FuzzCorpus, HdfFilesReadOrAreRejectedWithAReason) {
  // Each input is a program of edits to a real file (harness/h5_mutations.h); the readers the
  // commands use must read the result or throw std::runtime_error, never anything else.
  const fs::path templates = fs::path(PERIGRAN_SOURCE_DIR) / "tests/fuzz/templates";
  const fs::path dir =
      fs::temp_directory_path() / ("perigran-corpus-h5-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int valid = 0, damaged = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus / "h5")) {
    const std::string program = read_all(entry.path());
    const auto* data = reinterpret_cast<const std::uint8_t*>(program.data());
    const auto kind = perigran::fuzz::apply_program(
        templates, dir / perigran::fuzz::kH5Templates[program.empty() ? 0 : data[0] % 4], data,
        program.size());
    const bool expect_valid = entry.path().filename().string().rfind("valid_", 0) == 0;
    (expect_valid ? valid : damaged)++;
    try {
      perigran::fuzz::read_with_perigran(kind, templates, dir);
      EXPECT_FALSE(expect_valid && false);
    } catch (const std::runtime_error& e) {
      EXPECT_FALSE(expect_valid) << entry.path() << ": " << e.what();
      EXPECT_GT(std::string(e.what()).size(), 10u)
          << entry.path() << ": a message that says what is wrong";
    } catch (const std::exception& e) {
      ADD_FAILURE() << entry.path() << ": " << typeid(e).name() << ": " << e.what();
    }
  }
  EXPECT_EQ(valid, 4); // one untouched file of each kind reads
  EXPECT_GE(damaged, 6);
  fs::remove_all(dir);
}

#ifdef PERIGRAN_HAVE_RENDER
TEST(FuzzCorpus, PngsReadOrAreRejectedWithInputError) {
  int valid = 0, broken = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus / "png")) {
    if (is_broken(entry.path())) {
      ++broken;
      EXPECT_THROW(perigran::render::read_png(entry.path()), perigran::render::InputError)
          << entry.path();
    } else {
      ++valid;
      EXPECT_NO_THROW(EXPECT_GT(perigran::render::read_png(entry.path()).width, 0)) << entry.path();
    }
  }
  EXPECT_GE(valid, 2);
  EXPECT_GE(broken, 5);
}
#endif
