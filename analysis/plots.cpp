#include "analysis/plots.h"

#ifdef PERIGRAN_HAVE_PLPLOT
#include <plplot.h>
#endif

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace perigran::analysis {

void check_png_path(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec))
    throw PlotPathError(path + ": is a folder; expected a PNG file to write");
  if (p.extension() != ".png") throw PlotPathError(path + ": expected a file name ending in .png");
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec))
    throw PlotPathError(path + ": the folder " + parent.string() + " does not exist");
  const bool existed = fs::exists(p, ec);
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "ab"); // creates it, or opens it for writing
  if (!f) throw PlotPathError(path + ": cannot be written (" + std::strerror(errno) + ")");
  std::fclose(f);
  if (!existed) fs::remove(p, ec);
}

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

// One curve's vertices as drawn (axes transformed and scaled), those beyond measured_until apart.
struct Polyline {
  std::vector<PLFLT> x, y, extension_x, extension_y;
};

Polyline vertices(const Curve& c, const Figure& f, double x_scale, double y_scale) {
  Polyline p;
  const double until = c.measured_until;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    if ((f.log_x && !(c.x[i] > 0)) || (f.log_y && !(c.y[i] > 0)) || !std::isfinite(c.x[i]) ||
        !std::isfinite(c.y[i]))
      continue;
    const double x = transform(c.x[i], f.log_x) * x_scale, y = transform(c.y[i], f.log_y) * y_scale;
    if (c.x[i] <= until) p.x.push_back(x), p.y.push_back(y);
    if (c.x[i] >= until || (i + 1 < c.x.size() && c.x[i + 1] > until && c.x[i] <= until))
      p.extension_x.push_back(x), p.extension_y.push_back(y); // from the last measured vertex on
  }
  return p;
}
} // namespace

