// The GL-free 2-D parts: PNG round trip, bitmap text, montage layout, image metric.
#include "fixture_run.h"
#include "render/annotations.h"
#include "render/bitmap_font.h"
#include "render/image_compare.h"
#include "render/montage.h"
#include "render/png_io.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace perigran::render;

namespace {

int ink_pixels(const Image& image, Rgb8 ink) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      n += image.at(x, y) == ink;
  return n;
}

TEST(Png, RoundTripIsExact) {
  Image image(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x)
      image.set(x, y, {std::uint8_t(30 * x), std::uint8_t(50 * y), std::uint8_t(x * y)});
  const auto dir = fixtures::fresh_folder("png_round_trip");
  write_png(dir / "a.png", image);
  const Image back = read_png(dir / "a.png");
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  EXPECT_EQ(back.pixels, image.pixels);
}

TEST(Png, ReadingGarbageOrAMissingFileThrows) {
  const auto dir = fixtures::fresh_folder("png_garbage");
  std::ofstream(dir / "bad.png") << "not a png";
  EXPECT_THROW(read_png(dir / "bad.png"), std::runtime_error);
  EXPECT_THROW(read_png(dir / "missing.png"), std::runtime_error);
  Image image(40, 30);
  write_png(dir / "ok.png", image);
  std::filesystem::resize_file(dir / "ok.png", 60); // truncated
  try {
    read_png(dir / "ok.png");
    ADD_FAILURE() << "a truncated PNG was read";
  } catch (const std::runtime_error& e) {
    // Named as what it is, not libpng's "Read Error".
    EXPECT_NE(std::string(e.what()).find("ok.png: the PNG is truncated (the file ends after 60 "
                                         "bytes"),
              std::string::npos)
        << e.what();
  }
}

TEST(BitmapFont, GlyphsAreDistinctAndTextHasTheAdvertisedSize) {
  auto bits = [](char c) {
    std::string s;
    for (int r = 0; r < kGlyphHeight; ++r)
      for (int col = 0; col < kGlyphWidth; ++col)
        s += glyph_pixel(c, col, r) ? '#' : '.';
    return s;
  };
  std::set<std::string> seen;
  for (char c = 33; c < 127; ++c)
    EXPECT_TRUE(seen.insert(bits(c)).second) << "glyph " << c << " repeats";
  EXPECT_EQ(bits(' '), std::string(35, '.'));
  EXPECT_EQ(text_width("t = 1", 2), (5 * 6 - 1) * 2);
  Image image(100, 20);
  draw_text(image, 1, 1, "J/J~", {0, 0, 0});
  int ink = ink_pixels(image, {0, 0, 0});
  int expected = 0;
  for (char c : std::string("J/J~"))
    for (int r = 0; r < kGlyphHeight; ++r)
      for (int col = 0; col < kGlyphWidth; ++col)
        expected += glyph_pixel(c, col, r);
  EXPECT_EQ(ink, expected);
}

TEST(Annotations, FrameLabelCarriesTimeAndFlowRate) {
  EXPECT_EQ(frame_label(123.5, true, 0.43215), "t = 123.5  J/J~ = 0.432");
  EXPECT_EQ(frame_label(-0.0, true, -0.0), "t = 0  J/J~ = 0");
  EXPECT_EQ(frame_label(7, false, 0), "t = 7");
  Image narrow(60, 60);
  draw_corner_label(narrow, "t = 1  J/J~ = 2"); // too wide: two lines
  bool second_line_inked = false;
  for (int x = 0; x < 60; ++x)
    for (int y = 11; y < 18; ++y)
      second_line_inked |= narrow.at(x, y) == Rgb8{20, 20, 20};
  EXPECT_TRUE(second_line_inked);
}

TEST(Annotations, ColourBarRunsFromLowAtTheBottomToHighAtTheTop) {
  Image image(300, 200);
  draw_colour_bar(image, {0, 1}, "speed");
  const int x = 300 - colour_bar_width(200) + 4 + 6;
  const Rgb8 top = image.at(x, 30), bottom = image.at(x, 180);
  EXPECT_EQ(top, to_rgb8(viridis(1.0 - (30.0 - 22) / 162.0)));
  EXPECT_GT(int(top.g), int(bottom.g)); // viridis: yellow-green above, purple below
  const Image strip = with_colour_bar_strip(Image(50, 200), {0, 1}, "vz");
  EXPECT_EQ(strip.width, 50 + colour_bar_width(200));
}

TEST(Montage, RowLayoutPlacesTilesLeftToRightWithGaps) {
  const RowLayout layout = row_layout(3, 100, 50, 6, 10);
  EXPECT_EQ(layout.width, 3 * 100 + 4 * 6);
  EXPECT_EQ(layout.height, 50 + 10 + 2 * 6);
  ASSERT_EQ(layout.tiles.size(), 3u);
  EXPECT_EQ(layout.tiles[0].x, 6);
  EXPECT_EQ(layout.tiles[1].x, 112);
  EXPECT_EQ(layout.tiles[2].x, 218);
  for (const TileRect& t : layout.tiles)
    EXPECT_EQ(t.y, 16);
  EXPECT_EQ(row_layout(0, 10, 10, 2).width, 0);
}

TEST(Montage, ComposeKeepsTimeOrderAndCentresSmallerTiles) {
  const std::vector<Image> tiles{Image(20, 30, {255, 0, 0}), Image(20, 30, {0, 255, 0}),
                                 Image(10, 10, {0, 0, 255})};
  const Image row = compose_row(tiles, 2, {0, 0, 0});
  EXPECT_EQ(row.width, 3 * 20 + 4 * 2);
  EXPECT_EQ(row.height, 30 + 4);
  EXPECT_EQ(row.at(2 + 10, 17), (Rgb8{255, 0, 0}));
  EXPECT_EQ(row.at(24 + 10, 17), (Rgb8{0, 255, 0}));
  EXPECT_EQ(row.at(46 + 10, 17), (Rgb8{0, 0, 255})); // centred 10×10 in its 20×30 slot
  EXPECT_EQ(row.at(46 + 1, 17), (Rgb8{0, 0, 0}));
}

TEST(ImageCompare, RmsAndShareOfDifferingPixels) {
  Image a(10, 10, {100, 100, 100}), b = a;
  EXPECT_EQ(compare_images(a, b, 16).rms, 0.0);
  for (int x = 0; x < 10; ++x)
    b.set(x, 0, {200, 100, 100}); // one row, red +100
  const CompareResult r = compare_images(a, b, 16);
  EXPECT_TRUE(r.same_size);
  EXPECT_NEAR(r.rms, std::sqrt(10 * 100.0 * 100.0 / 300.0), 1e-9);
  EXPECT_NEAR(r.share, 0.1, 1e-12);
  EXPECT_FALSE(r.within({2.0, 0.05, 16}));
  EXPECT_TRUE(r.within({20.0, 0.1, 16}));
  EXPECT_FALSE(compare_images(a, Image(10, 11), 16).same_size);
  const Image diff = difference_image(a, b);
  EXPECT_EQ(diff.at(3, 0), (Rgb8{255, 0, 0}));
  EXPECT_EQ(diff.at(3, 5), (Rgb8{255, 255, 255}));
  const Image panel = comparison_panel(a, b, "A", "B");
  EXPECT_GT(panel.width, 3 * 10);
}

} // namespace
