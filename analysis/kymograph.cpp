#include "analysis/kymograph.h"

#include "analysis/plots.h"

#ifdef PERIGRAN_HAVE_PLPLOT
#include <plplot.h>
#endif

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace perigran::analysis {

namespace {

double attribute_number(const RunFileContents& c, const std::string& name,
                        const std::string& path) {
  const std::string v = c.attribute(name);
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(path + ": /scene attribute " + name + " = \"" + v +
                           "\", expected a finite number");
}

std::int64_t shift_bins(double t, double c, double L, std::int64_t bins) {
  const double shift = std::fmod(c * t, L) / (L / static_cast<double>(bins));
  const auto k = static_cast<std::int64_t>(std::nearbyint(shift)) % bins;
  return k < 0 ? k + bins : k;
}

} // namespace

std::vector<double> to_wave_frame(const std::vector<double>& value, const std::vector<double>& t,
                                  std::int64_t bins, double L, double c) {
  std::vector<double> out(value.size());
  for (std::size_t row = 0; row < t.size(); ++row) {
    const std::int64_t k = shift_bins(t[row], c, L, bins);
    for (std::int64_t j = 0; j < bins; ++j)
      out[row * bins + j] = value[row * bins + (j - k + bins) % bins];
  }
  return out;
}

std::int64_t kymograph_bins(double L, std::int64_t stored, const KymographOptions& o) {
  const std::int64_t wanted =
      o.bins > 0 ? o.bins
                 : std::max<std::int64_t>(1, std::llround(L / std::max(o.bin_width, 1e-9)));
  return std::clamp<std::int64_t>(wanted, 1, std::max<std::int64_t>(stored, 1));
}

std::vector<double> merge_bins(const std::vector<double>& value, std::size_t rows,
                               std::int64_t stored, std::int64_t bins) {
  std::vector<double> out(rows * bins, 0.0);
  for (std::int64_t j = 0; j < stored; ++j) {
    // The bin holding stored bin j's centre, (j + 1/2) / stored of the way along.
    const std::int64_t k = std::min(bins - 1, (2 * j + 1) * bins / (2 * stored));
    for (std::size_t r = 0; r < rows; ++r)
      out[r * bins + k] += value[r * stored + j];
  }
  return out;
}

std::vector<double> box_smooth(const std::vector<double>& value, std::size_t rows,
                               std::int64_t bins, int width) {
  if (width <= 1) return value;
  const int below = (width - 1) / 2, above = width / 2;
  // Along z first (periodic), then along t (the window cut at the first and last rows).
  std::vector<double> along_z(value.size()), out(value.size());
  for (std::size_t r = 0; r < rows; ++r)
    for (std::int64_t j = 0; j < bins; ++j) {
      double sum = 0;
      for (int d = -below; d <= above; ++d)
        sum += value[r * bins + ((j + d) % bins + bins) % bins];
      along_z[r * bins + j] = sum / width;
    }
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t first = r >= static_cast<std::size_t>(below) ? r - below : 0,
                      last = std::min(rows - 1, r + above);
    for (std::int64_t j = 0; j < bins; ++j) {
      double sum = 0;
      for (std::size_t q = first; q <= last; ++q)
        sum += along_z[q * bins + j];
      out[r * bins + j] = sum / static_cast<double>(last - first + 1);
    }
  }
  return out;
}

std::vector<double> cumulative_crossings(const std::vector<int>& direction) {
  std::vector<double> out;
  out.reserve(direction.size());
  double sum = 0;
  for (int d : direction)
    out.push_back(sum += d);
  return out;
}

std::vector<double> integrated_flux(const std::vector<double>& t, const std::vector<double>& J) {
  std::vector<double> out(t.size(), 0.0);
  for (std::size_t i = 1; i < t.size(); ++i)
    out[i] = out[i - 1] + 0.5 * (J[i] + J[i - 1]) * (t[i] - t[i - 1]);
  return out;
}

