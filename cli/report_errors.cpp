#include <fstream>
#include <iostream>

#include "analysis/sweep_plan.h"
#include "cli/commands.h"
#include "sim/hdf5/h5_error.h"
#include "sim/scene/scene.h"
#include "sim/session/exit_status.h"

namespace perigran::cli {

int report_errors(const std::function<int()>& body) {
  try {
    return body();
  } catch (const SceneError& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return kExitRefused;
  } catch (const analysis::SweepError& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return kExitRefused;
  } catch (const OutputError& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return kExitOutputError;
  } catch (const std::exception& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return kExitFailed;
  }
}

void echo_report_summary(const std::string& report_path) {
  std::ifstream in(report_path);
  std::string line;
  bool summary = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      summary = line == "## Summary";
    } else if (summary && line.rfind("    ", 0) == 0) {
      std::cout << line.substr(4) << "\n";
      if (line.rfind("    flag: ", 0) == 0) std::cerr << "perigran: " << line.substr(4) << "\n";
    }
  }
}

} // namespace perigran::cli
