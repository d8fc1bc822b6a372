// Golden images: small synthetic runs rendered end to end (files → PNG) at 320×240 and
// compared with tests/data/render/*.png by the metric `perigran compare` uses. On failure the
// actual, expected and diff images are left in render_test_output/golden_<name>/.
//
// Regenerate after an intended change (and commit the PNGs and GL_RENDERER.txt):
//   PERIGRAN_UPDATE_GOLDENS=1 LP_NUM_THREADS=1 build-render/tests/render/render_gl_tests
//   --gtest_filter='Golden*'
#include "fixture_run.h"
#include "render/compare_job.h"
#include "render/png_io.h"
#include "render/render_job.h"
#include "tests/probe.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace perigran::render;
namespace fs = std::filesystem;

namespace {

const fs::path kGoldenDir = fs::path(PERIGRAN_SOURCE_DIR) / "tests/data/render";

SphereRenderer& shared_renderer() {
  static SphereRenderer renderer;
  return renderer;
}

// The tolerance absorbs llvmpipe versions' rounding; a moved or missing sphere exceeds it.
const CompareTolerance kGoldenTolerance{2.0, 0.002, 32};

void check_against_golden(const std::string& name, RenderRequest request) {
  const fs::path work = fixtures::fresh_folder("golden_" + name);
  const fs::path run = work / "run";
  fixtures::write_fixture_run(run, {fixtures::make_small_frame(0.0, 0),
                                    fixtures::make_small_frame(4.0, 400, 5),
                                    fixtures::make_small_frame(8.0, 800, 9)});
  request.run_dir = run;
  request.out = work / "actual.png";
  std::ostringstream log;
  const RenderSummary summary = run_render(request, shared_renderer(), log);
  ASSERT_EQ(summary.images.size(), 1u);
  const fs::path actual = summary.images.front();
  const fs::path expected = kGoldenDir / (name + ".png");
  if (std::getenv("PERIGRAN_UPDATE_GOLDENS")) {
    fs::create_directories(kGoldenDir);
    write_png(expected, read_png(actual), 9); // best compression for the files kept in git
    std::ofstream(kGoldenDir / "GL_RENDERER.txt") << shared_renderer().gl_renderer() << "\n"
                                                  << shared_renderer().gl_version() << "\n";
    GTEST_SKIP() << "regenerated " << expected;
  }
  ASSERT_TRUE(fs::exists(expected))
      << "no golden image " << expected << "; regenerate with PERIGRAN_UPDATE_GOLDENS=1";
  std::ostringstream report_log;
  const CompareReport report =
      compare_paths(expected, actual, std::nullopt, kGoldenTolerance, report_log);
  if (!report.all_within()) {
    fs::copy_file(expected, work / "expected.png", fs::copy_options::overwrite_existing);
    compare_paths(work / "expected.png", actual, work, kGoldenTolerance, report_log);
    ADD_FAILURE() << name << ": " << report_log.str() << "see " << work
                  << " (actual.png, expected.png, *_diff.png)";
  }
}

// A single frame: --from/--to pick t = 4, montage of one keeps the output a single file.
RenderRequest single_frame(ViewPreset preset, Projection projection) {
  RenderRequest r;
  r.camera.preset = preset;
  r.camera.projection = projection;
  r.selection.from = 4.0;
  r.selection.to = 4.0;
  r.selection.montage = 1;
  r.width = 320;
  r.height = 240;
  return r;
}

TEST(Golden, SideViewOrthographicWithCutaway) {
  check_against_golden("side_ortho", single_frame(ViewPreset::side, Projection::orthographic));
}

TEST(Golden, ObliquePerspectiveColouredBySpeed) {
  RenderRequest r = single_frame(ViewPreset::oblique, Projection::perspective);
  r.colour_by = ColourBy::speed;
  check_against_golden("oblique_perspective_speed", r);
}

TEST(Golden, EndOnView) {
  check_against_golden("end_on", single_frame(ViewPreset::end_on, Projection::orthographic));
}

TEST(Golden, MontageOfThreeFramesColouredByU) {
  RenderRequest r;
  r.selection.montage = 3;
  r.colour_by = ColourBy::u;
  r.width = 100;
  r.height = 240;
  check_against_golden("montage_u", r);
}

// An interruption between frames ends the render there; a movie is closed with the frames drawn,
// so it plays (ffprobe counts them), and a montage is not written half made.
TEST(RenderJob, AnInterruptionClosesTheMovieWithTheFramesDrawn) {
  if (const std::string why = perigran::testing::ffprobe_unusable(); !why.empty())
    GTEST_SKIP() << why;
  const fs::path work = fixtures::fresh_folder("interrupted_movie");
  fixtures::write_fixture_run(
      work / "run", {fixtures::make_small_frame(0.0, 0), fixtures::make_small_frame(1.0, 100),
                     fixtures::make_small_frame(2.0, 200), fixtures::make_small_frame(3.0, 300)});
  RenderRequest r;
  r.run_dir = work / "run";
  r.width = 64, r.height = 48;
  r.movie = work / "m.mp4";
  int asked = 0;
  r.interrupted = [&] { return ++asked > 2; }; // after two frames
  std::ostringstream log;
  const RenderSummary s = run_render(r, shared_renderer(), log);
  EXPECT_TRUE(s.interrupted);
  EXPECT_EQ(s.frames_drawn, 2);
  const std::string command = "ffprobe -v error -count_frames -show_entries "
                              "stream=nb_read_frames -of csv=p=0 " +
                              (work / "m.mp4").string();
  std::string frames;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buffer[64];
    while (fgets(buffer, sizeof buffer, p))
      frames += buffer;
    pclose(p);
  }
  EXPECT_EQ(frames, "2\n");
  RenderRequest m = r;
  m.movie.reset();
  m.out = work / "montage.png";
  m.selection.montage = 3;
  asked = 0;
  EXPECT_TRUE(run_render(m, shared_renderer(), log).interrupted);
  EXPECT_FALSE(fs::exists(work / "montage.png"));
}

} // namespace