KymographPanel load_kymograph(const std::string& run_h5, const KymographOptions& o,
                              const std::string& title) {
  const RunFields f = read_run_fields(run_h5, o.t_from, o.t_to);
  if (f.t.empty())
    throw std::runtime_error(run_h5 + ": no rows of /fields between t = " +
                             std::to_string(o.t_from) + " and " + std::to_string(o.t_to));
  const RunFileContents c = read_run_file(run_h5);
  KymographPanel p;
  p.title = title;
  p.L = attribute_number(c, "tube.length", run_h5);
  p.c = attribute_number(c, "c", run_h5);
  p.stored_bins = f.bins;
  const std::int64_t stored = f.bins;
  const std::size_t rows = f.t.size();
  // Per row, in the chosen frame: the counts and the sums of u (to average blocks by weight),
  // shifted into the wave frame at the stored resolution, then merged into the diagram's bins.
  std::vector<double> count(rows * stored), u_sum(rows * stored), width(stored);
  for (std::size_t i = 0; i < rows * stored; ++i) {
    count[i] = f.count[i];
    u_sum[i] = f.count[i] > 0 ? f.count[i] * f.mean_vz[i] : 0.0;
  }
  if (o.frame == KymographFrame::wave) {
    count = to_wave_frame(count, f.t, stored, p.L, p.c);
    u_sum = to_wave_frame(u_sum, f.t, stored, p.L, p.c);
  }
  const std::int64_t B = kymograph_bins(p.L, stored, o);
  p.bins = B;
  count = merge_bins(count, rows, stored, B);
  u_sum = merge_bins(u_sum, rows, stored, B);
  for (std::int64_t j = 0; j < stored; ++j)
    width[j] = p.L / static_cast<double>(stored);
  const std::vector<double> bin_length = merge_bins(width, 1, stored, B); // a merged bin's length
  p.z_edges.assign(1, 0.0);
  for (std::int64_t k = 0; k < B; ++k)
    p.z_edges.push_back(p.z_edges.back() + bin_length[k]);
  const std::size_t block =
      std::max<std::size_t>(1, (rows + o.max_rows - 1) / static_cast<std::size_t>(o.max_rows));
  const double u_scale = p.c > 0 ? 1.0 / p.c : 1.0;
  std::vector<double> n_rows, u_rows; // per drawn row: mean count and mean sum of u per bin
  for (std::size_t first = 0; first < rows; first += block) {
    const std::size_t last = std::min(rows, first + block);
    double t_sum = 0;
    for (std::size_t r = first; r < last; ++r)
      t_sum += f.t[r];
    p.t.push_back(t_sum / static_cast<double>(last - first));
    for (std::int64_t j = 0; j < B; ++j) {
      double n = 0, u = 0;
      for (std::size_t r = first; r < last; ++r)
        n += count[r * B + j], u += u_sum[r * B + j];
      n_rows.push_back(n / static_cast<double>(last - first));
      u_rows.push_back(u / static_cast<double>(last - first));
    }
  }
  n_rows = box_smooth(n_rows, p.t.size(), B, o.smooth);
  u_rows = box_smooth(u_rows, p.t.size(), B, o.smooth);
  for (std::size_t i = 0; i < n_rows.size(); ++i) {
    const double n = n_rows[i];
    if (o.field == KymographField::count)
      p.value.push_back(n / bin_length[i % B]);
    else
      p.value.push_back(n > 0 ? u_rows[i] / n * u_scale : std::numeric_limits<double>::quiet_NaN());
  }
  if (o.events) {
    for (const auto& e : c.crossings)
      if (e.t >= f.t.front() && e.t <= f.t.back()) {
        p.crossing_t.push_back(e.t);
        p.crossing_direction.push_back(e.direction);
      }
    for (std::size_t i = 0; i < c.t.size(); ++i)
      if (c.t[i] >= f.t.front() && c.t[i] <= f.t.back()) {
        p.series_t.push_back(c.t[i]);
        p.series_J.push_back(c.J[i]);
      }
  }
  return p;
}

