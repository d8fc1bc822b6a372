// The transport's cost, from a run's /wall_power (output.wall_power = true, sim/io/wall_power.h):
// over the second half of the run's rows, the mean flux J, the mean power ⟨P⟩ the wall puts in
// and J/⟨P⟩ (spheres carried per unit time per unit power), with the axial force's mean and RMS.
// `perigran info` and `perigran analyze` on a run print it.
#pragma once
#include <optional>
#include <string>

namespace perigran::analysis {

struct TransportCost {
  std::size_t rows = 0; // rows averaged (the second half)
  double t_from = 0, t_to = 0;
  double mean_J = 0;      // ⟨J⟩ over the same times, from /timeseries
  double mean_power = 0;  // ⟨P⟩, k d² per time unit
  double power_error = 0; // its standard error from 8 blocks of the rows (correlated samples)
  double J_per_power = 0; // ⟨J⟩ / ⟨P⟩
  double axial_mean = 0, axial_rms = 0; // ⟨F_z⟩ (zero in a stationary state) and its RMS
};

// nullopt for a run without /wall_power; throws naming the file when it cannot be read.
std::optional<TransportCost> transport_cost(const std::string& run_file);

// One line: "J/<P> = … (J = …, <P> = … ± …), axial force … ± … (rms), t = … to …".
std::string describe(const TransportCost& cost);

} // namespace perigran::analysis
