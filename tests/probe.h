// Tests that use a program from outside perigran (pvbatch, xvfb-run, ffprobe, ffmpeg, mpirun,
// python3) probe it before they trust it: being on PATH is not enough (Debian 12's paraview
// without python3-paraview has a pvbatch that cannot import paraview.simple). A probe runs a
// minimal real job of the program, bounded by `timeout 60`, once per process; a test goes on only
// when it worked and otherwise skips with the reason:
//
//   if (const std::string why = perigran::testing::ffprobe_unusable(); !why.empty())
//     GTEST_SKIP() << why;
#pragma once
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace perigran::testing {

// `text` in single quotes for sh.
inline std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Why `program` cannot be used here, or "" when it can: `program` (a name looked up on PATH, or a
// path) must exist and `probe` (a shell command) must exit with status 0 within 60 s (then it is
// killed). The reason names the program, the probe, its exit status and the first and last lines
// of its output, and ends with `hint` (what to install). Each probe runs once per process: the
// verdict is kept.
inline std::string unusable(const std::string& program, const std::string& probe,
                            const std::string& hint = {}) {
  static std::map<std::string, std::string> verdicts;
  const std::string key = program + '\n' + probe;
  if (const auto known = verdicts.find(key); known != verdicts.end()) return known->second;
  const std::string advice = hint.empty() ? std::string() : " (" + hint + ")";
  std::string reason;
  if (std::system(("command -v " + shell_quoted(program) + " >/dev/null 2>&1").c_str()) != 0) {
    reason = program + " is not installed" + advice;
  } else {
    const std::filesystem::path log =
        std::filesystem::temp_directory_path() / ("perigran-probe-" + std::to_string(::getpid()) +
                                                  "-" + std::to_string(verdicts.size()) + ".log");
    const int raw = std::system(("timeout -k 10 60 sh -c " + shell_quoted(probe) + " </dev/null >" +
                                 shell_quoted(log.string()) + " 2>&1")
                                    .c_str());
    const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    // The output's first and last lines that hold a letter (not rules of dashes): Python's
    // traceback says what failed last, OpenMPI's messages first.
    std::string first, last;
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);)
      for (const char c : line)
        if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z')) {
          (first.empty() ? first : last) = line.substr(0, 200);
          break;
        }
    in.close();
    const std::string output = last.empty() ? first : first + " … " + last;
    std::error_code ignored;
    std::filesystem::remove(log, ignored);
    if (status == 124) // timeout's status when it stopped the probe
      reason = program + " does not work here: `" + probe + "` did not finish within 60 s" + advice;
    else if (status != 0)
      reason = program + " does not work here: `" + probe + "` exited with status " +
               std::to_string(status) + (output.empty() ? std::string() : ": " + output) + advice;
  }
  return verdicts[key] = reason;
}

// ffprobe prints its version (it runs and finds its libraries).
inline std::string ffprobe_unusable() {
  return unusable("ffprobe", "ffprobe -version",
                  "Debian: ffmpeg; scripts/install-deps installs it");
}

// ffmpeg prints its version (it runs and finds its libraries).
inline std::string ffmpeg_unusable() {
  return unusable("ffmpeg", "ffmpeg -version", "Debian: ffmpeg; scripts/install-deps installs it");
}

// `python` runs and imports `modules` (a comma-separated list, e.g. "py_compile").
inline std::string python_unusable(const std::string& python, const std::string& modules) {
  return unusable(python, shell_quoted(python) + " -c " + shell_quoted("import " + modules),
                  "Debian: python3");
}

// xvfb-run starts an X server and runs `true` under it.
inline std::string xvfb_run_unusable() {
  return unusable("xvfb-run", "xvfb-run -a true", "Debian: xvfb");
}

// `pvbatch` (a name or path), run as `launcher pvbatch SCRIPT` (launcher "xvfb-run -a " or ""),
// imports paraview.simple and renders a sphere into a 16×16 screenshot: what a test that renders
// with pvbatch needs of it.
inline std::string pvbatch_unusable(const std::string& pvbatch, const std::string& launcher) {
  static std::map<std::string, std::string> verdicts; // the script is written only for a new probe
  const std::string key = launcher + pvbatch;
  if (const auto known = verdicts.find(key); known != verdicts.end()) return known->second;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("perigran-probe-pvbatch-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream script(dir / "probe.py");
    script << "import paraview.simple as pv\n"
              "pv.Show(pv.Sphere())\n"
              "pv.SaveScreenshot(\""
           << (dir / "probe.png").string() << "\", ImageResolution=[16, 16])\n";
  }
  const std::string reason = unusable(
      pvbatch,
      launcher + shell_quoted(pvbatch) + " " + shell_quoted((dir / "probe.py").string()) +
          " && test -s " + shell_quoted((dir / "probe.png").string()),
      "Debian 12: pvbatch needs python3-paraview for paraview.simple, and python3-paraview "
      "cannot be installed beside libvtk9-dev; PERIGRAN_PVBATCH may name another pvbatch");
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
  return verdicts[key] = reason;
}

// `launcher` (e.g. "mpirun --oversubscribe -np 2", with the environment it needs) starts its
// processes and each runs `true`.
inline std::string mpirun_unusable(const std::string& mpirun, const std::string& launcher) {
  return unusable(mpirun, launcher + " true",
                  "Debian: openmpi-bin; scripts/install-deps installs it");
}

} // namespace perigran::testing
