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

} // namespace perigran::cli
