// perigran analyze on input it cannot read: a damaged or garbage sweep.h5 or ensemble.h5 is bad
// input (exit 2, the file named), as it is to perigran info; the file itself is accepted where the
// folder is.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "shell.h"

namespace fs = std::filesystem;
using perigran::analysis::testing::shell;

namespace {
const std::string kExe = PERIGRAN_EXECUTABLE;
const perigran::analysis::testing::ScratchRoot scratch("analyze-input-test");
} // namespace

TEST(AnalyzeInput, AGarbageStudyFileIsBadInputLikeInfoSaysIt) {
  for (const std::string name : {"sweep.h5", "ensemble.h5"}) {
    SCOPED_TRACE(name);
    const fs::path dir = scratch(name);
    fs::create_directories(dir);
    std::ofstream(dir / name) << "not an HDF5 file at all\n";
    std::string info, by_folder, by_file;
    EXPECT_EQ(shell(kExe + " info " + dir.string(), &info), 2) << info;
    EXPECT_EQ(shell(kExe + " analyze " + dir.string(), &by_folder), 2) << by_folder;
    EXPECT_NE(by_folder.find((dir / name).string()), std::string::npos) << by_folder;
    EXPECT_EQ(shell(kExe + " analyze " + (dir / name).string(), &by_file), 2) << by_file;
    EXPECT_EQ(by_file.find("holds neither"), std::string::npos) << by_file;
    EXPECT_NE(by_file.find((dir / name).string()), std::string::npos) << by_file;
  }
}

// The same ensemble with its --set flags in another order is the same ensemble: run again, it is
// adopted (nothing to do), not refused as another study.
TEST(StudyPlan, TheOrderOfDifferentSetKeysDoesNotMakeAnotherEnsemble) {
  const fs::path dir = scratch("set-order");
  const std::string scene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
  const std::string base = kExe + " ensemble " + scene + " --runs 1 --out " + dir.string();
  std::string first, again, other;
  ASSERT_EQ(shell(base + " --set run.steps=300 --set control.w=2.5", &first), 0) << first;
  EXPECT_EQ(shell(base + " --set control.w=2.5 --set run.steps=300", &again), 0) << again;
  EXPECT_NE(again.find("1 of 1 runs already finished"), std::string::npos) << again;
  // Another value is another ensemble, and the message calls it one.
  EXPECT_EQ(shell(base + " --set control.w=2.6 --set run.steps=300", &other), 2) << other;
  EXPECT_NE(other.find("holds a different ensemble"), std::string::npos) << other;
}

// A sweep file's grid: an unquoted dotted key is named with how to quote it; a value listed twice
// is refused (it would run the same point twice).
TEST(StudyPlan, AGridSaysHowToQuoteADottedKeyAndRefusesAValueTwice) {
  const fs::path dir = scratch("grid-messages");
  fs::create_directories(dir);
  const std::string scene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
  auto sweep = [&](const std::string& grid) {
    const fs::path path = dir / "sweep.toml";
    std::ofstream(path) << "scene = \"" << scene << "\"\n[grid]\n"
                        << grid << "\n[ensemble]\nruns = 1\n";
    std::string out;
    const int status =
        shell(kExe + " sweep " + path.string() + " --out " + (dir / "out").string(), &out);
    return std::make_pair(status, out);
  };
  const auto [unquoted, why] = sweep("control.w = [2.2, 2.4]");
  EXPECT_EQ(unquoted, 2) << why;
  EXPECT_NE(why.find("control.w: a key with a dot must be quoted"), std::string::npos) << why;
  EXPECT_NE(why.find("\"control.w\" = [...]"), std::string::npos) << why;
  const auto [twice, said] = sweep("\"control.w\" = [2.2, 2.4, 2.2]");
  EXPECT_EQ(twice, 2) << said;
  EXPECT_NE(said.find("2.2 is listed twice"), std::string::npos) << said;
}

// A run that was interrupted (or is still running) is analysed over the time it ran, and says
// so: its grid is not extended to run.steps as that of runs stopped jammed is.
TEST(AnalyzeInput, AnInterruptedRunIsAnalysedOverTheTimeItRan) {
  const fs::path dir = scratch("interrupted");
  const std::string scene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
  std::string out;
  ASSERT_EQ(shell(kExe + " run " + scene + " --out " + dir.string() +
                      " --set run.steps=4000 --halt-after 1000",
                  &out),
            130)
      << out;
  ASSERT_EQ(shell(kExe + " analyze " + dir.string(), &out), 0) << out;
  EXPECT_NE(out.find("t = 0 to 54.8\n"), std::string::npos) << out; // 1000 steps of dt = 0.0548
  EXPECT_NE(out.find("the run ends at t = 54.8, before the 401 rows run.steps plans"),
            std::string::npos)
      << out;
}

// A figure's file that cannot be written (no such folder; /proc takes no new files) is refused
// with exit 2 and the reason before PLplot opens it (PLplot printed "Can't open" ten times and
// ended the process with exit 1).
TEST(AnalyzeInput, AFigureThatCannotBeWrittenIsRefusedBeforeDrawing) {
  const fs::path dir = scratch("plot-paths");
  const std::string scene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
  std::string out;
  ASSERT_EQ(shell(kExe + " run " + scene + " --out " + dir.string() + " --set run.steps=200", &out),
            0)
      << out;
  for (const std::string& command :
       {" info " + dir.string() + " --plot ", " kymograph " + dir.string() + " --out "}) {
    for (const std::string& png :
         {(dir / "no-such-folder" / "x.png").string(), std::string("/proc/perigran-test.png")}) {
      EXPECT_EQ(shell(kExe + command + png, &out), 2) << command << png << "\n" << out;
      EXPECT_NE(out.find(png + ": "), std::string::npos) << out;
      EXPECT_EQ(out.find("Can't open"), std::string::npos) << out;
      EXPECT_EQ(out.find("PLPLOT ERROR"), std::string::npos) << out;
    }
  }
}
