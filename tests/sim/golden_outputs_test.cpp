// The outputs of the runs in golden_outputs/cases.txt must be byte for byte what the build before
// issue 10's redesign wrote (golden_outputs/outputs.sha256, from make_hashes.sh): refactoring the
// engine may not change a bit of run.h5 or of the frames. The runs start from a copy of the paper's
// scene in a scratch folder, by a relative path, so no absolute path enters run.h5.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.h"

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

TEST(GoldenOutputs, RunFilesAndFramesAreByteIdenticalToTheBuildBeforeTheRedesign) {
  const fs::path dir = fresh_dir("golden", "outputs");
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
    ++runs;
  }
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