#ifdef PERIGRAN_HAVE_PLPLOT
namespace {

void viridis() {
  // Five stops of matplotlib's viridis, interpolated in RGB.
  PLFLT pos[] = {0.0, 0.25, 0.5, 0.75, 1.0};
  PLFLT r[] = {68 / 255.0, 59 / 255.0, 33 / 255.0, 94 / 255.0, 253 / 255.0};
  PLFLT g[] = {1 / 255.0, 82 / 255.0, 145 / 255.0, 201 / 255.0, 231 / 255.0};
  PLFLT b[] = {84 / 255.0, 139 / 255.0, 140 / 255.0, 98 / 255.0, 37 / 255.0};
  plscmap1n(256);
  plscmap1l(1, 5, pos, r, g, b, nullptr);
}

// The colour scale shared by all panels: counts from 0 to their largest; u/c over the 1st–99th
// percentiles, so that one stray sphere does not wash out the map.
std::pair<double, double> value_range(const std::vector<KymographPanel>& panels,
                                      KymographField field) {
  std::vector<double> all;
  for (const auto& p : panels)
    for (double v : p.value)
      if (std::isfinite(v)) all.push_back(v);
  if (all.empty()) return {0, 1};
  std::sort(all.begin(), all.end());
  if (field == KymographField::count) return {0.0, std::max(all.back(), 1e-12)};
  const double lo = all[all.size() / 100], hi = all[all.size() - 1 - all.size() / 100];
  return lo < hi ? std::make_pair(lo, hi) : std::make_pair(lo - 0.5, lo + 0.5);
}

// Character sizes in pixels, for margins measured in characters: PLplot's character height and
// the width of a digit in pngcairo's sans font.
struct Text {
  double height = 10, digit = 7;
  int width = 0, page_height = 0;
  double fx(double px) const { return px / width; }       // pixels to a page fraction, across
  double fy(double px) const { return px / page_height; } // and upward
};

Text text_metrics(int width, int height) {
  PLFLT def = 0, ht = 0, x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  plgchr(&def, &ht);
  plgspa(&x0, &x1, &y0, &y1);
  Text t;
  t.width = width, t.page_height = height;
  t.height = ht / (y1 - y0) * height;
  t.digit = 0.88 * t.height; // DejaVu Sans: a digit is 0.64 em, the em 1.37 heights
  return t;
}

// Characters in the widest number of an axis over [lo, hi] (PLplot's own ticks).
int number_chars(double lo, double hi) {
  const double largest = std::max({std::fabs(lo), std::fabs(hi), 1.0});
  int chars = static_cast<int>(std::floor(std::log10(largest))) + 1;
  if (hi - lo < 5) chars += 2; // ticks at tenths: "0.5"
  if (lo < 0) chars += 1;
  return chars;
}

// A tick step of 1, 2 or 5 × 10^k giving at most `most` intervals over span.
double tick_step(double span, int most) {
  const double raw = span / most, decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * decade >= raw) return m * decade;
  return 10 * decade;
}

PixelBox viewport_pixels(const Text& m) {
  PLFLT x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  plgvpd(&x0, &x1, &y0, &y1);
  return {x0 * m.width, (1 - y1) * m.page_height, x1 * m.width, (1 - y0) * m.page_height};
}

std::size_t glyphs(const std::string& s) { // UTF-8 code points
  std::size_t n = 0;
  for (unsigned char ch : s)
    n += (ch & 0xC0) != 0x80;
  return n;
}

