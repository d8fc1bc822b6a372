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

// Glyphs in a PLplot string (UTF-8 code points, its #u / #d / #g escapes left out).
std::size_t glyph_count(const std::string& s) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '#' && i + 1 < s.size() && (s[i + 1] == 'u' || s[i + 1] == 'd')) {
      ++i;
      continue;
    }
    if (s[i] == '#' && i + 1 < s.size() && s[i + 1] == 'g') continue; // #gz: one glyph, z
    n += (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80;
  }
  return n;
}

// The text broken at spaces into lines of at most `most` glyphs (a longer word keeps its line).
std::vector<std::string> wrap(const std::string& text, std::size_t most) {
  std::vector<std::string> lines;
  std::string line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    if (!line.empty() && glyph_count(line) + 1 + glyph_count(word) > most)
      lines.push_back(line), line.clear();
    line += (line.empty() ? "" : " ") + word;
    word.clear();
  };
  for (char ch : text) {
    if (ch == ' ')
      flush_word();
    else
      word += ch;
  }
  flush_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// A tick step of 1, 2 or 5 × 10^k giving at most `most` intervals over span.
double nice_step(double span, int most) {
  const double raw = span / std::max(most, 1), decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= raw * (1 - 1e-9)) return m * decade;
  return 10 * decade;
}

// A linear axis's numbers: multiples of step, with as many decimals as the step needs, and a
// true minus sign.
std::string tick_text(double value, double step) {
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  double v = std::round(value / step) * step;
  if (std::fabs(v) < 1e-9 * step) v = 0;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, std::fabs(v));
  return (v < 0 ? "\u2212" : "") + std::string(buffer);
}

std::vector<std::string> tick_texts(double lo, double hi, double step) {
  std::vector<std::string> out;
  for (double k = std::ceil(lo / step - 1e-9); k <= std::floor(hi / step + 1e-9); ++k)
    out.push_back(tick_text(k * step, step));
  return out;
}

struct AxisSteps {
  double x = 0, y = 0;
  // A log axis over more than six decades labels every `*_decades`-th power of ten only (0: a
  // linear axis, or every decade by PLplot's own labels).
  int x_decades = 0, y_decades = 0;
};

void label_ticks(PLINT axis, PLFLT value, char* label, PLINT length, PLPointer data) {
  const auto* steps = static_cast<const AxisSteps*>(data);
  const int decades = axis == PL_X_AXIS ? steps->x_decades : steps->y_decades;
  if (decades > 0) { // value is log10 of the number
    const long power = std::lround(value);
    const bool shown = std::abs(value - static_cast<double>(power)) < 1e-6 && power % decades == 0;
    std::snprintf(label, static_cast<std::size_t>(length), "%s",
                  shown ? ("10#u" + std::to_string(power) + "#d").c_str() : "");
    return;
  }
  const std::string text = tick_text(value, axis == PL_X_AXIS ? steps->x : steps->y);
  std::snprintf(label, static_cast<std::size_t>(length), "%s", text.c_str());
}
} // namespace

