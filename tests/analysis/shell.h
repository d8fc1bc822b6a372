// For the analysis tests: a scratch root removed when the test program ends, and a shell command
// run with its stdout and stderr captured.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace perigran::analysis::testing {

// temp/perigran-<name>-<pid>/…, one root per test program, removed at exit.
class ScratchRoot {
public:
  explicit ScratchRoot(const std::string& name)
      : root_(std::filesystem::temp_directory_path() /
              ("perigran-" + name + "-" + std::to_string(::getpid()))) {}
  ~ScratchRoot() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  // root/name, removed if it exists, its parent created.
  std::filesystem::path operator()(const std::string& name) const {
    const auto p = root_ / name;
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p.parent_path());
    return p;
  }

private:
  std::filesystem::path root_;
};

// Runs a shell command; returns its exit status and its stderr+stdout in `output`.
inline int shell(const std::string& command, std::string* output = nullptr) {
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("perigran-analysis-cmd-" + std::to_string(::getpid())))
                              .string();
  const int raw = std::system((command + " >" + log + " 2>&1").c_str());
  if (output) {
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    *output = s.str();
  }
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128;
}

} // namespace perigran::analysis::testing
