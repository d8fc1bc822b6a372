// Figures at the size they are printed: no legend over the data, no text cut off at the image's
// edge, an axis's power of ten in its label (not beside the title), a run's unmeasured stretch
// dashed, and the kymograph's tiles, numbers and panels apart. Checked on the written PNG where
// the pixels tell, and on the layout the drawing reports where they do not. Text is measured at
// print size: tick numbers and legend lines at least 7 pt tall when the image is printed one
// journal column wide (85 mm), or the full page width (175 mm) for the ensemble's tiles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "../print_size.h"
#include "analysis/find_wc.h"
#include "analysis/kymograph.h"
#include "analysis/phase_line.h"
#include "analysis/plots.h"
#include "render/png_io.h"
#include "shell.h"

namespace fs = std::filesystem;
using namespace perigran::analysis;
using perigran::render::Image;

namespace {
perigran::analysis::testing::ScratchRoot scratch("figures");

// A PNG path in a fresh scratch folder of its own.
fs::path png_in(const std::string& folder, const std::string& name) {
  const fs::path dir = scratch(folder);
  fs::create_directories(dir);
  return dir / name;
}

bool is_background(const Image& im, int x, int y) {
  const auto c = im.at(x, y);
  return c.r > 245 && c.g > 245 && c.b > 245;
}

// Pixels within `band` of the image's edge that are not background.
int pixels_at_the_edge(const Image& im, int band = 2) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if ((x < band || y < band || x >= im.width - band || y >= im.height - band) &&
          !is_background(im, x, y))
        ++n;
  return n;
}

// The axes' frame: the longest runs of black pixels across (top and bottom edges) and down.
PixelBox frame(const Image& im) {
  auto black = [&](int x, int y) {
    const auto c = im.at(x, y);
    // Black or its anti-aliased grey (a one-pixel line between pixel centres).
    const int hi = std::max({c.r, c.g, c.b}), lo = std::min({c.r, c.g, c.b});
    return hi < 170 && hi - lo < 20;
  };
  std::vector<int> rows(im.height), cols(im.width);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (black(x, y)) ++rows[y], ++cols[x];
  auto two_largest = [](const std::vector<int>& v) {
    int a = 0;
    for (int i = 0; i < static_cast<int>(v.size()); ++i)
      if (v[i] > v[a]) a = i;
    int b = a == 0 ? 1 : 0;
    for (int i = 0; i < static_cast<int>(v.size()); ++i)
      if (std::abs(i - a) > 5 && v[i] > v[b]) b = i;
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  const auto [top, bottom] = two_largest(rows);
  const auto [left, right] = two_largest(cols);
  return {double(left), double(top), double(right), double(bottom)};
}

// Six curves over the whole data area of a flux-like figure, two of them along its top.
Figure crowded() {
  Figure f;
  f.title = "Flow rate";
  f.x_label = "t";
  f.y_label = "J / J̃";
  for (int k = 0; k < 6; ++k) {
    Curve c;
    for (int i = 0; i <= 200; ++i) {
      const double x = i / 200.0;
      c.x.push_back(x);
      c.y.push_back(k < 2 ? 1.2 - 0.05 * k : (k - 1) * 0.25 * x);
    }
    c.color = palette_color(k);
    c.label = "w = " + std::to_string(2.0 + 0.2 * k);
    f.curves.push_back(c);
  }
  f.x_min = 0, f.x_max = 1, f.y_min = -0.2, f.y_max = 1.3;
  return f;
}
} // namespace

// The palette of analysis/plots.cpp (index 0 the background).
const int kPalette[9][3] = {{255, 255, 255}, {0, 0, 0},      {215, 48, 39},
                            {31, 119, 180},  {44, 160, 44},  {255, 127, 14},
                            {148, 103, 189}, {23, 190, 207}, {127, 127, 127}};

bool colour_near(const Image& im, double px, double py, int colour, int radius = 2) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = static_cast<int>(std::lround(px)) + dx,
                y = static_cast<int>(std::lround(py)) + dy;
      if (!im.contains(x, y)) continue;
      const auto c = im.at(x, y);
      if (std::abs(c.r - kPalette[colour][0]) + std::abs(c.g - kPalette[colour][1]) +
              std::abs(c.b - kPalette[colour][2]) <
          90)
        return true;
    }
  return false;
}