// Draws one diagram in the current viewport; records its boxes (the axis titles when asked).
void draw_diagram(const KymographPanel& p, const KymographOptions& o, double lo, double hi,
                  bool x_title, bool y_title, const Text& m, KymographLayout& layout) {
  const double t0 = p.t.front(), t1 = p.t.size() > 1 ? p.t.back() : p.t.front() + 1;
  plwind(0, p.L, t0, t1);
  const auto nx = static_cast<PLINT>(p.bins), ny = static_cast<PLINT>(p.t.size());
  std::vector<std::vector<PLFLT>> columns(p.bins, std::vector<PLFLT>(p.t.size()));
  std::vector<const PLFLT*> pointers(p.bins);
  const double below = lo - 1 - std::fabs(lo); // not drawn: outside [zmin, zmax]
  for (std::int64_t j = 0; j < p.bins; ++j) {
    for (std::size_t r = 0; r < p.t.size(); ++r) {
      const double v = p.value[r * p.bins + j];
      columns[j][r] = std::isfinite(v) ? std::clamp(v, lo, hi) : below;
    }
    pointers[j] = columns[j].data();
  }
  plimagefr(pointers.data(), nx, ny, 0, p.L, t0, t1, lo, hi, lo, hi, nullptr, nullptr);
  plcol0(1);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  // Ticks on the time axis, red along the wave, blue against it, while they can be told apart:
  // thousands of them merge into a bar over the diagram's first column, and the crossings panel
  // beside the diagram shows them all anyway.
  if (o.events && !p.crossing_t.empty() && p.crossing_t.size() <= kMostCrossingTicks) {
    for (std::size_t i = 0; i < p.crossing_t.size(); ++i) {
      plcol0(p.crossing_direction[i] > 0 ? 2 : 3);
      const PLFLT x[2] = {0, 0.012 * p.L}, y[2] = {p.crossing_t[i], p.crossing_t[i]};
      plline(2, x, y);
    }
    plcol0(1);
  }
  const PixelBox box = viewport_pixels(m);
  const double y_numbers = number_chars(t0, t1) * m.digit;
  const char* x_text = o.frame == KymographFrame::wave ? "#gz = (z + ct) mod L" : "z";
  // Positions in character heights outside the box: numbers at 1.5 below (0.5 left), axis
  // titles beyond them, the title 1.5 above; each text spans half a height about its position.
  if (x_title) plmtex("b", 3.2, 0.5, 0.5, x_text);
  const double y_title_disp = (y_numbers + 0.6 * m.height) / m.height + 0.9;
  if (y_title) plmtex("l", y_title_disp, 0.5, 0.5, "t");
  plmtex("t", 1.5, 0.5, 0.5, p.title.c_str());
  const double title_width = glyphs(p.title) * 0.6 * m.height, mid = 0.5 * (box.left + box.right);
  layout.diagrams.push_back(box);
  layout.titles.push_back({mid - title_width / 2, box.top - 2.0 * m.height, mid + title_width / 2,
                           box.top - 1.0 * m.height});
  const double z_half = 0.5 * number_chars(0, p.L) * m.digit; // numbers centred on their ticks
  layout.x_numbers.push_back({box.left - z_half, box.bottom + 1.0 * m.height, box.right + z_half,
                              box.bottom + 2.0 * m.height});
  layout.y_numbers.push_back({box.left - 0.5 * m.height - y_numbers, box.top - 0.5 * m.height,
                              box.left - 0.5 * m.height, box.bottom + 0.5 * m.height});
  if (x_title) {
    const double w = glyphs(x_text) * 0.6 * m.height;
    layout.x_titles.push_back(
        {mid - w / 2, box.bottom + 2.7 * m.height, mid + w / 2, box.bottom + 3.7 * m.height});
  }
  if (y_title) {
    const double x = box.left - y_title_disp * m.height, ym = 0.5 * (box.top + box.bottom);
    layout.y_titles.push_back(
        {x - 0.5 * m.height, ym - 0.5 * m.height, x + 0.5 * m.height, ym + 0.5 * m.height});
  }
}

// The colour bar right of the current viewport; returns its box with numbers and label.
PixelBox draw_colour_bar(double lo, double hi, KymographField field, const Text& m) {
  PLFLT width = 0, height = 0;
  const char* label =
      field == KymographField::count ? "spheres per unit length" : "u / c (along the wave)";
  PLINT label_opts[] = {PL_COLORBAR_LABEL_RIGHT};
  const char* labels[] = {label};
  const char* axis_opts[] = {"bcvtm"};
  PLFLT ticks[] = {0.0};
  PLINT sub_ticks[] = {0};
  PLINT n_values[] = {2};
  PLFLT range[] = {lo, hi};
  const PLFLT* values[] = {range};
  const PixelBox vp = viewport_pixels(m);
  const double vw = vp.right - vp.left, offset = 0.02, bar = 0.03;
  plcol0(1);
  plcolorbar(&width, &height, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, offset,
             0.0, bar, 0.8, 0, 1, 1, 0.0, 0.0, 0, 0.0, 1, label_opts, labels, 1, axis_opts, ticks,
             sub_ticks, n_values, values);
  // Its numbers (up to five characters) and the label, rotated, beyond them.
  const double left = vp.right + offset * vw, right = left + bar * vw + 0.5 * m.height +
                                                      number_chars(lo, hi) * m.digit +
                                                      2.5 * m.height;
  const double h = vp.bottom - vp.top;
  return {left, vp.top + 0.1 * h, right, vp.bottom - 0.1 * h};
}

