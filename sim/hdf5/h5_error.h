// Write failures of perigran's output files, with the system's reason. HDF5 reports a failed
// write(2) deep in its error stack ("… errno = 28, error message = 'No space left on device' …");
// system_reason() finds it there, so that a message names the cause and not only the operation.
#pragma once
#include <stdexcept>
#include <string>

namespace perigran {

// An output (run.h5, checkpoint.h5, a frame, ensemble.h5, sweep.h5) could not be written: the
// message names the file, the operation and the system's reason. Everything before the last
// checkpoint is on disk; the run continues with --resume once the cause is removed.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace h5 {

// The system's reason for the HDF5 call that just failed, from the thread's error stack (e.g.
// "No space left on device"); when no system call failed, HDF5's innermost description.
std::string system_reason();

// "what failed (reason)", for OutputError messages.
std::string failure(const std::string& what);

// Keeps HDF5 from closing, at the process's exit, the files that are still open: a file whose
// flush failed (a full disk) is one, and HDF5 1.10.8 crashes closing it there. Every file of
// perigran's is closed by its owner; what one could not close is left to the kernel (its
// open-for-writing mark to the run's guardian). To be called before any other HDF5 call.
void no_cleanup_at_exit();

} // namespace h5
} // namespace perigran