TEST(Figure, TheLegendCoversNoCurve) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  const fs::path png = png_in("legend", "flux.png");
  const Figure f = crowded();
  save_png(f, png.string());
  const Image im = perigran::render::read_png(png);
  // Each curve's colour is found at (or beside) every one of its vertices: nothing is drawn over
  // them. The vertices' pixels come from the frame found in the image and the fixed ranges.
  const PixelBox box = frame(im);
  int hidden = 0, total = 0;
  for (const auto& c : f.curves)
    for (std::size_t i = 0; i < c.x.size(); i += 5) {
      const double px = box.left + c.x[i] * (box.right - box.left),
                   py = box.bottom - (c.y[i] + 0.2) / 1.5 * (box.bottom - box.top);
      if (px < box.left + 3 || px > box.right - 3) continue; // the frame's own black line
      ++total;
      hidden += !colour_near(im, px, py, c.color);
    }
  EXPECT_GT(total, 200);
  EXPECT_EQ(hidden, 0) << "of " << total << " vertices, in the frame " << box.left << ", "
                       << box.top << " – " << box.right << ", " << box.bottom;
}

TEST(Figure, TheLayoutPutsTheLegendBesideTheDataInsideTheImage) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  const Layout l = save_png(crowded(), png_in("layout", "flux.png").string());
  ASSERT_FALSE(l.legend.empty());
  EXPECT_FALSE(l.legend.intersects(l.data));
  EXPECT_GT(l.points.size(), 1000u);
  for (const auto& [x, y] : l.points)
    ASSERT_FALSE(l.legend.contains(x, y)) << x << ", " << y;
  EXPECT_GE(l.legend.left, 0);
  EXPECT_LE(l.legend.right, l.width);
  EXPECT_LE(l.legend.bottom, l.height);
}

TEST(Figure, NoTextReachesTheImageEdge) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  Figure wide = crowded();
  wide.title = "Second moment of the flow rate (strain rate 0.183, density 0.296, rest)";
  wide.curves[0].label = "strain rate 0.183, density 0.296, comoving";
  const fs::path png = png_in("edge", "wide.png");
  save_png(wide, png.string());
  EXPECT_EQ(pixels_at_the_edge(perigran::render::read_png(png)), 0);
}

// χ_J is of order 10^−2: the power of ten belongs in the axis label. PLplot's own factor,
// "(x10^-2)", sits above the y axis's top-left, on the title's line.
TEST(Figure, AnAxisPowerOfTenIsInTheLabelNotBesideTheTitle) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  Figure f;
  f.title = "T";
  f.x_label = "t";
  f.y_label = "χ#dJ#u";
  Curve c;
  for (int i = 0; i <= 100; ++i)
    c.x.push_back(i), c.y.push_back(0.01 + 0.02 * std::sin(i / 10.0) * std::sin(i / 10.0));
  c.color = 2;
  f.curves = {c};
  const fs::path png = png_in("factor", "chi.png");
  const Layout l = save_png(f, png.string());
  EXPECT_EQ(l.y_exponent, -2);
  const Image im = perigran::render::read_png(png);
  const PixelBox box = frame(im);
  int ink = 0;
  for (int y = std::max(0, static_cast<int>(box.top) - 45); y < box.top - 12; ++y)
    for (int x = 0; x < box.left - 2; ++x)
      ink += !is_background(im, x, y);
  EXPECT_EQ(ink, 0) << "something drawn above the y axis, left of the frame at " << box.left;
}

namespace {
// The text size (pt) of each row of ink inside `box` (a legend's lines).
std::vector<double> row_points(const Image& im, const PixelBox& box, double print_mm) {
  std::vector<double> points;
  const int left = static_cast<int>(box.left), right = static_cast<int>(box.right);
  auto row_inked = [&](int y) {
    for (int x = left; x < right; ++x)
      if (perigran::testing::inked(im, x, y)) return true;
    return false;
  };
  for (int y = static_cast<int>(box.top); y < box.bottom;) {
    while (y < box.bottom && !row_inked(y))
      ++y;
    const int top = y;
    while (y < box.bottom && row_inked(y))
      ++y;
    if (y - top >= 3)
      points.push_back(perigran::testing::printed_points(y - top, im.width, print_mm));
  }
  return points;
}
} // namespace

