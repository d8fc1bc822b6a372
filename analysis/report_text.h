// What report.cpp, report_analysis.cpp and report_plots.cpp (perigran analyze) share: numbers as
// the report prints them, the names of a series, the legend key of a jammed stop, a spread of
// points. Internal to analysis/.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/plots.h"
#include "analysis/report.h"

namespace perigran::analysis::report_text {

inline std::string format(const char* pattern, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, v);
  return buffer;
}

// A table cell: the number, or "—" where it was not measured (NaN: no transition, one run, ...).
inline std::string cell(const char* pattern, double v) {
  return std::isfinite(v) ? format(pattern, v) : "—";
}

// "2.25 ± 0.05": the value to the uncertainty's second decimal at least.
inline std::string with_error(double value, double error) {
  if (!std::isfinite(value)) return "—";
  if (!std::isfinite(error)) return format("%.3f", value) + " ± —"; // no spread to estimate it
  int decimals = 2;
  if (error > 0 && std::isfinite(error))
    decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(error))) + 1, 2, 5);
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.*f ± %.*f", decimals, value, decimals, error);
  return buffer;
}

inline std::string series_name(const Series& s) {
  return "ε̇ = " + format("%g", s.strain_rate) + ", ρ̄ = " + format("%.3g", s.density) + ", " +
         s.initial;
}
inline std::string series_plot_name(const Series& s) {
  return "strain rate " + format("%g", s.strain_rate) + ", density " + format("%.3g", s.density) +
         ", " + s.initial;
}

// The rest-start series at density ρ̄, by falling ε̇ (the order of the paper's symbols).
inline std::vector<const Series*> rest_series_by_falling_rate(const Analysis& a, double density) {
  std::vector<const Series*> out;
  for (const auto& s : a.series)
    if (s.initial == "rest" && std::abs(s.density - density) <= 1e-9) out.push_back(&s);
  std::sort(out.begin(), out.end(),
            [](const Series* x, const Series* y) { return x->strain_rate > y->strain_rate; });
  return out;
}

// The legend's key to the dashed stretch after a run's jammed stop (no data of its own).
inline Curve stopped_jammed_key() {
  Curve key;
  // Grey long dashes: the τ fit lines are black short dashes, and must not read alike.
  key.color = 8, key.line_style = 3;
  key.label = "after a jammed stop: hold level";
  return key;
}

// Up to `count` indices spread evenly over a series' points.
inline std::vector<std::size_t> spread(const std::vector<std::size_t>& points, std::size_t count) {
  if (points.size() <= count) return points;
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < count; ++k)
    out.push_back(points[k * (points.size() - 1) / (count - 1)]);
  return out;
}

// The runs' own bracket of w_c (critical_width.h), in words.
inline std::string bracket_text(const RunBracket& b) {
  if (b.has_lower && b.has_upper)
    return "between w = " + format("%g", b.w_all_jammed) + " (every run jammed) and " +
           format("%g", b.w_none_jammed) + " (no run jammed by t = " + format("%g", b.horizon) +
           ")";
  if (b.has_lower)
    return "above w = " + format("%g", b.w_all_jammed) +
           " (every run jammed there; no width where none did)";
  if (b.has_upper)
    return "below w = " + format("%g", b.w_none_jammed) +
           " (no run jammed by t = " + format("%g", b.horizon) + "; no width where every run did)";
  return "not bracketed (no width where every run jammed, none where none did)";
}

} // namespace perigran::analysis::report_text
