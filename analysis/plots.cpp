#include "analysis/plots.h"

#ifdef PERIGRAN_HAVE_PLPLOT
#include <plplot.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace perigran::analysis {

bool plots_available() {
#ifdef PERIGRAN_HAVE_PLPLOT
  return true;
#else
  return false;
#endif
}

#ifdef PERIGRAN_HAVE_PLPLOT
namespace {
// White background, then black and seven distinguishable colours.
const PLINT kRed[] = {255, 0, 215, 31, 44, 255, 148, 23, 127};
const PLINT kGreen[] = {255, 0, 48, 119, 160, 127, 103, 190, 127};
const PLINT kBlue[] = {255, 0, 39, 180, 44, 14, 189, 207, 127};

// PLplot symbol glyphs (Hershey codes) for circle, square, triangle, diamond.
const char* glyph(int symbol) {
  switch (symbol) {
  case 2:
    return "#(841)";
  case 3:
    return "#(842)";
  case 4:
    return "#(843)";
  default:
    return "#(840)";
  }
}

double transform(double v, bool log_axis) {
  return log_axis ? std::log10(v) : v;
}
} // namespace

void save_png(const Figure& f, const std::string& path) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const auto& c : f.curves)
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      if ((f.log_x && !(c.x[i] > 0)) || (f.log_y && !(c.y[i] > 0)) || !std::isfinite(c.x[i]) ||
          !std::isfinite(c.y[i]))
        continue;
      const double e = c.y_error.empty() || !std::isfinite(c.y_error[i]) ? 0.0 : c.y_error[i];
      x_lo = std::min(x_lo, transform(c.x[i], f.log_x)),
      x_hi = std::max(x_hi, transform(c.x[i], f.log_x));
      y_lo = std::min(y_lo, transform(f.log_y ? c.y[i] : c.y[i] - e, f.log_y));
      y_hi = std::max(y_hi, transform(f.log_y ? c.y[i] : c.y[i] + e, f.log_y));
    }
  if (!(x_hi >= x_lo)) throw std::runtime_error(path + ": nothing to plot (" + f.title + ")");
  if (f.x_min < f.x_max)
    x_lo = transform(f.x_min, f.log_x), x_hi = transform(f.x_max, f.log_x);
  else {
    const double margin = x_hi > x_lo ? 0.04 * (x_hi - x_lo) : 0.5;
    x_lo -= margin, x_hi += margin;
  }
  if (f.y_min < f.y_max)
    y_lo = transform(f.y_min, f.log_y), y_hi = transform(f.y_max, f.log_y);
  else {
    const double margin = y_hi > y_lo ? 0.06 * (y_hi - y_lo) : 0.5;
    y_lo -= margin, y_hi += margin;
  }

  plsdev("pngcairo");
  plsfnam(path.c_str());
  plspage(0, 0, 960, 680, 0, 0);
  plscmap0(kRed, kGreen, kBlue, 9);
  plinit();
  pladv(0);
  plvsta();
  plwind(x_lo, x_hi, y_lo, y_hi);
  plcol0(1);
  plwidth(1.0);
  const std::string x_options = std::string("bcnst") + (f.log_x ? "l" : "");
  const std::string y_options = std::string("bcnstv") + (f.log_y ? "l" : "");
  plbox(x_options.c_str(), 0, 0, y_options.c_str(), 0, 0);
  pllab(f.x_label.c_str(), f.y_label.c_str(), f.title.c_str());

  std::vector<PLINT> opts, colors, styles, symbol_colors, symbol_numbers;
  std::vector<PLFLT> widths, symbol_scales;
  std::vector<const char*> texts, symbols;
  for (const auto& c : f.curves) {
    std::vector<PLFLT> xs, ys;
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      if ((f.log_x && !(c.x[i] > 0)) || (f.log_y && !(c.y[i] > 0)) || !std::isfinite(c.y[i]))
        continue;
      xs.push_back(transform(c.x[i], f.log_x)), ys.push_back(transform(c.y[i], f.log_y));
    }
    plcol0(c.color);
    if (c.line && xs.size() > 1) {
      pllsty(c.line_style);
      plwidth(2.0);
      plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
      pllsty(1);
      plwidth(1.0);
    }
    if (c.points && !xs.empty())
      plstring(static_cast<PLINT>(xs.size()), xs.data(), ys.data(), glyph(c.symbol));
    if (!c.y_error.empty() && !f.log_y) {
      std::vector<PLFLT> ex, lo, hi;
      for (std::size_t i = 0; i < c.x.size(); ++i)
        if (std::isfinite(c.y_error[i]) && std::isfinite(c.y[i]))
          ex.push_back(transform(c.x[i], f.log_x)), lo.push_back(c.y[i] - c.y_error[i]),
              hi.push_back(c.y[i] + c.y_error[i]);
      if (!ex.empty()) plerry(static_cast<PLINT>(ex.size()), ex.data(), lo.data(), hi.data());
    }
    if (c.label.empty()) continue;
    PLINT opt = 0;
    if (c.line) opt |= PL_LEGEND_LINE;
    if (c.points) opt |= PL_LEGEND_SYMBOL;
    opts.push_back(opt), colors.push_back(c.color), styles.push_back(c.line_style),
        widths.push_back(2.0);
    symbol_colors.push_back(c.color), symbol_scales.push_back(1.0), symbol_numbers.push_back(1);
    texts.push_back(c.label.c_str()), symbols.push_back(glyph(c.symbol));
  }
  if (!texts.empty()) {
    const auto n = static_cast<PLINT>(texts.size());
    std::vector<PLINT> text_colors(texts.size(), 1);
    PLFLT legend_width = 0, legend_height = 0;
    plcol0(1);
    pllegend(&legend_width, &legend_height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_TOP | PL_POSITION_INSIDE |
                 (f.legend_top_left ? PL_POSITION_LEFT : PL_POSITION_RIGHT),
             0.02, 0.02, 0.08, 0, 1, 1, 0, 0, n, opts.data(), 1.0, 0.8, 1.8, 0.0,
             text_colors.data(), texts.data(), nullptr, nullptr, nullptr, nullptr, colors.data(),
             styles.data(), widths.data(), symbol_colors.data(), symbol_scales.data(),
             symbol_numbers.data(), symbols.data());
  }
  plend();
}

#else
void save_png(const Figure&, const std::string& path) {
  throw std::runtime_error(std::string(kPlotsMissing) + ": " + path + " was not drawn");
}
#endif

int palette_color(std::size_t k) {
  return 2 + static_cast<int>(k % 7);
}

} // namespace perigran::analysis