// The tick numbers under the axes and every line of the legend, printed one column wide (85 mm),
// are at least 7 pt: digits at least 0.729 × 7 pt tall.
TEST(Figure, TextPrintsAtLeastSevenPointsOneColumnWide) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  const fs::path png = png_in("print-size", "flux.png");
  const Layout l = save_png(crowded(), png.string());
  const Image im = perigran::render::read_png(png);
  const PixelBox box = frame(im);
  const int digits = perigran::testing::ink_band_height(
      im, static_cast<int>(box.left) - 20, static_cast<int>(box.right) + 20,
      static_cast<int>(box.bottom) + 3, static_cast<int>(box.bottom) + 120);
  ASSERT_GT(digits, 0) << "no tick numbers under the frame at " << box.bottom;
  const double pt =
      perigran::testing::printed_points(digits, im.width, perigran::testing::kColumnMm);
  EXPECT_GE(pt, 7.0) << "tick numbers " << digits << " px tall in an image " << im.width
                     << " px wide";
  ASSERT_FALSE(l.legend.empty());
  const std::vector<double> legend = row_points(im, l.legend, perigran::testing::kColumnMm);
  ASSERT_FALSE(legend.empty());
  for (double p : legend)
    EXPECT_GE(p, 7.0) << "a legend line";
}

TEST(Figure, AStoppedRunIsDashedAfterItsStop) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  Figure f;
  f.title = "J";
  Curve c;
  c.x = {0, 1, 2}, c.y = {1, 1, 1}, c.color = 3, c.measured_until = 1;
  f.curves = {c};
  f.x_min = 0, f.x_max = 2, f.y_min = 0, f.y_max = 2;
  const fs::path png = png_in("dashed", "j.png");
  save_png(f, png.string());
  const Image im = perigran::render::read_png(png);
  const PixelBox box = frame(im);
  const int y = static_cast<int>(std::lround(0.5 * (box.top + box.bottom)));
  auto inked = [&](double from, double to) { // fraction of columns with the curve's colour
    int n = 0, on = 0;
    for (int x = static_cast<int>(from); x < to; ++x, ++n)
      on += colour_near(im, x, y, 3, 0);
    return static_cast<double>(on) / n;
  };
  const double mid = 0.5 * (box.left + box.right);
  EXPECT_GT(inked(box.left + 5, mid - 5), 0.98) << "measured: solid";
  EXPECT_LT(inked(mid + 5, box.right - 5), 0.8) << "after the stop: dashed";
  EXPECT_GT(inked(mid + 5, box.right - 5), 0.3) << "after the stop: drawn";
}

namespace {
// A made-up run: a long one (t to 20000, five-digit numbers) in a short tube with a thousand
// and more crossings of its section.
KymographPanel long_panel(const std::string& title) {
  KymographPanel p;
  p.title = title, p.L = 20, p.c = 1.8, p.bins = 20;
  for (int r = 0; r < 200; ++r) {
    p.t.push_back(100.0 * r);
    for (int j = 0; j < p.bins; ++j)
      p.value.push_back(4 + std::sin(0.3 * j + 0.01 * r));
  }
  for (int i = 0; i < 1500; ++i)
    p.crossing_t.push_back(13.0 * i), p.crossing_direction.push_back(1);
  for (int r = 0; r < 200; ++r)
    p.series_t.push_back(100.0 * r), p.series_J.push_back(0.077);
  return p;
}
} // namespace

TEST(Kymograph, NoNumberOrTitleReachesTheImageEdge) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  KymographOptions o;
  o.events = true;
  const fs::path png = png_in("kymo-edge", "events.png");
  save_kymograph({long_panel("a run")}, o, png.string());
  EXPECT_EQ(pixels_at_the_edge(perigran::render::read_png(png)), 0);
  o.events = false;
  const fs::path tiles = png_in("kymo-edge-tiles", "tiles.png");
  save_kymograph({long_panel("run-000"), long_panel("run-001"), long_panel("run-002")}, o,
                 tiles.string());
  EXPECT_EQ(pixels_at_the_edge(perigran::render::read_png(tiles)), 0);
}

TEST(Kymograph, TheCrossingsPanelsNumbersStandApart) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  KymographOptions o;
  o.events = true;
  const KymographLayout l =
      save_kymograph({long_panel("a run")}, o, (png_in("kymo-ticks", "k.png")).string());
  ASSERT_GE(l.crossings_ticks, 2);
  // Numbers centred on their ticks: neighbours need a number's width and a gap between them.
  const double spacing = (l.crossings.right - l.crossings.left) / (l.crossings_ticks - 1);
  EXPECT_GT(spacing, l.crossings_number_width + 10)
      << l.crossings_ticks << " ticks over " << l.crossings.right - l.crossings.left << " px";
  EXPECT_FALSE(l.crossings_texts.intersects(l.colour_bar));
  EXPECT_LE(l.crossings_texts.right, l.width);
  EXPECT_LE(l.crossings_texts.bottom, l.height);
}

