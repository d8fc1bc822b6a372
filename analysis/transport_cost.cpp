#include "analysis/transport_cost.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/io/run_file.h"
#include "sim/io/wall_power.h"
#include "sim/number_text.h"

namespace perigran::analysis {

std::optional<TransportCost> transport_cost(const std::string& run_file) {
  const auto table = read_series_table(run_file, kWallPowerTable);
  if (!table) return std::nullopt;
  const std::vector<double>& t = (*table)[0];
  const std::vector<double>& axial = (*table)[2];
  const std::vector<double>& power = (*table)[3];
  TransportCost c;
  const std::size_t n = t.size(), first = n / 2;
  c.rows = n - first;
  if (c.rows == 0) return c;
  c.t_from = t[first], c.t_to = t.back();
  for (std::size_t i = first; i < n; ++i)
    c.mean_power += power[i], c.axial_mean += axial[i];
  c.mean_power /= c.rows, c.axial_mean /= c.rows;
  double ss = 0;
  for (std::size_t i = first; i < n; ++i)
    ss += (axial[i] - c.axial_mean) * (axial[i] - c.axial_mean);
  c.axial_rms = std::sqrt(ss / c.rows);
  // Block means: rows a few steps apart are correlated, so the error of ⟨P⟩ comes from 8 blocks.
  constexpr std::size_t kBlocks = 8;
  if (c.rows >= 2 * kBlocks) {
    const std::size_t size = c.rows / kBlocks;
    double sum = 0, sum2 = 0;
    for (std::size_t b = 0; b < kBlocks; ++b) {
      double m = 0;
      for (std::size_t i = 0; i < size; ++i)
        m += power[first + b * size + i];
      m /= size;
      sum += m, sum2 += m * m;
    }
    const double mean = sum / kBlocks;
    c.power_error = std::sqrt(std::max(0.0, sum2 / kBlocks - mean * mean) / (kBlocks - 1));
  } else {
    c.power_error = NAN;
  }
  // ⟨J⟩ over the same times (/timeseries has a row at every row of /wall_power: same schedule);
  // only the time series is read, not the whole run file.
  const auto series = read_series_table(run_file, run_layout::kTimeseries);
  if (!series) throw std::runtime_error(run_file + ": /wall_power without /timeseries");
  const std::vector<double>& run_t = series->at(run_layout::kT);
  const std::vector<double>& run_J = series->at(run_layout::kJ);
  double sum_J = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < run_t.size(); ++i)
    if (run_t[i] >= c.t_from && run_t[i] <= c.t_to) sum_J += run_J[i], ++count;
  c.mean_J = count > 0 ? sum_J / count : NAN;
  c.J_per_power = c.mean_power > 0 ? c.mean_J / c.mean_power : NAN;
  return c;
}

std::string describe(const TransportCost& c) {
  std::ostringstream out;
  if (c.rows == 0) return "no rows in /wall_power";
  out << "J/<P> = " << significant(c.J_per_power, 4) << " (J = " << significant(c.mean_J, 4)
      << ", <P> = " << significant(c.mean_power, 4);
  if (std::isfinite(c.power_error)) out << " +- " << significant(c.power_error, 2);
  out << "), axial force " << significant(c.axial_mean, 3) << " (rms "
      << significant(c.axial_rms, 3) << "), over t = " << significant(c.t_from, 5) << " to "
      << significant(c.t_to, 5);
  return out.str();
}

} // namespace perigran::analysis
