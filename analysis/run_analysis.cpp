#include "analysis/run_analysis.h"

#include "analysis/ensemble.h"
#include "analysis/transport_cost.h"
#include "sim/number_text.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace perigran::analysis {

namespace fs = std::filesystem;

namespace {
// Four significant digits: what a two-line fit on a T/4 grid can tell.
std::string digits4(double v) {
  return significant(v, 4);
}
} // namespace

std::optional<std::string> single_run_file(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_regular_file(p, ec)) {
    if (p.filename() == "run.h5") return p.string();
    return std::nullopt;
  }
  if (!fs::is_directory(p, ec)) return std::nullopt;
  if (fs::exists(p / "sweep.h5", ec) || fs::exists(p / "ensemble.h5", ec)) return std::nullopt;
  if (fs::is_regular_file(p / "run.h5", ec)) return (p / "run.h5").string();
  return std::nullopt;
}

std::string describe_single_run(const std::string& run_file) {
  const EnsembleSummary s = summarize_runs({run_file});
  const RunSummary& r = s.runs.front();
  const Transition& tr = r.transition;
  const EnsembleParameters& p = s.parameters;
  std::ostringstream out;
  out << "run " << run_file << ": w = " << shortest(p.w) << ", strain rate "
      << shortest(p.strain_rate) << ", N = " << p.N << ", seed " << r.seed
      << ", t = " << digits4(s.t.front()) << " to " << digits4(s.t.back()) << "\n";
  for (const std::string& note : s.notes)
    out << "  note: " << note << "\n";
  if (std::isfinite(r.t_stop))
    out << "  stopped jammed at t = " << shortest(r.t_stop)
        << " (run.stop_when): from there J/J~ is taken as its level over the hold window\n";
  switch (tr.status) {
  case TransitionStatus::found:
    out << "  tau = " << digits4(tr.tau) << " (the gentle and steep lines cross; J/J~ from "
        << digits4(tr.y_before) << " to " << digits4(tr.y_after) << ")\n";
    break;
  case TransitionStatus::startup:
    out << "  tau: only bounded, " << tr.reason << "\n";
    break;
  default:
    out << "  tau: none (" << to_string(tr.status) << ": " << tr.reason << ")\n";
    break;
  }
  out << "  J_st/J~ = " << digits4(r.J_st) << " (the mean over the last quarter of the run)\n";
  if (const auto cost = transport_cost(run_file))
    out << "  wall power: " << describe(*cost) << "\n";
  out << "  one run has no ensemble statistics: perigran ensemble SCENE --runs M gives <tau>, "
         "chi_tau and chi_J\n";
  return out.str();
}

} // namespace perigran::analysis