TEST(Kymograph, AnEnsemblesTilesKeepTheirTitlesAndNumbersApart) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  KymographOptions o;
  std::vector<KymographPanel> panels;
  for (int k = 0; k < 5; ++k)
    panels.push_back(long_panel("run-00" + std::to_string(k)));
  const KymographLayout l = save_kymograph(panels, o, (png_in("kymo-tiles", "k.png")).string());
  ASSERT_EQ(l.diagrams.size(), 5u);
  std::vector<std::pair<std::string, PixelBox>> boxes;
  for (std::size_t k = 0; k < 5; ++k) {
    boxes.push_back({"diagram " + std::to_string(k), l.diagrams[k]});
    boxes.push_back({"title " + std::to_string(k), l.titles[k]});
    boxes.push_back({"z numbers " + std::to_string(k), l.x_numbers[k]});
    boxes.push_back({"t numbers " + std::to_string(k), l.y_numbers[k]});
  }
  boxes.push_back({"colour bar", l.colour_bar});
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const PixelBox& b = boxes[i].second;
    EXPECT_TRUE(b.left >= 0 && b.top >= 0 && b.right <= l.width && b.bottom <= l.height)
        << boxes[i].first;
    for (std::size_t j = i + 1; j < boxes.size(); ++j)
      EXPECT_FALSE(b.intersects(boxes[j].second)) << boxes[i].first << " / " << boxes[j].first;
  }
}

namespace {
// The printed size (pt) of the numbers under a diagram or panel: the first row of ink below it.
double numbers_points(const Image& im, const PixelBox& box, double print_mm) {
  const int h = perigran::testing::ink_band_height(
      im, static_cast<int>(box.left) - 10, static_cast<int>(box.right) + 10,
      static_cast<int>(box.bottom) + 3, static_cast<int>(box.bottom) + 120);
  return perigran::testing::printed_points(h, im.width, print_mm);
}
} // namespace

// A single run's diagram is a one-column figure (85 mm); with --events (two panels and the colour
// bar side by side) and an ensemble's tiles (a grid of runs) it is as wide as the page (175 mm).
// Their numbers print at 7 pt or more there.
TEST(Kymograph, NumbersPrintAtLeastSevenPoints) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  using perigran::testing::kColumnMm;
  using perigran::testing::kFullWidthMm;
  KymographOptions o;
  const fs::path one = png_in("kymo-print", "one.png");
  KymographLayout l = save_kymograph({long_panel("a run")}, o, one.string());
  Image im = perigran::render::read_png(one);
  EXPECT_GE(numbers_points(im, l.diagrams[0], kColumnMm), 7.0) << "one diagram";
  o.events = true;
  const fs::path events = png_in("kymo-print-events", "events.png");
  l = save_kymograph({long_panel("a run")}, o, events.string());
  im = perigran::render::read_png(events);
  EXPECT_GE(numbers_points(im, l.diagrams[0], kFullWidthMm), 7.0) << "--events: the diagram";
  EXPECT_GE(numbers_points(im, l.crossings, kFullWidthMm), 7.0) << "--events: the crossings";
  o.events = false;
  std::vector<KymographPanel> panels;
  for (int k = 0; k < 5; ++k)
    panels.push_back(long_panel("run-00" + std::to_string(k)));
  const fs::path tiles = png_in("kymo-print-tiles", "tiles.png");
  l = save_kymograph(panels, o, tiles.string());
  im = perigran::render::read_png(tiles);
  for (std::size_t k = 0; k < l.diagrams.size(); ++k)
    EXPECT_GE(numbers_points(im, l.diagrams[k], kFullWidthMm), 7.0) << "tile " << k;
}

TEST(Kymograph, BinsComeFromTheTubeAndSmoothingAverages) {
  KymographOptions o; // 1 d bins
  EXPECT_EQ(kymograph_bins(20, 200, o), 20);
  EXPECT_EQ(kymograph_bins(50, 200, o), 50);
  EXPECT_EQ(kymograph_bins(50, 30, o), 30) << "never more than stored";
  o.bins = 7;
  EXPECT_EQ(kymograph_bins(50, 200, o), 7);
  // 200 stored bins of one sphere each, merged into 20: ten per bin, the total kept.
  const std::vector<double> merged = merge_bins(std::vector<double>(200, 1.0), 1, 200, 20);
  ASSERT_EQ(merged.size(), 20u);
  for (double v : merged)
    EXPECT_EQ(v, 10.0);
  // A single spike smoothed over 3 bins and 3 rows spreads into a 3 × 3 square of 1/9.
  std::vector<double> spike(5 * 6, 0.0);
  spike[2 * 6 + 0] = 9;
  const std::vector<double> s = box_smooth(spike, 5, 6, 3);
  EXPECT_DOUBLE_EQ(s[2 * 6 + 0], 1);
  EXPECT_DOUBLE_EQ(s[1 * 6 + 5], 1) << "periodic along z";
  EXPECT_DOUBLE_EQ(s[3 * 6 + 1], 1);
  EXPECT_DOUBLE_EQ(s[0 * 6 + 0], 0);
  EXPECT_DOUBLE_EQ(s[2 * 6 + 3], 0);
}

