// `perigran info PATH`: a human summary of what a run, an ensemble or a sweep wrote, and a run's
// J/J~(t) as a figure (info --plot).
#pragma once
#include <ostream>
#include <string>

namespace perigran::analysis {

// PATH is a run.h5, ensemble.h5 or sweep.h5, or a folder holding one of them (or a study folder
// that holds only its runs). The summary goes to out, reasons it cannot be given to err. Returns
// 0, or 2 for a path that holds none of these.
int describe_file(const std::string& path, std::ostream& out, std::ostream& err);

// J/J~(t) of the run at path as a PNG, with the jammed level; prints the PNG's path to out.
// Returns 0, or 2 (a path it cannot write, no PLplot) or 1 (the drawing failed), said on err.
int plot_run_flux(const std::string& path, const std::string& png, std::ostream& out,
                  std::ostream& err);

} // namespace perigran::analysis