double character_height_mm(int width_px, double print_mm, double points) {
  PLFLT x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  plgspa(&x0, &x1, &y0, &y1);
  const double px_per_mm = width_px / (x1 - x0);
  // pngcairo draws a character height of h as digits (and capitals) h tall: 0.729 of the em.
  const double digit_px = points * (25.4 / 72) * kDigitEm * width_px / print_mm;
  return digit_px / px_per_mm;
}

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
  // PLplot labels a log axis at its powers of ten only: one that holds fewer than two of them is
  // widened to whole decades, so that its numbers are there to read.
  auto whole_decades = [](bool log, double& lo, double& hi) {
    if (log && std::floor(hi) - std::ceil(lo) < 1) lo = std::floor(lo), hi = std::ceil(hi);
    if (log && hi - lo < 1) hi = lo + 1;
  };
  if (!(f.x_min < f.x_max)) whole_decades(f.log_x, x_lo, x_hi);
  if (!(f.y_min < f.y_max)) whole_decades(f.log_y, y_lo, y_hi);
  // A power of ten goes into the axis label; the axis then shows value / 10^exponent.
  Layout layout;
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
  std::size_t widest_label = 0;
  for (const auto& c : f.curves) {
    if (c.label.empty()) continue;
    PLINT opt = 0;
    if (c.line) opt |= PL_LEGEND_LINE;
    if (c.points) opt |= PL_LEGEND_SYMBOL;
    opts.push_back(opt), colors.push_back(c.color), styles.push_back(c.line_style),
        widths.push_back(2.0);
    symbol_colors.push_back(c.color), symbol_scales.push_back(1.0), symbol_numbers.push_back(1);
    texts.push_back(c.label.c_str()), symbols.push_back(glyph(c.symbol));
    widest_label = std::max(widest_label, glyph_count(c.label));
  }
  const auto n = static_cast<PLINT>(texts.size());

  // Everything is measured in the text's character height h (pixels; PLplot's character height,
  // which pngcairo draws as the digits' height): text at kTextPoints when the image is printed
  // one column wide, titles a little larger. An average glyph is taken as 0.85 h wide (DejaVu
  // Sans: about 0.6 em, the em 1.37 h), a digit 0.88 h.
  const int W = 960;
  const double h = kTextPoints * (25.4 / 72) * kDigitEm * W / kColumnMm,
               title_h = kTitlePoints / kTextPoints * h;
  const double glyph_w = 0.85 * h, digit_w = 0.88 * h, edge = 0.6 * h;
  const double line_step = 1.35; // between lines of text, in character heights
  const double label_step = 2.1; // between an axis label's lines (super- and subscripts)
  const auto fits = [&](double px, double height) {
    return static_cast<std::size_t>(std::max(8.0, px / (0.85 * height)));
  };
  std::vector<std::string> title = wrap(f.title, fits(W - 2 * edge, title_h));
  const std::vector<std::string> subtitle = wrap(f.subtitle, fits(W - 2 * edge, h));
  const double top_px =
      edge + title.size() * line_step * title_h + subtitle.size() * line_step * h + 0.5 * h;

  // The legend below the axes' labels, in as many columns as its widest entry allows (at most
  // three): a 3 h line sample, its text and a 1.5 h gap.
  const double sample_w = 3.0 * h, entry_w = sample_w + 1.5 * h + widest_label * glyph_w + 1.5 * h;
  const int legend_columns =
      n == 0 ? 0 : std::clamp(static_cast<int>((W - 2 * edge) / entry_w), 1, std::min<int>(n, 3));
  const int legend_rows = n == 0 ? 0 : (n + legend_columns - 1) / legend_columns;
  const double legend_spacing = 1.5; // character heights per legend row
  const double legend_px = legend_rows * legend_spacing * h;

  // Ticks: as many as their numbers have room for (at most six intervals).
  const double data_h = 470;
  std::vector<std::string> x_numbers, y_numbers;
  AxisSteps steps;
  double x_number_w = 4 * digit_w, y_number_w = 4.5 * digit_w; // log axes: 10 to a power
  if (!f.log_y) {
    steps.y = nice_step(y_hi - y_lo, std::clamp(static_cast<int>(data_h / (2.8 * h)), 2, 6));
    y_numbers = tick_texts(y_lo, y_hi, steps.y);
    y_number_w = 0;
    for (const auto& t : y_numbers)
      y_number_w = std::max(y_number_w, glyph_count(t) * digit_w);
  }
  const std::vector<std::string> y_label =
      wrap(with_exponent(f.y_label, layout.y_exponent), fits(data_h, h));
  const double left_px =
      edge + static_cast<double>(y_label.size()) * label_step * h + 0.3 * h + y_number_w + 0.8 * h;
  if (!f.log_x) {
    // The widest number decides the spacing; the last one is centred on the axis's right end.
    const double data_w = W - left_px - 3 * digit_w;
    for (int most = 6; most >= 2; --most) {
      steps.x = nice_step(x_hi - x_lo, most);
      x_numbers = tick_texts(x_lo, x_hi, steps.x);
      x_number_w = 0;
      for (const auto& t : x_numbers)
        x_number_w = std::max(x_number_w, glyph_count(t) * digit_w);
      if ((x_hi - x_lo) / steps.x * (x_number_w + 1.5 * h) <= data_w) break;
    }
  }
  const double right_px = edge + std::max(0.5 * x_number_w, 0.5 * h);
  const double data_w = W - left_px - right_px;
  const std::vector<std::string> x_label =
      wrap(with_exponent(f.x_label, layout.x_exponent), fits(data_w, h));
  // Numbers between 1 and 2 h below the axis, the label's first line centred at 3.6 h (room for
  // a superscript such as (m/k)^1/2), the legend 0.6 h below the label's last line.
  const double label_end =
      x_label.empty() ? 2.4 : 3.6 + static_cast<double>(x_label.size() - 1) * label_step + 0.8;
  const double legend_top = top_px + data_h + label_end * h + (n > 0 ? 0.6 * h : 0.0);
  const int H = static_cast<int>(std::ceil(legend_top + legend_px + edge));
  layout.width = W, layout.height = H;

  plsdev("pngcairo");
  plsfnam(path.c_str());
  plspage(0, 0, W, H, 0, 0);
  plscmap0(kRed, kGreen, kBlue, 9);
  plinit();
  pladv(0);
  const double h_mm = character_height_mm(W, kColumnMm, kTextPoints);
  plschr(h_mm, 1.0);
  const double vx0 = left_px / W, vx1 = 1 - right_px / W, vy1 = 1 - top_px / H,
               vy0 = vy1 - data_h / H;
  // Titles: centred on the page, the first line highest.
  plvpor(0, 1, vy0, vy1);
  plcol0(1);
  {
    // Each line's centre, from the image's top; plmtex's displacement is in the current height.
    double centre = edge;
    plschr(h_mm, title_h / h);
    for (const auto& line : title) {
      centre += 0.5 * line_step * title_h;
      plmtex("t", (top_px - centre) / title_h, 0.5, 0.5, line.c_str());
      centre += 0.5 * line_step * title_h;
    }
    plschr(h_mm, 1.0);
    for (const auto& line : subtitle) {
      centre += 0.5 * line_step * h;
      plmtex("t", (top_px - centre) / h, 0.5, 0.5, line.c_str());
      centre += 0.5 * line_step * h;
    }
  }
  plvpor(vx0, vx1, vy0, vy1);
  plwind(x_lo, x_hi, y_lo, y_hi);
  layout.data = {vx0 * W, (1 - vy1) * H, vx1 * W, (1 - vy0) * H};
  auto to_pixel = [&](double x, double y) {
    return std::make_pair(
        layout.data.left + (x - x_lo) / (x_hi - x_lo) * (layout.data.right - layout.data.left),
        layout.data.bottom - (y - y_lo) / (y_hi - y_lo) * (layout.data.bottom - layout.data.top));
  };
  plcol0(1);
  plwidth(1.0);
  plslabelfunc(label_ticks, &steps);
  // A log axis over many decades: at most six labels, through label_ticks.
  auto every = [](bool log, double lo, double hi) {
    return log && hi - lo > 6 ? static_cast<int>(std::ceil((hi - lo) / 6)) : 0;
  };
  steps.x_decades = every(f.log_x, x_lo, x_hi), steps.y_decades = every(f.log_y, y_lo, y_hi);
  const std::string x_options =
      std::string("bcnst") + (f.log_x ? (steps.x_decades ? "lo" : "l") : "o");
  const std::string y_options =
      std::string("bcnstv") + (f.log_y ? (steps.y_decades ? "lo" : "l") : "o");
  plbox(x_options.c_str(), f.log_x ? 0 : steps.x, 0, y_options.c_str(), f.log_y ? 0 : steps.y, 0);
  plslabelfunc(nullptr, nullptr);
  for (std::size_t i = 0; i < x_label.size(); ++i)
    plmtex("b", 3.6 + i * label_step, 0.5, 0.5, x_label[i].c_str());
  // The y label's lines outward from the numbers, the first line outermost.
  const double y_first = (0.8 * h + y_number_w + 0.3 * h) / h + 0.7;
  for (std::size_t i = 0; i < y_label.size(); ++i)
    plmtex("l", y_first + (y_label.size() - 1 - i) * label_step, 0.5, 0.5, y_label[i].c_str());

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
    // On the page, centred across it, its top legend_top below the image's top.
    plvpor(0, 1, 0, 1);
    plwind(0, 1, 0, 1);
    pllegend(&legend_width, &legend_height, PL_LEGEND_ROW_MAJOR,
             PL_POSITION_TOP | PL_POSITION_INSIDE, 0, legend_top / H, sample_w / W, 0, 0, 1,
             legend_rows, legend_columns, n, opts.data(), 1.0, 1.0, legend_spacing, 0.0,
             text_colors.data(), texts.data(), nullptr, nullptr, nullptr, nullptr, colors.data(),
             styles.data(), widths.data(), symbol_colors.data(), symbol_scales.data(),
             symbol_numbers.data(), symbols.data());
    layout.legend.left = 0.5 * W * (1 - legend_width);
    layout.legend.right = 0.5 * W * (1 + legend_width);
    layout.legend.top = legend_top;
    layout.legend.bottom = legend_top + legend_height * H;
  }
  plend();
  return layout;
}

#else
double character_height_mm(int, double, double) {
  return 0;
}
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
