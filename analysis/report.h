// `perigran analyze DIR`: reads DIR/sweep.h5 (or DIR/ensemble.h5), estimates w_c, w_c' and α
// (critical_width.h), and writes DIR/report.md and the plots under DIR/plots/:
//   flux_vs_time.png     J/J̃ against t for several w, with the τ fit lines (Fig. 2 (c))
//   J_st_vs_w.png        J_st/J̃ against w for every series, with the Stokes curve (Figs. 4 (a), 5
//   (a)) tau_vs_distance.png  ⟨τ⟩ against w_c − w, log–log, with the power-law fit (Fig. 3 (a))
//   chi_J_vs_time.png    χ_J(t) for several w (Fig. 7 (a))
//   hysteresis.png       J_st/J̃ against w from rest and from comoving starts (Fig. 4 (c))
// A series is the set of points sharing ε̇, ρ̄ and the initial condition; the primary series (whose
// w_c is the summary's) is the rest-start series with the most widths, nearest ε̇ = 0.183.
// The numbers are made in report_analysis.cpp, the figures in report_plots.cpp, the markdown in
// report.cpp.
#pragma once
#include <string>
#include <vector>

#include "analysis/critical_width.h"
#include "analysis/scaling_collapse.h"
#include "analysis/sweep_store.h"

namespace perigran::analysis {

struct Series {
  double strain_rate = 0, density = 0;
  std::string initial;
  std::vector<std::size_t> points; // indices into SweepResults::points, by increasing w
  JumpEstimate jump;
  double t_max = 0; // the length of its runs: the J_st jump depends on it
  // w_c from the divergence of ⟨τ⟩ (rest starts), over the widths where every run had a
  // transition; `excluded` says which widths were left out and why.
  DivergenceFit divergence;
  std::vector<std::size_t> divergence_points;
  std::vector<std::string> excluded, included_with_startup;
  double largest_tau = 0; // the largest ⟨τ⟩ in the fit: runs should be >= 3 times longer
  // The w_c used for w_c(ε̇) (the collapses fit their own): the free-α fit's unless its w_c sits at
  // the end of the trial range (the data do not fix it), then the α = 1 fit's; w_c_source says
  // which.
  double w_c = 0, w_c_error = 0;
  std::string w_c_source; // empty: no τ-divergence w_c
  // The w_c checked against the widths the series has (rest starts): what the runs at each width
  // did by their horizon, the bracket they give without a fit, the widths that contradict the
  // reported w_c (critical_width.h), and whether the transition reads as a divergence or a jump.
  std::vector<WidthRuns> outcomes;
  RunBracket run_bracket;
  std::vector<FitContradiction> contradictions;
  // The α = 1 fit's w_c, when it is not the one quoted, checked the same way.
  std::vector<FitContradiction> contradictions_alpha1;
  std::string finding;
};

// What the runs of one ensemble did by their horizon: jammed (a transition found, a start-up jam,
// or a jammed stop) or not; horizon = the end of the ensemble's time grid.
WidthRuns width_outcome(const EnsembleSummary& e);
// The fit's ⟨τ⟩ at w (w < w_c) for the fit a series quotes (its w_c_source).
double predicted_tau(const Series& s, double w);

// The paper's exponents (its Figs. 3 and 7): ν, ζ, α, β, ξ, γ.
struct PaperExponents {
  static constexpr double nu = 1.5, zeta = 3.5, alpha = 1.0, beta = 3.0, xi = 1.0, gamma = 1.5;
};

struct Analysis {
  std::vector<Series> series;
  int primary = -1;             // index into series, or −1 (no rest-start series)
  int primary_comoving = -1;    // the comoving series with the primary's ε̇ and ρ̄, or −1
  LinearFit w_c_vs_strain_rate; // over rest series with a jump, one per ε̇ (at the primary's ρ̄)
  // w_c(ε̇) from the τ divergence (rest series at the primary's ρ̄): a free line, and the paper's
  // slope −3.75 with w_max fitted; (ε̇, w_c, error) per series.
  struct RateWc {
    double strain_rate = 0, w_c = 0, error = 0;
    std::string source; // "free α" or "α = 1"
    bool operator<(const RateWc& o) const { return strain_rate < o.strain_rate; }
  };
  std::vector<RateWc> w_c_divergence_by_strain_rate;
  LinearFit w_c_divergence_vs_strain_rate;
  double w_max_paper_slope = 0, w_max_paper_slope_error = 0;
  // Figs. 3 and 7 (b) the paper's way (scaling_collapse.h): w_c(ε̇), ν and ζ from one collapse of
  // τ over the rest series at the primary's ρ̄ (in AnalysisOptions::collapse_strain_rates), with ν
  // free and held at 3/2, χ_τ (g, β) and χ_J^max (h, ξ, γ) on each fit's w_c's and ν, and the
  // collapse of t80; every w_c checked against its strain rate's runs.
  StrainRateCollapses collapses;
  std::vector<double> collapse_left_out;      // rest series' strain rates not asked for
  std::vector<double> collapse_rates_missing; // asked for, but no such rest series
  std::vector<std::pair<double, double>> w_c_by_strain_rate, w_c_by_density; // (ε̇ or ρ̄, w_c)
  std::vector<std::string> summary_lines; // "w_c = 2.25 ± 0.05 …", "w_c' = …", "alpha = …"
};

// What analyze may be told beyond the sweep itself.
struct AnalysisOptions {
  // The strain rates the collapses use (empty: every rest series at the primary's ρ̄). The paper's
  // sets are 0.365, 0.183, 0.0913, 0.0456 (Fig. 3) and the last three (Fig. 7 (b)).
  std::vector<double> collapse_strain_rates;
};

Analysis analyze_results(const SweepResults& results, const AnalysisOptions& options = {});
// The summary lines of the collapses (analyze's and phase-line's): each fit's exponents against
// the paper's, its w_c's, what it leaves undetermined, and the flags of its checks.
std::vector<std::string> collapse_summary_lines(const StrainRateCollapses& c);
// A collapse's w_c at ε̇ as a table cell: "2.262 ± 0.003", "at its bound (3.000)",
// "(2.721, not determined)" or "—" (ε̇ not in the fit).
std::string collapse_w_c_cell(const JointCollapse& c, double strain_rate);

// Reads DIR/sweep.h5 or, failing that, DIR/ensemble.h5; writes report.md and plots/. Returns the
// report's path. Throws SweepError if DIR holds neither.
std::string write_report(const std::string& dir, const AnalysisOptions& options = {});
// DIR/ensemble.h5 alone: the ensemble's own report (⟨J⟩/J̃ with its spread, χ_J(t), every run's
// τ and J_st), not a sweep's.
std::string write_ensemble_report(const std::string& dir, const EnsembleSummary& summary,
                                  const std::string& source);

} // namespace perigran::analysis
