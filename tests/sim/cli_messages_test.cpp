// Messages that point the right way: a mistyped command is named with the nearest command,
// --version says which commit and build it is, collect does not double its prefix.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
int run_cli(const std::string& args, std::string* output) {
  const fs::path log =
      fs::temp_directory_path() / ("perigran-msg-" + std::to_string(::getpid()) + ".txt");
  const int status = std::system(
      (std::string(PERIGRAN_EXECUTABLE) + " " + args + " >" + log.string() + " 2>&1").c_str());
  std::ifstream in(log);
  output->assign(std::istreambuf_iterator<char>(in), {});
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
} // namespace

TEST(CliMessages, AMistypedCommandIsNamedWithTheNearestOne) {
  std::string out;
  EXPECT_EQ(run_cli("rnu", &out), 2);
  EXPECT_NE(out.find("unknown command 'rnu'; did you mean 'run'?"), std::string::npos) << out;
  EXPECT_EQ(run_cli("analyse /tmp", &out), 2);
  EXPECT_NE(out.find("did you mean 'analyze'?"), std::string::npos) << out;
  EXPECT_EQ(run_cli("frobnicate", &out), 2);
  EXPECT_EQ(out.find("did you mean"), std::string::npos) << out; // nothing near: no guess
  EXPECT_NE(out.find("commands: run"), std::string::npos) << out;
}

TEST(CliMessages, VersionNamesTheCommitAndTheBuildType) {
  std::string out;
  EXPECT_EQ(run_cli("--version", &out), 0);
  EXPECT_NE(out.find("0.1.0 (commit "), std::string::npos) << out;
  EXPECT_NE(out.find(" build)"), std::string::npos) << out;
}

TEST(CliMessages, CollectSaysPerigranOnce) {
  std::string out;
  const fs::path empty =
      fs::temp_directory_path() / ("perigran-collect-empty-" + std::to_string(::getpid()));
  fs::create_directories(empty);
  EXPECT_EQ(run_cli("collect " + empty.string(), &out), 2);
  EXPECT_NE(out.find("not a sweep directory"), std::string::npos) << out;
  EXPECT_EQ(out.find("perigran: perigran:"), std::string::npos) << out;
  fs::remove_all(empty);
}
