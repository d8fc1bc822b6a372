// perigran analyze, the figures of a sweep (report.h lists them): internal to analysis/.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/report.h"
#include "analysis/sweep_store.h"

namespace perigran::analysis {

// Every figure of the report into plots/; the names written, and notes for what was not drawn.
void plot_all(const SweepResults& r, const Analysis& a, const std::filesystem::path& plots,
              std::vector<std::string>& written, std::vector<std::string>& notes);

// One space–time diagram per point, of its first run in the wave frame.
void kymograph_per_point(const SweepResults& r, const std::string& dir,
                         const std::filesystem::path& plots, std::vector<std::string>& written,
                         std::vector<std::string>& notes);

} // namespace perigran::analysis