Layout save_png(const Figure& f, const std::string& path) {
  check_png_path(path);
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
  // A power of ten goes into the axis label; the axis then shows value / 10^exponent.
  Layout layout;
  layout.width = 960, layout.height = 680;
  layout.x_exponent = f.log_x ? 0 : axis_exponent(x_lo, x_hi);
  layout.y_exponent = f.log_y ? 0 : axis_exponent(y_lo, y_hi);
  const double x_scale = std::pow(10.0, -layout.x_exponent),
               y_scale = std::pow(10.0, -layout.y_exponent);
  x_lo *= x_scale, x_hi *= x_scale, y_lo *= y_scale, y_hi *= y_scale;
  auto with_exponent = [](const std::string& label, int exponent) {
    return exponent == 0 ? label : label + "  (×10#u" + std::to_string(exponent) + "#d)";
  };

  std::vector<PLINT> opts, colors, styles, symbol_colors, symbol_numbers;
  std::vector<PLFLT> widths, symbol_scales;
  std::vector<const char*> texts, symbols;
  for (const auto& c : f.curves) {
    if (c.label.empty()) continue;
    PLINT opt = 0;
    if (c.line) opt |= PL_LEGEND_LINE;
    if (c.points) opt |= PL_LEGEND_SYMBOL;
    opts.push_back(opt), colors.push_back(c.color), styles.push_back(c.line_style),
        widths.push_back(2.0);
    symbol_colors.push_back(c.color), symbol_scales.push_back(1.0), symbol_numbers.push_back(1);
    texts.push_back(c.label.c_str()), symbols.push_back(glyph(c.symbol));
  }
  const auto n = static_cast<PLINT>(texts.size());
  const PLFLT text_scale = 0.8, text_spacing = 1.8, plot_width = 0.05;

  plsdev("pngcairo");
  plsfnam(path.c_str());
  plspage(0, 0, layout.width, layout.height, 0, 0);
  plscmap0(kRed, kGreen, kBlue, 9);
  plinit();
  pladv(0);
  // The legend's width, measured by drawing it in the background colour over the empty page
  // (PLplot reports a legend's size only once drawn; everything else is drawn over it).
  PLFLT legend_page_width = 0;
  if (n > 0) {
    plvpor(0, 1, 0, 1);
    plwind(0, 1, 0, 1);
    std::vector<PLINT> background(texts.size(), 0);
    PLFLT w = 0, h = 0;
    pllegend(&w, &h, 0, PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE, 0, 0, plot_width,
             0, 0, 1, 0, 0, n, opts.data(), 1.0, text_scale, text_spacing, 0.0, background.data(),
             texts.data(), nullptr, nullptr, nullptr, nullptr, background.data(), styles.data(),
             widths.data(), background.data(), symbol_scales.data(), symbol_numbers.data(),
             symbols.data());
    legend_page_width = w;
  }
  plvsta();
  PLFLT vx0 = 0, vx1 = 1, vy0 = 0, vy1 = 1;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  // The title over the axes and the legend together (it is often the wider of the two).
  plvpor(vx0, n > 0 ? 0.99 : vx1, vy0, vy1);
  plcol0(1);
  if (f.subtitle.empty()) {
    plmtex("t", 2.0, 0.5, 0.5, f.title.c_str());
  } else {
    plmtex("t", 2.9, 0.5, 0.5, f.title.c_str());
    plschr(0, 0.8);
    plmtex("t", 1.3, 0.5, 0.5, f.subtitle.c_str());
    plschr(0, 1.0);
  }
  const PLFLT legend_gap = 0.02; // between the axes and the legend, page fractions
  if (n > 0) vx1 = std::max(vx0 + 0.3, 1.0 - 0.01 - legend_page_width - legend_gap);
  plvpor(vx0, vx1, vy0, vy1);
  plwind(x_lo, x_hi, y_lo, y_hi);
  layout.data = {vx0 * layout.width, (1 - vy1) * layout.height, vx1 * layout.width,
                 (1 - vy0) * layout.height};
  auto to_pixel = [&](double x, double y) {
    return std::make_pair(
        layout.data.left + (x - x_lo) / (x_hi - x_lo) * (layout.data.right - layout.data.left),
        layout.data.bottom - (y - y_lo) / (y_hi - y_lo) * (layout.data.bottom - layout.data.top));
  };
  plcol0(1);
  plwidth(1.0);
  const std::string x_options = std::string("bcnst") + (f.log_x ? "l" : "");
  const std::string y_options = std::string("bcnstv") + (f.log_y ? "l" : "");
  plbox(x_options.c_str(), 0, 0, y_options.c_str(), 0, 0);
  // The x label 3.8 character heights below the axis (pllab's 3.2 lets a superscript such as
  // (m/k)^1/2 touch the tick numbers).
  plmtex("b", 3.8, 0.5, 0.5, with_exponent(f.x_label, layout.x_exponent).c_str());
  pllab("", with_exponent(f.y_label, layout.y_exponent).c_str(), "");

  for (const auto& c : f.curves) {
    const Polyline p = vertices(c, f, x_scale, y_scale);
    for (const auto* xs : {&p.x, &p.extension_x}) {
      const auto& ys = xs == &p.x ? p.y : p.extension_y;
      for (std::size_t i = 0; i < xs->size(); ++i)
        if ((*xs)[i] >= x_lo && (*xs)[i] <= x_hi && ys[i] >= y_lo && ys[i] <= y_hi)
          layout.points.push_back(to_pixel((*xs)[i], ys[i]));
    }
    plcol0(c.color);
    if (c.line) {
      plwidth(2.0);
      if (p.x.size() > 1) {
        pllsty(c.line_style);
        plline(static_cast<PLINT>(p.x.size()), p.x.data(), p.y.data());
      }
      if (p.extension_x.size() > 1) {
        // Long dashes (4 mm on, 2.5 mm off): PLplot's style 2 reads as solid at print size.
        const PLINT mark[] = {4000}, space[] = {2500};
        plstyl(1, mark, space);
        plline(static_cast<PLINT>(p.extension_x.size()), p.extension_x.data(),
               p.extension_y.data());
      }
      pllsty(1);
      plwidth(1.0);
    }
    if (c.points && !p.x.empty())
      plstring(static_cast<PLINT>(p.x.size()), p.x.data(), p.y.data(), glyph(c.symbol));
    if (!c.y_error.empty() && !f.log_y) {
      std::vector<PLFLT> ex, lo, hi;
      for (std::size_t i = 0; i < c.x.size(); ++i)
        if (std::isfinite(c.y_error[i]) && std::isfinite(c.y[i]))
          ex.push_back(transform(c.x[i], f.log_x) * x_scale),
              lo.push_back((c.y[i] - c.y_error[i]) * y_scale),
              hi.push_back((c.y[i] + c.y_error[i]) * y_scale);
      if (!ex.empty()) plerry(static_cast<PLINT>(ex.size()), ex.data(), lo.data(), hi.data());
    }
  }
  if (n > 0) {
    std::vector<PLINT> text_colors(texts.size(), 1);
    PLFLT legend_width = 0, legend_height = 0;
    plcol0(1);
    // Placed on the page (one subpage): its top-left corner beside the axes' top-right one.
    pllegend(&legend_width, &legend_height, 0,
             PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE | PL_POSITION_SUBPAGE,
             vx1 + legend_gap, 1 - vy1, plot_width, 0, 0, 1, 0, 0, n, opts.data(), 1.0, text_scale,
             text_spacing, 0.0, text_colors.data(), texts.data(), nullptr, nullptr, nullptr,
             nullptr, colors.data(), styles.data(), widths.data(), symbol_colors.data(),
             symbol_scales.data(), symbol_numbers.data(), symbols.data());
    layout.legend.left = layout.data.right + legend_gap * layout.width;
    layout.legend.top = layout.data.top;
    layout.legend.right = layout.legend.left + legend_width * layout.width;
    layout.legend.bottom = layout.legend.top + legend_height * layout.height;
  }
  plend();
  return layout;
}

#else
Layout save_png(const Figure&, const std::string& path) {
  throw std::runtime_error(std::string(kPlotsMissing) + ": " + path + " was not drawn");
}
#endif

int axis_exponent(double lo, double hi) {
  const double largest = std::max(std::fabs(lo), std::fabs(hi));
  if (!(largest > 0) || !std::isfinite(largest) || (largest >= 0.1 && largest < 1e5)) return 0;
  return static_cast<int>(std::floor(std::log10(largest)));
}

int palette_color(std::size_t k) {
  return 2 + static_cast<int>(k % 7);
}

} // namespace perigran::analysis