// find-wc's figures (⟨τ⟩ and 1/⟨τ⟩ against w with the fit, ⟨J⟩/J̃(t) of its widths), drawn from
// a result made here: the legend beside the data, no text at the image's edge.
TEST(Figure, FindWcFiguresKeepTextInsideAndTheLegendOffTheData) {
  FindWcResult r;
  r.strain_rate = 0.183, r.a = 1.5, r.period = 1 / 0.183;
  r.w_c = 2.628, r.w_c_error = 0.005, r.w_c_source = "α = 1";
  r.fit.ok_alpha1 = true, r.fit.w_c_alpha1 = 2.628, r.fit.amplitude_alpha1 = 72;
  const double taus[] = {221, 453, 1203, 2564};
  for (int i = 0; i < 4; ++i) {
    FindWcWidth x;
    x.w = 2.45 + 0.05 * i, x.tau_mean = taus[i], x.tau_error = 0.03 * taus[i], x.in_fit = true;
    x.outcome = {x.w, 8, 8, 8768};
    for (int k = 0; k <= 400; ++k) {
      const double t = 8768.0 * k / 400;
      x.summary.t.push_back(t);
      x.summary.J_mean.push_back(t < taus[i] ? 0.45 : 0.9);
    }
    r.widths.push_back(x);
  }
  const fs::path dir = scratch("find-wc-figures");
  fs::create_directories(dir);
  std::vector<std::string> written;
  const auto layouts = find_wc_figures(r, dir.string(), written);
  ASSERT_EQ(written.size(), 3u);
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    const Layout& l = layouts[i];
    EXPECT_FALSE(l.legend.intersects(l.data)) << written[i];
    for (const auto& [x, y] : l.points)
      ASSERT_FALSE(l.legend.contains(x, y)) << written[i] << ": " << x << ", " << y;
    EXPECT_EQ(pixels_at_the_edge(perigran::render::read_png(written[i])), 0) << written[i];
  }
}

// phase-line's figures (w_c against the parameter with error bars, a bracket-only value as a bar,
// the line and the paper's slope; every value's ⟨τ⟩ against w), drawn from a result made here.
TEST(Figure, PhaseLineFiguresKeepTextInsideAndTheLegendOffTheData) {
  PhaseLineResult r;
  r.key = "control.strain_rate";
  const double rates[] = {0.0456, 0.0913, 0.183, 0.365};
  const double wcs[] = {2.91, 2.83, 2.63, 0};
  for (int i = 0; i < 4; ++i) {
    PhaseLinePoint p;
    p.value = rates[i];
    p.has_w_c = i < 3, p.w_c = wcs[i], p.w_c_error = 0.006;
    p.search.bracket.has_lower = p.search.bracket.has_upper = true;
    p.search.bracket.w_all_jammed = i < 3 ? wcs[i] - 0.02 : 2.1;
    p.search.bracket.w_none_jammed = i < 3 ? wcs[i] + 0.03 : 2.2;
    for (int k = 0; k < 4; ++k) {
      FindWcWidth x;
      x.w = (i < 3 ? wcs[i] : 2.1) - 0.2 + 0.05 * k, x.tau_mean = 200.0 * (k + 1) * (i + 1);
      x.tau_error = 0.05 * x.tau_mean, x.in_fit = k > 0;
      p.search.widths.push_back(x);
    }
    r.points.push_back(p);
  }
  r.line = fit_phase_line(r.points, r.key);
  r.paper_slope = true, r.w_max = 3.1;
  const fs::path dir = scratch("phase-line-figures");
  fs::create_directories(dir);
  std::vector<std::string> written;
  const auto layouts = phase_line_figures(r, dir.string(), written);
  ASSERT_EQ(written.size(), 2u);
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    const Layout& l = layouts[i];
    EXPECT_FALSE(l.legend.empty()) << written[i];
    EXPECT_FALSE(l.legend.intersects(l.data)) << written[i];
    for (const auto& [x, y] : l.points)
      ASSERT_FALSE(l.legend.contains(x, y)) << written[i] << ": " << x << ", " << y;
    EXPECT_EQ(pixels_at_the_edge(perigran::render::read_png(written[i])), 0) << written[i];
  }
}
