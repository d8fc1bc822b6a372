// Space–time diagrams: the wave frame's shift on made-up rows, then on a real run: the plug of
// jammed flow stands still in the wave frame, the section's crossings (counted by their own
// observer) follow ∫ J dt, and the command draws what it is asked or says why not.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "analysis/kymograph.h"
#include "analysis/plots.h"
#include "shell.h"

namespace fs = std::filesystem;
using namespace perigran::analysis;
using perigran::analysis::testing::shell;

namespace {
perigran::analysis::testing::ScratchRoot scratch("kymograph");

std::string perigran_cmd() {
  return PERIGRAN_EXECUTABLE;
}
std::string paper() {
  return std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";
}

// A jammed run (w = 2.0, the paper's scene) of 8000 steps, made once.
const fs::path& jammed_run() {
  static const fs::path dir = [] {
    const fs::path d = scratch("jammed");
    EXPECT_EQ(shell(perigran_cmd() + " run " + paper() + " --out " + d.string() +
                    " --set run.steps=8000 --set output.frames_per_period=0"),
              0);
    return d;
  }();
  return dir;
}

// PNG width and height from the IHDR chunk.
std::pair<int, int> png_size(const fs::path& png) {
  std::ifstream in(png, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  auto be = [&](int i) { return (h[i] << 24) | (h[i + 1] << 16) | (h[i + 2] << 8) | h[i + 3]; };
  return {be(16), be(20)};
}
} // namespace

TEST(Kymograph, TheWaveFrameShiftsEachRowByCT) {
  // A single occupied bin that moves toward −z at the wave speed stays in one ζ bin.
  const std::int64_t B = 50;
  const double L = 50, c = 1.83, dz = L / B;
  std::vector<double> t, value;
  for (int row = 0; row < 40; ++row) {
    t.push_back(row * 0.7);
    const double z = std::fmod(17.5 - c * t.back() + 10 * L, L);
    for (std::int64_t j = 0; j < B; ++j)
      value.push_back(j == static_cast<std::int64_t>(z / dz) ? 1.0 : 0.0);
  }
  const std::vector<double> wave = to_wave_frame(value, t, B, L, c);
  for (int row = 0; row < 40; ++row) {
    int at = -1;
    for (std::int64_t j = 0; j < B; ++j)
      if (wave[row * B + j] == 1.0) at = static_cast<int>(j);
    EXPECT_NEAR(at, 17, 1) << "row " << row; // ± one bin: the shift rounds to whole bins
  }
}

TEST(Kymograph, OnARealJammedRunThePlugStandsStillInTheWaveFrame) {
  // Time-average the density over the late rows: in the wave frame the plugs sit at fixed ζ, so
  // the averaged profile keeps their contrast; in the lab frame they travel and it washes out.
  auto contrast = [](KymographFrame frame) {
    KymographOptions o;
    o.frame = frame;
    o.t_from = 200;
    const KymographPanel p = load_kymograph((jammed_run() / "run.h5").string(), o, "jammed");
    std::vector<double> mean(p.bins, 0.0);
    for (std::size_t r = 0; r < p.t.size(); ++r)
      for (std::int64_t j = 0; j < p.bins; ++j)
        mean[j] += p.value[r * p.bins + j] / p.t.size();
    double m = 0, v = 0;
    for (double x : mean)
      m += x / mean.size();
    for (double x : mean)
      v += (x - m) * (x - m) / mean.size();
    return std::sqrt(v) / m;
  };
  const double wave = contrast(KymographFrame::wave), lab = contrast(KymographFrame::lab);
  EXPECT_GT(wave, 0.5) << "plugs: the density is far from uniform in the wave frame";
  EXPECT_GT(wave, 4 * lab) << "wave " << wave << ", lab " << lab;
}

TEST(Kymograph, NetCrossingsOfTheSectionFollowTheIntegralOfJ) {
  KymographOptions o;
  o.events = true;
  const KymographPanel p = load_kymograph((jammed_run() / "run.h5").string(), o, "jammed");
  ASSERT_GT(p.crossing_t.size(), 100u);
  const double crossed = cumulative_crossings(p.crossing_direction).back();
  const double integral = integrated_flux(p.series_t, p.series_J).back();
  // Both are about N c t_end / L · J/J̃ (hundreds of spheres); they differ by the section's own
  // fluctuation, a few spheres, not a factor.
  EXPECT_GT(integral, 100);
  EXPECT_NEAR(crossed, integral, 0.03 * integral + 10) << "crossings " << crossed;
}

TEST(Kymograph, TheCommandDrawsARunAndTilesAnEnsembleOrSaysWhyNot) {
  if (!plots_available()) GTEST_SKIP() << kPlotsMissing;
  const fs::path out = scratch("pictures");
  fs::create_directories(out);
  std::string log;
  ASSERT_EQ(shell(perigran_cmd() + " kymograph " + jammed_run().string() +
                      " --frame wave --field vz --events --out " + (out / "one.png").string(),
                  &log),
            0)
      << log;
  EXPECT_EQ(png_size(out / "one.png"), std::make_pair(1300, 800));
  // An ensemble folder: one tile per run.
  const fs::path ensemble = scratch("ensemble");
  ASSERT_EQ(shell(perigran_cmd() + " ensemble " + paper() + " --runs 3 --out " + ensemble.string() +
                      " --set run.steps=600",
                  &log),
            0)
      << log;
  ASSERT_EQ(shell(perigran_cmd() + " kymograph " + ensemble.string() + " --events", &log), 0)
      << log;
  EXPECT_NE(log.find("--events draws the crossings of single runs only"), std::string::npos);
  EXPECT_EQ(png_size(ensemble / "kymograph.png"), std::make_pair(400 * 2 + 260, 340 * 2 + 120));
  // J/J~(t) of one run, as the demo draws it.
  ASSERT_EQ(shell(perigran_cmd() + " info " + jammed_run().string() + " --plot " +
                      (out / "flux.png").string(),
                  &log),
            0)
      << log;
  EXPECT_EQ(png_size(out / "flux.png").first, 960) << "one column wide, as tall as it needs";
  EXPECT_EQ(
      shell(perigran_cmd() + " info " + ensemble.string() + " --plot " + (out / "no.png").string(),
            &log),
      2);
  EXPECT_NE(log.find("--plot draws runs (run.h5) only"), std::string::npos) << log;
  // Refusals, with exit 2 and the input named.
  EXPECT_EQ(shell(perigran_cmd() + " kymograph " + jammed_run().string() + " --field rho", &log),
            2);
  EXPECT_NE(log.find("--field rho: expected count or vz"), std::string::npos) << log;
  EXPECT_EQ(shell(perigran_cmd() + " kymograph " + jammed_run().string() + " --from 5000 --to 6000",
                  &log),
            2);
  EXPECT_NE(log.find("no rows of /fields between"), std::string::npos) << log;
  const fs::path off = scratch("no-fields");
  ASSERT_EQ(shell(perigran_cmd() + " run " + paper() + " --out " + off.string() +
                  " --set run.steps=50 --set output.fields_every=0"),
            0);
  EXPECT_EQ(shell(perigran_cmd() + " kymograph " + off.string(), &log), 2);
  EXPECT_NE(log.find("output.fields_every = 0"), std::string::npos) << log;
}

// --out that does not name a PNG it can write (a folder, another extension, a missing folder) is
// refused with exit 2 before anything is drawn, and writes nothing.
TEST(Kymograph, AnOutThatIsNotAWritablePngIsRefused) {
  const fs::path out = scratch("bad-out");
  fs::create_directories(out);
  for (const std::string& bad :
       {out.string(), (out / "k.gif").string(), (out / "missing" / "k.png").string()}) {
    SCOPED_TRACE(bad);
    std::string log;
    EXPECT_EQ(shell(perigran_cmd() + " kymograph " + jammed_run().string() + " --out " + bad, &log),
              2)
        << log;
    EXPECT_NE(log.find("--out " + bad), std::string::npos) << log;
    EXPECT_EQ(log.find("PLPLOT"), std::string::npos) << log;
  }
  EXPECT_TRUE(fs::is_empty(out));
}