// Net crossings and ∫ J dt against t, in the current viewport, with a legend below it.
void draw_crossings(const KymographPanel& p, const Text& m, KymographLayout& layout) {
  const std::vector<double> crossed = cumulative_crossings(p.crossing_direction);
  const std::vector<double> flux = integrated_flux(p.series_t, p.series_J);
  double lo = 0, hi = 1;
  for (double v : crossed)
    lo = std::min(lo, v), hi = std::max(hi, v);
  for (double v : flux)
    lo = std::min(lo, v), hi = std::max(hi, v);
  const double t0 = p.t.front(), t1 = p.t.size() > 1 ? p.t.back() : p.t.front() + 1;
  const double x0 = lo - 0.04 * (hi - lo), x1 = hi + 0.04 * (hi - lo);
  plwind(x0, x1, t0, t1);
  // Ticks far enough apart for their numbers: the panel is narrow and the counts reach thousands.
  const PixelBox box = viewport_pixels(m);
  const int chars = number_chars(lo, hi);
  const double number_width = chars * m.digit;
  int intervals =
      std::max(1, static_cast<int>((box.right - box.left) / (number_width + 2 * m.height)));
  intervals = std::min(intervals, 5);
  const double step = tick_step(x1 - x0, intervals);
  plcol0(1);
  plbox("bcnst", step, 2, "bcstv", 0, 0);
  layout.crossings = box;
  layout.crossings_ticks = static_cast<int>(std::floor(x1 / step) - std::ceil(x0 / step)) + 1;
  layout.crossings_number_width = number_width;
  plmtex("b", 3.2, 0.5, 0.5, "spheres");
  plmtex("t", 1.5, 0.5, 0.5, "net crossings and \u222BJ dt");
  if (!crossed.empty()) {
    // A staircase: the count holds until the next crossing.
    std::vector<PLFLT> x{0}, y{t0};
    for (std::size_t i = 0; i < crossed.size(); ++i) {
      x.push_back(x.back()), y.push_back(p.crossing_t[i]);
      x.push_back(crossed[i]), y.push_back(p.crossing_t[i]);
    }
    x.push_back(x.back()), y.push_back(t1);
    plcol0(2);
    plwidth(2);
    plline(static_cast<PLINT>(x.size()), x.data(), y.data());
  }
  if (flux.size() > 1) {
    plcol0(3);
    plwidth(2);
    pllsty(2);
    plline(static_cast<PLINT>(flux.size()), flux.data(), p.series_t.data());
    pllsty(1);
  }
  plwidth(1);
  PLINT opts[] = {PL_LEGEND_LINE, PL_LEGEND_LINE}, colors[] = {2, 3}, styles[] = {1, 2},
        text_colors[] = {1, 1};
  PLFLT widths[] = {2, 2};
  const char* texts[] = {"net crossings", "\u222BJ dt, J = #gSu#di#u / L"};
  PLFLT lw = 0, lh = 0;
  plcol0(1);
  // Below the axis title, outside the data; placed on the page (one subpage), its top-left
  // corner under the panel's left edge.
  const double legend_top = box.bottom + 4.0 * m.height, legend_left = box.left - 5 * m.digit;
  pllegend(&lw, &lh, 0,
           PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE | PL_POSITION_SUBPAGE,
           legend_left / m.width, legend_top / m.page_height, 0.04, 0, 1, 1, 0, 0, 2, opts, 0.8,
           1.0, 1.5, 0.0, text_colors, texts, nullptr, nullptr, nullptr, nullptr, colors, styles,
           widths, nullptr, nullptr, nullptr, nullptr);
  layout.crossings_texts = {std::min(legend_left, box.left - 3 * m.digit), box.top - 2.0 * m.height,
                            std::max(box.right + 0.5 * number_width, legend_left + lw * m.width),
                            legend_top + lh * m.page_height};
}

} // namespace

