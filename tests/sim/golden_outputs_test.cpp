// The outputs of the runs in golden_outputs/cases.txt must be byte for byte what the build before
// issue 10's redesign wrote (golden_outputs/outputs.sha256, from make_hashes.sh): refactoring the
// engine may not change a bit of run.h5 or of the frames. The runs start from a copy of the paper's
// scene in a scratch folder, by a relative path, so no absolute path enters run.h5.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "sim/simd/vector_target.h"

namespace fs = std::filesystem;
using perigran::testing::fresh_dir;
using perigran::testing::run_cli;

namespace {

const fs::path kGolden = fs::path(PERIGRAN_SOURCE_DIR) / "tests/sim/golden_outputs";

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

} // namespace

// Every run is made once for each vector target of the build that this CPU runs
// (PERIGRAN_VECTOR_TARGET; one in a native build, up to five in a portable one): the passes do the
// scalar code's operations lane by lane, so every target writes the same bytes.
TEST(GoldenOutputs, RunFilesAndFramesAreByteIdenticalToTheBuildBeforeTheRedesign) {
  const std::vector<std::string> targets = perigran::simd::available_vector_targets();
  ASSERT_FALSE(targets.empty());
  for (const std::string& target : targets) {
    SCOPED_TRACE("vector target " + target);
    ::setenv("PERIGRAN_VECTOR_TARGET", target.c_str(), 1);
    const fs::path dir = fresh_dir("golden", "outputs-" + target);
    fs::create_directories(dir);
    fs::copy_file(fs::path(PERIGRAN_SOURCE_DIR) / "examples/scenes/paper.toml", dir / "paper.toml");
    std::ifstream cases(kGolden / "cases.txt");
    std::string line;
    int runs = 0;
    while (std::getline(cases, line)) {
      if (trim(line).empty() || trim(line)[0] == '#') continue;
      const auto bar1 = line.find('|'), bar2 = line.find('|', bar1 + 1);
      ASSERT_NE(bar2, std::string::npos) << line;
      const std::string name = trim(line.substr(0, bar1));
      std::string output;
      ASSERT_EQ(run_cli("run paper.toml --out " + name + " " + line.substr(bar2 + 1), &output,
                        dir.string()),
                0)
          << output;
      // The run says which target it was held to (so the loop compares what it claims to).
      EXPECT_NE(output.find("the vector passes run on " + target), std::string::npos) << output;
      ++runs;
    }
    ::unsetenv("PERIGRAN_VECTOR_TARGET");
    ASSERT_EQ(runs, 3);
    // sha256sum -c names every file that differs (or is missing) and fails.
    const std::string check = "cd '" + dir.string() + "' && sha256sum -c --quiet '" +
                              (kGolden / "outputs.sha256").string() + "' >check.txt 2>&1";
    const int status = std::system(check.c_str());
    std::ifstream in(dir / "check.txt");
    std::stringstream report;
    report << in.rdbuf();
    EXPECT_EQ(status, 0) << report.str();
    fs::remove_all(dir);
  }
}

// A target the CPU cannot run, or a name that is none, is refused with the names that would do.
TEST(GoldenOutputs, AnUnknownVectorTargetIsRefusedWithTheAvailableOnes) {
  const fs::path dir = fresh_dir("golden", "bad-target");
  fs::create_directories(dir);
  fs::copy_file(fs::path(PERIGRAN_SOURCE_DIR) / "examples/scenes/paper.toml", dir / "paper.toml");
  ::setenv("PERIGRAN_VECTOR_TARGET", "AVX9", 1);
  std::string output;
  const int status = run_cli("run paper.toml --out r --set run.steps=10", &output, dir.string());
  ::unsetenv("PERIGRAN_VECTOR_TARGET");
  EXPECT_NE(status, 0) << output;
  EXPECT_NE(output.find("PERIGRAN_VECTOR_TARGET = AVX9"), std::string::npos) << output;
  EXPECT_NE(output.find(perigran::simd::available_vector_targets().front()), std::string::npos)
      << output;
  fs::remove_all(dir);
}
