// `perigran analyze` on one run: that run's τ (the paper's two-line fit, flux_statistics.h) and
// its J_st, as text. One run has no ensemble moments (χ_J, ⟨τ⟩, χ_τ): the text says where those
// come from.
#pragma once
#include <optional>
#include <string>

namespace perigran::analysis {

// The run.h5 that `path` names: the file itself, or a folder holding run.h5 and neither
// sweep.h5 nor ensemble.h5. nullopt for anything else (a study's folder or file).
std::optional<std::string> single_run_file(const std::string& path);

// Reads the run and describes its transition and stationary flux in a few lines. Throws
// std::runtime_error naming the file when it cannot be read as a run's.
std::string describe_single_run(const std::string& run_file);

} // namespace perigran::analysis
