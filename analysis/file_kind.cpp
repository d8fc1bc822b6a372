#include "analysis/file_kind.h"

#include <stdexcept>

#include "analysis/ensemble.h"
#include "analysis/sweep_store.h"
#include "sim/hdf5/file_diagnosis.h"
#include "sim/hdf5/handle.h"
#include "sim/io/run_file.h"
#include "sim/io/run_layout.h"

namespace perigran::analysis {

FileKind file_kind(const std::string& path) {
  const perigran::h5::Handle file(open_run_file_for_reading(path)); // even one being written
  if (!file.valid()) throw std::runtime_error(path + ": " + why_hdf5_unreadable(path));
  if (run_layout::is_run_file(file)) return FileKind::run;
  if (is_sweep_file(file)) return FileKind::sweep;
  if (is_ensemble_file(file)) return FileKind::ensemble;
  return FileKind::foreign;
}

} // namespace perigran::analysis
