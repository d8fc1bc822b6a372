// Which of perigran's files a path is: each format's owner recognises its own file (run.h5:
// sim/io/run_layout.h; ensemble.h5: analysis/ensemble.h; sweep.h5: analysis/sweep_store.h).
#pragma once
#include <string>

namespace perigran::analysis {

enum class FileKind { run, ensemble, sweep, foreign };

// Opens the file as a reader that may follow a writer (SWMR); throws naming the path and the
// reason when it cannot be opened.
FileKind file_kind(const std::string& path);

} // namespace perigran::analysis
