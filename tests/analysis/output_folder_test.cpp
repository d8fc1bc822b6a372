// The --out contract of every writing command (docs/outputs.md, "Output folders"): a path that is
// not a folder, a folder holding someone else's files, another study's folder and a folder that
// cannot be created are refused with exit 2 and a message naming the path; the command's own
// resumable work resumes; --force replaces the command's own outputs and leaves foreign files
// alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "shell.h"

namespace fs = std::filesystem;

namespace {

const std::string kExe = PERIGRAN_EXECUTABLE;
const std::string kScene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
// A few hundred steps of a small tube: the contract, not the physics, is under test.
const std::string kTiny = " --set tube.length=20 --set control.N=80 --set run.steps=200 ";

const perigran::analysis::testing::ScratchRoot scratch("out-contract");
using perigran::analysis::testing::shell;

fs::path with_foreign_file(const std::string& name) {
  const fs::path dir = scratch(name);
  fs::create_directories(dir);
  std::ofstream(dir / "notes.txt") << "someone else's";
  return dir;
}

} // namespace

TEST(OutputFolder, EveryCommandRefusesAFileAndAnUncreatableFolder) {
  const fs::path file = scratch("a-file");
  std::ofstream(file) << "x";
  for (const std::string& command :
       std::vector<std::string>{"run " + kScene + kTiny, "ensemble " + kScene + " --runs 1" + kTiny,
                                "export-lammps " + kScene, "accuracy --tiny"}) {
    std::string out;
    EXPECT_EQ(shell(kExe + " " + command + " --out " + file.string(), &out), 2) << command;
    EXPECT_NE(out.find("--out " + file.string() + ": exists and is not a folder"),
              std::string::npos)
        << out;
    EXPECT_EQ(out.find("filesystem error"), std::string::npos) << out; // no raw library words
    EXPECT_EQ(shell(kExe + " " + command + " --out " + file.string() + "/sub", &out), 2) << command;
    EXPECT_NE(out.find("cannot create the folder: Not a directory"), std::string::npos) << out;
  }
}

TEST(OutputFolder, ForeignFilesNeedForceAndAreLeftAlone) {
  for (const std::string& command :
       std::vector<std::string>{"run " + kScene + kTiny, "ensemble " + kScene + " --runs 1" + kTiny,
                                "export-lammps " + kScene}) {
    const fs::path dir = with_foreign_file("foreign");
    std::string out;
    EXPECT_EQ(shell(kExe + " " + command + " --out " + dir.string(), &out), 2) << command;
    EXPECT_NE(out.find("holds 1 entry that perigran"), std::string::npos) << out;
    EXPECT_NE(out.find("(notes.txt)"), std::string::npos) << out;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << command;
    EXPECT_EQ(shell(kExe + " " + command + " --out " + dir.string() + " --force", &out), 0) << out;
    EXPECT_TRUE(fs::exists(dir / "notes.txt"));
    EXPECT_GT(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << command;
  }
}

TEST(OutputFolder, EnsembleAndSweepResumeTheirOwnWorkAndRefuseAnothers) {
  std::string out;
  // A finished run's folder is not an ensemble's.
  const fs::path run = scratch("a-run");
  ASSERT_EQ(shell(kExe + " run " + kScene + kTiny + " --out " + run.string()), 0);
  EXPECT_EQ(
      shell(kExe + " ensemble " + kScene + " --runs 1" + kTiny + " --out " + run.string(), &out),
      2);
  EXPECT_NE(out.find("did not write (checkpoint.h5, frames"), std::string::npos) << out;
  const fs::path sweep_file = scratch("defs") / "sweep.toml";
  fs::create_directories(sweep_file.parent_path());
  std::ofstream(sweep_file) << "scene = \"" << kScene << "\"\n[grid]\n\"control.w\" = [2.0]\n"
                            << "[ensemble]\nruns = 1\n[set]\n\"tube.length\" = 20.0\n"
                            << "\"control.N\" = 80\n\"run.steps\" = 200\n";
  EXPECT_EQ(shell(kExe + " sweep " + sweep_file.string() + " --out " + run.string(), &out), 2);
  EXPECT_NE(out.find("perigran sweep did not write"), std::string::npos) << out;

  // The same ensemble resumes; another one is refused, and replaced with --force.
  const fs::path ens = scratch("ens");
  const std::string ensemble =
      kExe + " ensemble " + kScene + " --runs 1" + kTiny + " --out " + ens.string();
  ASSERT_EQ(shell(ensemble), 0);
  EXPECT_EQ(shell(ensemble, &out), 0);
  EXPECT_NE(out.find("1 of 1 runs already finished"), std::string::npos) << out;
  EXPECT_EQ(shell(ensemble + " --set control.w=2.1", &out), 2);
  EXPECT_NE(out.find("holds a different ensemble"), std::string::npos) << out;
  // A sweep into an ensemble's folder is told what the folder holds.
  EXPECT_EQ(shell(kExe + " sweep " + sweep_file.string() + " --out " + ens.string(), &out), 2);
  EXPECT_NE(out.find("holds an ensemble (plan.txt fingerprint"), std::string::npos) << out;
  EXPECT_NE(out.find("--force"), std::string::npos) << out;
  EXPECT_EQ(shell(ensemble + " --set control.w=2.1 --force", &out), 0) << out;
  EXPECT_NE(out.find("replacing the earlier study"), std::string::npos) << out;
  std::ifstream plan(ens / "plan.txt");
  const std::string text((std::istreambuf_iterator<char>(plan)), {});
  EXPECT_NE(text.find("control.w=2.1"), std::string::npos) << text;
}

// What perigran kymograph and perigran paraview wrote into a run's folder was made from that run:
// run --force removes them with it and says so; a foreign file stays.
TEST(OutputFolder, RunForceRemovesWhatWasMadeFromTheEarlierRun) {
  const fs::path dir = scratch("derived");
  std::string out;
  ASSERT_EQ(
      shell(kExe + " run " + kScene + kTiny + " --set output.frame_every=100 --out " + dir.string(),
            &out),
      0)
      << out;
  ASSERT_EQ(shell(kExe + " paraview " + dir.string(), &out), 0) << out;
  std::ofstream(dir / "kymograph.png") << "made from the earlier run";
  std::ofstream(dir / "notes.txt") << "someone else's";
  EXPECT_EQ(shell(kExe + " run " + kScene + kTiny + " --out " + dir.string() + " --force", &out), 0)
      << out;
  EXPECT_NE(out.find("removed kymograph.png and view.py, made from the earlier run"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir / "kymograph.png"));
  EXPECT_FALSE(fs::exists(dir / "view.py"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir / "run.h5"));
}
