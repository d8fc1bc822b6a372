// Line and point plots written as PNG with PLplot's pngcairo device (no display needed): real
// axes with ticks and numeric labels, axis titles and a legend, drawn by PLplot. The legend sits
// below the axes' labels, never over the data; an axis whose numbers would need a power of ten
// carries it in its label ("χ_J (×10^−2)") instead of PLplot's factor beside the title.
//
// Sized for print: every text is at least kTextPoints when the image is printed one journal
// column wide (kColumnMm), and the margins are computed from the text (long titles and labels
// are broken into lines).
#pragma once
#include <cmath>
#include <stdexcept>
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
  // Points at x beyond this were not measured (a run stopped by run.stop_when = "jammed" and
  // continued at its hold level): the line goes on dashed there.
  double measured_until = HUGE_VAL;
};

struct Figure {
  std::string title, x_label, y_label;
  // A second, smaller line under the title (the series: strain rate, density, start), so that
  // neither line runs off a figure as narrow as a journal's column.
  std::string subtitle;
  bool log_x = false, log_y = false; // base-10 logarithmic axes (data must be > 0)
  std::vector<Curve> curves;
  // Axis ranges; computed from the data (with a margin) where min >= max.
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
};

// A rectangle in the PNG's pixels: x to the right, y downward from the top-left corner.
struct PixelBox {
  double left = 0, top = 0, right = 0, bottom = 0;
  bool empty() const { return !(right > left && bottom > top); }
  bool contains(double x, double y) const {
    return x >= left && x <= right && y >= top && y <= bottom;
  }
  bool intersects(const PixelBox& o) const {
    return !empty() && !o.empty() && left < o.right && o.left < right && top < o.bottom &&
           o.top < bottom;
  }
};

// Where save_png put things, for checks of the figure's layout.
struct Layout {
  int width = 0, height = 0;
  PixelBox data;   // the axes' box
  PixelBox legend; // empty without a legend
  // The powers of ten written into the axis labels (0: none); the axis shows value / 10^exponent.
  int x_exponent = 0, y_exponent = 0;
  std::vector<std::pair<double, double>> points; // every plotted vertex, in pixels
};

// Print sizes: a figure is judged at the width a journal prints it, one column (85 mm), or the
// page's full width (175 mm) for several panels side by side (an ensemble's kymograph tiles, the
// accuracy study's three panels). Text is kTextPoints there, titles kTitlePoints: above the 7 pt
// journals ask for.
inline constexpr double kColumnMm = 85, kFullWidthMm = 175;
inline constexpr double kTextPoints = 7.5, kTitlePoints = 8.5;
inline constexpr double kDigitEm = 0.729; // DejaVu Sans (pngcairo's sans): digit height / em

// For PLplot's plschr, on an initialised pngcairo stream: the character height in mm of the
// page (pngcairo draws digits and capitals that tall) for text of `points` in an image `width_px`
// wide printed `print_mm` wide.
double character_height_mm(int width_px, double print_mm, double points);

int palette_color(std::size_t k); // the k-th curve colour (cycles through 2..8)

// Whether this build draws figures (PLplot found at configure time, PERIGRAN_PLOTS). Without it,
// save_png throws a std::runtime_error that starts with kPlotsMissing.
bool plots_available();
inline constexpr const char* kPlotsMissing =
    "this perigran was built without PLplot (Debian: libplplot-dev; cmake "
    "-DPERIGRAN_PLOTS=ON)";

// Writes the figure to path (PNG, 960 px wide, as tall as its titles and legend need) and
// returns its layout. Throws std::runtime_error
// naming the path if the figure has no data to plot.
Layout save_png(const Figure& figure, const std::string& path);

// A figure's file that cannot be written: refused before PLplot opens it (PLplot would print
// "Can't open" ten times and end the process). The message names the path and the reason.
struct PlotPathError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};
// Throws PlotPathError unless `path` ends in .png, is not a folder, and a file can be created
// there (its folder exists and takes new files).
void check_png_path(const std::string& path);

// The power of ten an axis over [lo, hi] is labelled in: 0 while its largest |value| lies in
// [0.1, 10^5), else floor(log10) of it (its tick numbers then run from 1 to 10).
int axis_exponent(double lo, double hi);

} // namespace perigran::analysis
