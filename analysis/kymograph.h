// Space–time diagrams (kymographs) of a run's /fields: z along the tube across, t upward, coloured
// by the spheres per unit length or by their mean velocity along the wave over the wave speed
// (u / c: 1 is a plug carried by the wall). In the wave frame, ζ = (z + c t) mod L (the wave moves
// toward −z at speed c), a plug jammed in a bottleneck is a vertical band.
//
// With events, the section's crossings (/events/crossings) are ticks on the time axis, and a
// panel beside the diagram compares the cumulative net crossings with ∫ J dt: the flux J = Σ u_i
// / L is the mean rate at which spheres cross a section, so the two agree up to the section's own
// fluctuations.
#pragma once
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/plots.h"
#include "sim/io/run_file.h"

namespace perigran::analysis {

// With --events, the crossings are also ticks on the diagram's time axis when there are at most
// this many in the window (more merge into a bar over the data; the crossings panel has them).
inline constexpr std::size_t kMostCrossingTicks = 150;

enum class KymographField { count, vz };
enum class KymographFrame { lab, wave };

struct KymographOptions {
  KymographField field = KymographField::count;
  KymographFrame frame = KymographFrame::lab;
  double t_from = -HUGE_VAL, t_to = HUGE_VAL;
  bool events = false;
  int max_rows = 1500; // rows are averaged in blocks beyond this (a long run's image)
  // The diagram's bins along z: `bins` if above 0, else L / bin_width (in sphere diameters d)
  // rounded, and never more than /fields stores (output.field_bins); stored bins are merged into
  // the bin holding their centre.
  double bin_width = 1.0;
  std::int64_t bins = 0;
  // A box average over `smooth` bins along z (periodic) and `smooth` rows along t; 1: none.
  int smooth = 1;
};

// One run's diagram, ready to draw: value(row, bin) over the bins of z (lab) or ζ (wave).
struct KymographPanel {
  std::string title;
  std::vector<double> t;       // row times (a block's mean time when rows were averaged)
  std::vector<double> z_edges; // bin edges over [0, L)
  std::int64_t bins = 0;
  std::vector<double> value; // t.size() × bins; NaN: no sphere there (vz)
  double L = 0, c = 0;
  // With events: crossing times and directions (+1 along the wave), and J(t) of the time series.
  std::vector<double> crossing_t;
  std::vector<int> crossing_direction;
  std::vector<double> series_t, series_J;
  std::int64_t stored_bins = 0; // the bins of /fields, before merging
};

// Reads run_h5 and prepares its panel. Throws std::runtime_error naming the file (no /fields,
// nothing in the window, a damaged file).
KymographPanel load_kymograph(const std::string& run_h5, const KymographOptions& options,
                              const std::string& title);

// The lab-frame bins shifted into the wave frame, row by row: bin j of ζ takes lab bin
// (j − round(c t / Δz)) mod B (exact to half a bin).
std::vector<double> to_wave_frame(const std::vector<double>& value, const std::vector<double>& t,
                                  std::int64_t bins, double L, double c);

// The diagram's bin count for a tube of length L with `stored` bins in /fields (see
// KymographOptions::bin_width and bins).
std::int64_t kymograph_bins(double L, std::int64_t stored, const KymographOptions& options);

// Merges `stored` bins per row into `bins` (each into the bin holding its centre), summing.
std::vector<double> merge_bins(const std::vector<double>& value, std::size_t rows,
                               std::int64_t stored, std::int64_t bins);

// A box average over `width` bins (periodic along z) and `width` rows (cut at the ends).
std::vector<double> box_smooth(const std::vector<double>& value, std::size_t rows,
                               std::int64_t bins, int width);

// Cumulative net crossings (along the wave) at each crossing time, and ∫ J dt at the series'
// times (trapezoids from the first row), both from the window's start.
std::vector<double> cumulative_crossings(const std::vector<int>& direction);
std::vector<double> integrated_flux(const std::vector<double>& t, const std::vector<double>& J);

// Where save_kymograph put things, in the PNG's pixels (analysis/plots.h): each diagram's box,
// and the bands its title, its tick numbers and its axis titles take (from the character height
// and the longest number; the text itself is drawn by PLplot).
struct KymographLayout {
  int width = 0, height = 0;
  std::vector<PixelBox> diagrams, titles, x_numbers, y_numbers, x_titles, y_titles;
  PixelBox colour_bar;                 // the bar with its numbers and label
  PixelBox crossings, crossings_texts; // --events: the panel beside, and its numbers and texts
  int crossings_ticks = 0;             // major ticks along the panel's x axis
  double crossings_number_width = 0;   // the widest of their numbers, pixels
};

// Draws the panels (one: a single diagram; several: small multiples sharing one colour scale)
// into a PNG and returns its layout. Throws std::runtime_error starting with kPlotsMissing when
// PLplot is not built in.
KymographLayout save_kymograph(const std::vector<KymographPanel>& panels,
                               const KymographOptions& options, const std::string& png);

} // namespace perigran::analysis