KymographLayout save_kymograph(const std::vector<KymographPanel>& panels, const KymographOptions& o,
                               const std::string& png) {
  if (panels.empty()) throw std::runtime_error(png + ": no runs to draw");
  const auto [lo, hi] = value_range(panels, o.field);
  const bool single = panels.size() == 1;
  const int cols =
      single ? 1 : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(panels.size()))));
  const int rows = single ? 1 : static_cast<int>((panels.size() + cols - 1) / cols);
  const PLINT kRed[] = {255, 0, 215, 31}, kGreen[] = {255, 0, 48, 119}, kBlue[] = {255, 0, 39, 180};
  KymographLayout layout;
  layout.width = single ? (o.events ? 1300 : 1000) : 400 * cols + 260;
  layout.height = single ? 800 : 340 * rows + 120;
  check_png_path(png);
  plsdev("pngcairo");
  plsfnam(png.c_str());
  plspage(0, 0, layout.width, layout.height, 0, 0);
  plscmap0(kRed, kGreen, kBlue, 4);
  viridis();
  plinit();
  pladv(0);
  // A single run's diagram is a one-column figure; with --events (the crossings panel beside it)
  // and an ensemble's tiles it spans the page.
  const double print_mm = single && !o.events ? kColumnMm : kFullWidthMm;
  plschr(character_height_mm(layout.width, print_mm, kTextPoints), 1.0);
  // Times and counts in plain digits up to 99999 (PLplot would switch to a factor "(x10^4)" at
  // the axis's corner, outside the margins): the margins are sized for them.
  plsxax(6, 0);
  plsyax(6, 0);
  const Text m = text_metrics(layout.width, layout.height);
  // The widest time number decides the left margins.
  double t_lo = HUGE_VAL, t_hi = -HUGE_VAL;
  for (const auto& p : panels)
    t_lo = std::min(t_lo, p.t.front()), t_hi = std::max(t_hi, p.t.back());
  const double y_numbers = number_chars(t_lo, t_hi) * m.digit;
  const double margin = 0.6 * m.height;                                   // from the image's edge
  const double left_of_box = 0.5 * m.height + y_numbers + 2.4 * m.height; // numbers and "t"
  const double below_box = 3.7 * m.height, above_box = 2.0 * m.height;    // x title, title
  if (single) {
    const double left = m.fx(margin + left_of_box);
    const double right = o.events ? 0.53 : 0.80;
    plvpor(left, right, m.fy(margin + below_box), 1 - m.fy(margin + above_box));
    draw_diagram(panels[0], o, lo, hi, true, true, m, layout);
    layout.colour_bar = draw_colour_bar(lo, hi, o.field, m);
    if (o.events) {
      // Below the panel: its axis title and a two-line legend.
      const double bottom = m.fy(margin + below_box + 4.2 * m.height);
      plvpor(0.73, 1 - m.fx(margin + 1.5 * m.height), bottom, 1 - m.fy(margin + above_box));
      draw_crossings(panels[0], m, layout);
    }
  } else {
    // Tiles in character-sized gaps: numbers left of and below each tile, its title above, the
    // axis titles at the left and bottom edges of the grid, the colour bar at the right.
    // Across: the next tile's time numbers and half of this tile's last z number.
    const double gap_x = m.fx(0.5 * m.height + y_numbers + 1.5 * m.digit + 1.0 * m.height);
    const double gap_y = m.fy(2.0 * m.height + above_box + 1.2 * m.height);
    const double left = m.fx(margin + left_of_box), right = 1 - m.fx(260 - margin);
    const double bottom = m.fy(margin + below_box), top = 1 - m.fy(margin + above_box);
    const double w = (right - left + gap_x) / cols, h = (top - bottom + gap_y) / rows;
    for (std::size_t k = 0; k < panels.size(); ++k) {
      const int c = static_cast<int>(k % cols), r = static_cast<int>(k / cols);
      plvpor(left + c * w, left + (c + 1) * w - gap_x, top - (r + 1) * h + gap_y, top - r * h);
      draw_diagram(panels[k], o, lo, hi, r == rows - 1, c == 0, m, layout);
    }
    plvpor(left, right, bottom, top);
    layout.colour_bar = draw_colour_bar(lo, hi, o.field, m);
  }
  plend();
  return layout;
}

#else
KymographLayout save_kymograph(const std::vector<KymographPanel>&, const KymographOptions&,
                               const std::string& png) {
  throw std::runtime_error(std::string(kPlotsMissing) + ": " + png + " was not drawn");
}
#endif

} // namespace perigran::analysis
