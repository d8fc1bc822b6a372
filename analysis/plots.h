// Line and point plots written as PNG with PLplot's pngcairo device (no display needed): real
// axes with ticks and numeric labels, axis titles and a legend, drawn by PLplot.
#pragma once
#include <string>
#include <vector>

namespace perigran::analysis {

struct Curve {
  std::vector<double> x, y;
  std::vector<double> y_error; // optional vertical error bars (same length as y)
  std::string label;           // legend text; empty: not in the legend
  int color = 1; // index into the palette below (1 black, 2 red, 3 blue, 4 green, 5 orange, 6
                 // purple, 7 cyan, 8 grey)
  bool line = true;
  int line_style = 1; // PLplot styles: 1 solid, 2 dashed, 3 long dashed, ...
  bool points = false;
  int symbol = 1; // 1 circle, 2 square, 3 triangle, 4 diamond
};

struct Figure {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false; // base-10 logarithmic axes (data must be > 0)
  std::vector<Curve> curves;
  // Axis ranges; computed from the data (with a margin) where min >= max.
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  bool legend_top_left = false; // otherwise top right
};

int palette_color(std::size_t k); // the k-th curve colour (cycles through 2..8)

// Whether this build draws figures (PLplot found at configure time, PERIGRAN_PLOTS). Without it,
// save_png throws a std::runtime_error that starts with kPlotsMissing.
bool plots_available();
inline constexpr const char* kPlotsMissing =
    "this perigran was built without PLplot (Debian: libplplot-dev; cmake "
    "-DPERIGRAN_PLOTS=ON)";

// Writes the figure to path (PNG, 960 × 680). Throws std::runtime_error naming the path if the
// figure has no data to plot.
void save_png(const Figure& figure, const std::string& path);

} // namespace perigran::analysis
