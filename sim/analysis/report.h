// `perigran analyze DIR`: reads DIR/sweep.h5 (or DIR/ensemble.h5), estimates w_c, w_c' and α
// (critical_width.h), and writes DIR/report.md and the plots under DIR/plots/:
//   flux_vs_time.png     J/J̃ against t for several w, with the τ fit lines (Fig. 3c)
//   J_st_vs_w.png        J_st/J̃ against w for every series, with the Stokes curve (Figs. 5a, 6a)
//   tau_vs_distance.png  ⟨τ⟩ against w_c − w, log–log, with the power-law fit (Fig. 4a)
//   chi_J_vs_time.png    χ_J(t) for several w (Fig. 8a)
//   hysteresis.png       J_st/J̃ against w from rest and from comoving starts (Fig. 5c)
// A series is the set of points sharing ε̇, ρ̄ and the initial condition; the primary series (whose
// w_c is the summary's) is the rest-start series with the most widths, nearest ε̇ = 0.183.
#pragma once
#include <string>
#include <vector>

#include "analysis/critical_width.h"
#include "analysis/sweep_store.h"

namespace perigran::analysis {

struct Series {
  double strain_rate = 0, density = 0;
  std::string initial;
  std::vector<std::size_t> points; // indices into SweepResults::points, by increasing w
  JumpEstimate jump;
};

struct Analysis {
  std::vector<Series> series;
  int primary = -1;          // index into series, or −1 (no rest-start series)
  int primary_comoving = -1; // the comoving series with the primary's ε̇ and ρ̄, or −1
  PowerLawFit tau_fit;       // of the primary series
  std::vector<std::size_t> tau_fit_points;
  LinearFit w_c_vs_strain_rate; // over rest series with a jump, one per ε̇ (at the primary's ρ̄)
  std::vector<std::pair<double, double>> w_c_by_strain_rate, w_c_by_density; // (ε̇ or ρ̄, w_c)
  std::vector<std::string> summary_lines; // "w_c = 2.25 ± 0.05 …", "w_c' = …", "alpha = …"
};

Analysis analyze_results(const SweepResults& results);

// Reads DIR/sweep.h5 or, failing that, DIR/ensemble.h5; writes report.md and plots/. Returns the
// report's path. Throws SweepError if DIR holds neither.
std::string write_report(const std::string& dir);

} // namespace perigran::analysis
