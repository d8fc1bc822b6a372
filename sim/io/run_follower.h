// `perigran info DIR --follow`: reads run.h5 while `perigran run` writes it (SWMR), printing one
// line per flush to out (step, t, J/J~, steps/s and the time left) until the run logs its end;
// the reasons it stops early go to err.
#pragma once
#include <ostream>
#include <string>

namespace perigran {

// Returns 0 once the run has ended (an "end" or "error" record in /events/log), 1 when nothing
// was flushed for idle_seconds (the writer is gone, or stalled), 2 when the file cannot be read.
int follow_run(const std::string& path, double idle_seconds, std::ostream& out, std::ostream& err);

} // namespace perigran
