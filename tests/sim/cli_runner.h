// Running the perigran executable from tests: a fresh scratch folder, and a command run with its
// stdout and stderr captured (exit status, as the shell sees it).
#pragma once
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace perigran::testing {

// temp/perigran-<prefix>-<name>-<pid>, removed if it exists.
inline std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("perigran-" + prefix + "-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// Runs `perigran ARGS` (in folder `cwd` when given); its stdout and stderr go to `output` when
// given.
inline int run_cli(const std::string& args, std::string* output = nullptr,
                   const std::string& cwd = {}) {
  const auto log = std::filesystem::temp_directory_path() /
                   ("perigran-cli-" + std::to_string(::getpid()) + ".txt");
  const int status = std::system(((cwd.empty() ? std::string() : "cd '" + cwd + "' && ") +
                                  PERIGRAN_EXECUTABLE + " " + args + " >" + log.string() + " 2>&1")
                                     .c_str());
  if (output) {
    std::ifstream in(log);
    output->assign(std::istreambuf_iterator<char>(in), {});
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace perigran::testing
