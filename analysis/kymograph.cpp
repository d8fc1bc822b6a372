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
  p.z_edges = f.z_edges;
  p.bins = f.bins;
  const std::int64_t B = f.bins;
  const std::size_t rows = f.t.size();
  const double dz = p.L / static_cast<double>(B);
  // Per row, in the chosen frame: the counts and the sums of u (to average blocks by weight).
  std::vector<double> count(rows * B), u_sum(rows * B);
  for (std::size_t i = 0; i < rows * B; ++i) {
    count[i] = f.count[i];
    u_sum[i] = f.count[i] > 0 ? f.count[i] * f.mean_vz[i] : 0.0;
  }
  if (o.frame == KymographFrame::wave) {
    count = to_wave_frame(count, f.t, B, p.L, p.c);
    u_sum = to_wave_frame(u_sum, f.t, B, p.L, p.c);
  }
  const std::size_t block =
      std::max<std::size_t>(1, (rows + o.max_rows - 1) / static_cast<std::size_t>(o.max_rows));
  const double u_scale = p.c > 0 ? 1.0 / p.c : 1.0;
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
      if (o.field == KymographField::count)
        p.value.push_back(n / static_cast<double>(last - first) / dz);
      else
        p.value.push_back(n > 0 ? u / n * u_scale : std::numeric_limits<double>::quiet_NaN());
    }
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

void draw_diagram(const KymographPanel& p, const KymographOptions& o, double lo, double hi,
                  bool axis_titles) {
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
  if (o.events && !p.crossing_t.empty()) {
    // Ticks on the time axis: red along the wave, blue against it.
    for (std::size_t i = 0; i < p.crossing_t.size(); ++i) {
      plcol0(p.crossing_direction[i] > 0 ? 2 : 3);
      const PLFLT x[2] = {0, 0.012 * p.L}, y[2] = {p.crossing_t[i], p.crossing_t[i]};
      plline(2, x, y);
    }
    plcol0(1);
  }
  const char* x_title = o.frame == KymographFrame::wave ? "#gz = (z + ct) mod L" : "z";
  pllab(axis_titles ? x_title : "", axis_titles ? "t" : "", p.title.c_str());
}

void draw_colour_bar(double lo, double hi, KymographField field) {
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
  plcol0(1);
  plcolorbar(&width, &height, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.02, 0.0,
             0.03, 0.8, 0, 1, 1, 0.0, 0.0, 0, 0.0, 1, label_opts, labels, 1, axis_opts, ticks,
             sub_ticks, n_values, values);
}

void draw_crossings(const KymographPanel& p) {
  const std::vector<double> crossed = cumulative_crossings(p.crossing_direction);
  const std::vector<double> flux = integrated_flux(p.series_t, p.series_J);
  double lo = 0, hi = 1;
  for (double v : crossed)
    lo = std::min(lo, v), hi = std::max(hi, v);
  for (double v : flux)
    lo = std::min(lo, v), hi = std::max(hi, v);
  const double t0 = p.t.front(), t1 = p.t.size() > 1 ? p.t.back() : p.t.front() + 1;
  plwind(lo - 0.04 * (hi - lo), hi + 0.04 * (hi - lo), t0, t1);
  plcol0(1);
  plbox("bcnst", 0, 0, "bcstv", 0, 0);
  pllab("spheres", "", "net crossings and \u222BJ dt");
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
  const char* texts[] = {"net crossings of the section", "\u222BJ dt (J = #gSu#di#u / L)"};
  PLFLT lw = 0, lh = 0;
  plcol0(1);
  pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE, 0.02, 0.02, 0.06, 0, 1, 1, 0, 0,
           2, opts, 0.8, 0.6, 1.5, 0.0, text_colors, texts, nullptr, nullptr, nullptr, nullptr,
           colors, styles, widths, nullptr, nullptr, nullptr, nullptr);
}

} // namespace

void save_kymograph(const std::vector<KymographPanel>& panels, const KymographOptions& o,
                    const std::string& png) {
  if (panels.empty()) throw std::runtime_error(png + ": no runs to draw");
  const auto [lo, hi] = value_range(panels, o.field);
  const bool single = panels.size() == 1;
  const int cols =
      single ? 1 : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(panels.size()))));
  const int rows = single ? 1 : static_cast<int>((panels.size() + cols - 1) / cols);
  const PLINT kRed[] = {255, 0, 215, 31}, kGreen[] = {255, 0, 48, 119}, kBlue[] = {255, 0, 39, 180};
  plsdev("pngcairo");
  plsfnam(png.c_str());
  plspage(0, 0, single ? (o.events ? 1300 : 1000) : 360 * cols + 240,
          single ? 800 : 300 * rows + 120, 0, 0);
  plscmap0(kRed, kGreen, kBlue, 4);
  viridis();
  plinit();
  pladv(0);
  if (single) {
    const double right = o.events ? 0.55 : 0.80;
    plvpor(0.09, right, 0.12, 0.93);
    draw_diagram(panels[0], o, lo, hi, true);
    draw_colour_bar(lo, hi, o.field);
    if (o.events) {
      plvpor(0.72, 0.97, 0.12, 0.93);
      draw_crossings(panels[0]);
    }
  } else {
    plschr(0, 0.7);
    const double left = 0.06, right = 0.88, bottom = 0.07, top = 0.95;
    const double w = (right - left) / cols, h = (top - bottom) / rows;
    for (std::size_t k = 0; k < panels.size(); ++k) {
      const int c = static_cast<int>(k % cols), r = static_cast<int>(k / cols);
      plvpor(left + c * w + 0.035, left + (c + 1) * w - 0.01, top - (r + 1) * h + 0.05,
             top - r * h - 0.03);
      draw_diagram(panels[k], o, lo, hi, r == rows - 1 && c == 0);
    }
    plvpor(left, right, bottom, top);
    draw_colour_bar(lo, hi, o.field);
  }
  plend();
}

#else
void save_kymograph(const std::vector<KymographPanel>&, const KymographOptions&,
                    const std::string& png) {
  throw std::runtime_error(std::string(kPlotsMissing) + ": " + png + " was not drawn");
}
#endif

} // namespace perigran::analysis
