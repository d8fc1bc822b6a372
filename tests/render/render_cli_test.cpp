// The perigran render / compare commands end to end: outputs and exit statuses.
#include "fixture_run.h"
#include "render/png_io.h"
#include "tests/probe.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iterator>
#include <sys/wait.h>

using namespace perigran::render;
namespace fs = std::filesystem;

namespace {

int perigran(const std::string& arguments) {
  const std::string command =
      std::string(PERIGRAN_EXECUTABLE) + " " + arguments + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path fixture(const std::string& name) {
  const fs::path dir = fixtures::fresh_folder("cli_" + name);
  fixtures::write_fixture_run(dir / "run", {fixtures::make_small_frame(0.0, 0),
                                            fixtures::make_small_frame(1.0, 100),
                                            fixtures::make_small_frame(2.0, 200)});
  return dir;
}

TEST(RenderCommand, WritesOneNumberedPngPerSelectedFrame) {
  const fs::path dir = fixture("frames");
  ASSERT_EQ(perigran("render " + (dir / "run").string() + " --out " + (dir / "png").string() +
                     " --size 64x48"),
            0);
  EXPECT_TRUE(fs::exists(dir / "png/frame_000000.png"));
  EXPECT_TRUE(fs::exists(dir / "png/frame_000002.png"));
  EXPECT_FALSE(fs::exists(dir / "png/frame_000003.png"));
  const Image first = read_png(dir / "png/frame_000000.png");
  EXPECT_EQ(first.width, 64);
  EXPECT_EQ(first.height, 48);
  ASSERT_EQ(perigran("render " + (dir / "run").string() + " --out " + (dir / "every").string() +
                     " --size 64x48 --every 2 --from 0.5"),
            0);
  EXPECT_TRUE(fs::exists(dir / "every/frame_000000.png"));
  EXPECT_FALSE(fs::exists(dir / "every/frame_000001.png"));
}

TEST(RenderCommand, MontageAndSideBySideRuns) {
  const fs::path dir = fixture("montage");
  ASSERT_EQ(perigran("render " + (dir / "run").string() + " --out " + (dir / "m.png").string() +
                     " --size 40x100 --montage 3 --color-by speed"),
            0);
  const Image montage = read_png(dir / "m.png");
  EXPECT_GT(montage.width, 3 * 40);
  ASSERT_EQ(perigran("render " + (dir / "run").string() + " --beside " + (dir / "run").string() +
                     " --out " + (dir / "pair").string() +
                     " --size 50x60 --view oblique --perspective"),
            0);
  const Image pair = read_png(dir / "pair/frame_000001.png");
  EXPECT_GE(pair.width, 2 * 50);
}

TEST(RenderCommand, BadInputGivesExitStatusTwo) {
  const fs::path dir = fixture("bad");
  const std::string run = (dir / "run").string(), out = " --out " + (dir / "out").string();
  EXPECT_EQ(perigran("render " + (dir / "nowhere").string() + out), 2);
  EXPECT_EQ(perigran("render " + run + out + " --view top"), 2);
  EXPECT_EQ(perigran("render " + run + out + " --size 0x100"), 2);
  EXPECT_EQ(perigran("render " + run + out + " --size 100000x100"), 2);
  EXPECT_EQ(perigran("render " + run + out + " --size big"), 2);
  EXPECT_EQ(perigran("render " + run + out + " --color-by pressure"), 2);
  EXPECT_EQ(perigran("render " + run + out + " --range 0,1"),
            2); // a range colours nothing without --color-by
  EXPECT_EQ(perigran("render " + run + out + " --montage 9"), 2);
  EXPECT_EQ(perigran("render " + run + out + " --eye 1,2"), 2);
  EXPECT_EQ(perigran("render " + run + out + " --every x"), 2);
  const fs::path frame = dir / "run" / fixtures::frame_file_name("particles", 100);
  fs::resize_file(frame, fs::file_size(frame) / 3);
  EXPECT_EQ(perigran("render " + run + out + " --size 32x32"), 2);
  fs::remove(frame);
  EXPECT_EQ(perigran("render " + run + out + " --size 32x32"), 2);
}

// The --out contract (docs/outputs.md, "Output folders"): a frame sequence goes into a folder, an
// earlier render's images that this one does not rewrite are removed, foreign files need --force.
TEST(RenderCommand, KeepsTheOutputFolderContract) {
  const fs::path dir = fixture("out_contract");
  const std::string run = "render " + (dir / "run").string() + " --size 32x32";
  // A single image's name for a frame sequence, and an empty montage, are refused.
  EXPECT_EQ(perigran(run + " --out " + (dir / "x.png").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  EXPECT_EQ(perigran(run + " --out " + (dir / "m").string() + " --montage 0"), 2);
  EXPECT_FALSE(fs::exists(dir / "m"));
  // Three frames, then every second one: frame_000002.png of the first render is gone.
  ASSERT_EQ(perigran(run + " --out " + (dir / "png").string()), 0);
  ASSERT_TRUE(fs::exists(dir / "png/frame_000002.png"));
  ASSERT_EQ(perigran(run + " --out " + (dir / "png").string() + " --every 2"), 0);
  EXPECT_TRUE(fs::exists(dir / "png/frame_000001.png"));
  EXPECT_FALSE(fs::exists(dir / "png/frame_000002.png"));
  // A montage into the folder replaces the earlier frames too.
  ASSERT_EQ(perigran(run + " --out " + (dir / "png").string() + " --montage 2"), 0);
  EXPECT_TRUE(fs::exists(dir / "png/montage.png"));
  EXPECT_FALSE(fs::exists(dir / "png/frame_000000.png"));
  // A folder with someone else's file: refused, and with --force written beside it.
  fs::create_directories(dir / "mine");
  { std::ofstream(dir / "mine/notes.txt") << "keep me"; }
  EXPECT_EQ(perigran(run + " --out " + (dir / "mine").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "mine/frame_000000.png"));
  EXPECT_EQ(perigran(run + " --out " + (dir / "mine").string() + " --force"), 0);
  EXPECT_TRUE(fs::exists(dir / "mine/frame_000000.png"));
  EXPECT_TRUE(fs::exists(dir / "mine/notes.txt"));
}

// What render prints on stderr, and its exit status.
int perigran_stderr(const std::string& arguments, std::string& err) {
  // One folder per command line: tests that run at the same time never share a log.
  const fs::path log =
      fixtures::fresh_folder("cli_stderr_" + std::to_string(std::hash<std::string>{}(arguments))) /
      "err.txt";
  const std::string command =
      std::string(PERIGRAN_EXECUTABLE) + " " + arguments + " > /dev/null 2> " + log.string();
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A series with missing frame files is refused before anything is drawn, every missing file
// named; no image and no --out folder is left behind.
TEST(RenderCommand, MissingFramesAreAllNamedBeforeAnythingIsDrawn) {
  const fs::path dir = fixture("missing");
  const fs::path first = dir / "run" / fixtures::frame_file_name("particles", 100);
  const fs::path second = dir / "run" / fixtures::frame_file_name("particles", 200);
  fs::remove(first);
  fs::remove(second);
  std::string err;
  EXPECT_EQ(perigran_stderr("render " + (dir / "run").string() + " --out " +
                                (dir / "png").string() + " --size 32x32",
                            err),
            2);
  EXPECT_NE(err.find("2 frame file(s)"), std::string::npos) << err;
  EXPECT_NE(err.find(first.string()), std::string::npos) << err;
  EXPECT_NE(err.find(second.string()), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "png")) << "a refused render leaves no folder of its own";
  // The frames that are there still render, selected by time.
  EXPECT_EQ(perigran("render " + (dir / "run").string() + " --out " + (dir / "png").string() +
                     " --size 32x32 --to 0.5"),
            0);
  EXPECT_TRUE(fs::exists(dir / "png/frame_000000.png"));
}

// No window given and no frame saved: the message names the real cause, not a time window.
TEST(RenderCommand, ARunWithoutFramesIsNamedAsSuch) {
  const fs::path dir = fixtures::fresh_folder("cli_noframes");
  fixtures::write_fixture_run(dir / "run", {});
  std::string err;
  EXPECT_EQ(
      perigran_stderr("render " + (dir / "run").string() + " --out " + (dir / "png").string(), err),
      2);
  EXPECT_NE(err.find("lists no frames"), std::string::npos) << err;
  EXPECT_NE(err.find("output.frames_from"), std::string::npos) << err;
  EXPECT_EQ(err.find("time window"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "png"));
  // A window that misses every frame names the window and the frames' span.
  const fs::path three = fixture("window");
  EXPECT_EQ(perigran_stderr("render " + (three / "run").string() + " --out " +
                                (three / "png").string() + " --from 5 --to 6",
                            err),
            2);
  EXPECT_NE(err.find("--from 5 --to 6 (the frames span t = 0 to 2)"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(three / "png"));
}

// --color-by u is u = -v_z, the velocity along the wave; vz is refused and named u.
TEST(RenderCommand, ColourByVzIsRefusedAndNamesU) {
  const fs::path dir = fixture("colour_u");
  std::string err;
  EXPECT_EQ(perigran_stderr("render " + (dir / "run").string() + " --out " +
                                (dir / "png").string() + " --color-by vz",
                            err),
            2);
  EXPECT_NE(err.find("--color-by u"), std::string::npos) << err;
  EXPECT_EQ(perigran("render " + (dir / "run").string() + " --out " + (dir / "png").string() +
                     " --size 48x48 --color-by u"),
            0);
}

// A real run with 12 frames a wave period: every frame follows the wave, but every 12th shows one
// phase, and the warning names --every as the cause (not output.frames_per_period, which is set).
TEST(RenderCommand, TheAliasingWarningNamesEveryWhenEveryIsTheCause) {
  const fs::path dir = fixtures::fresh_folder("cli_aliasing");
  ASSERT_EQ(perigran("run " + std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml" +
                     " --out " + (dir / "run").string() +
                     " --set run.steps=400 --set output.frames_from=0"),
            0);
  std::string err;
  ASSERT_EQ(perigran_stderr("render " + (dir / "run").string() + " --out " + (dir / "a").string() +
                                " --every 12 --size 40x40",
                            err),
            0);
  EXPECT_NE(err.find("warning: --every 12 takes frames 5.48 time units apart"), std::string::npos)
      << err;
  ASSERT_EQ(perigran_stderr("render " + (dir / "run").string() + " --out " + (dir / "b").string() +
                                " --every 5 --size 40x40",
                            err),
            0);
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
}

TEST(CompareCommand, ExitStatusFollowsTheTolerance) {
  const fs::path dir = fixtures::fresh_folder("cli_compare");
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  Image grey(40, 30, {128, 128, 128});
  write_png(dir / "a/x.png", grey);
  write_png(dir / "b/x.png", grey);
  EXPECT_EQ(perigran("compare " + (dir / "a/x.png").string() + " " + (dir / "b/x.png").string()),
            0);
  fill_rect(grey, 0, 0, 20, 30, {0, 0, 0});
  write_png(dir / "b/x.png", grey);
  EXPECT_EQ(perigran("compare " + (dir / "a").string() + " " + (dir / "b").string() + " --out " +
                     (dir / "report").string()),
            1);
  EXPECT_TRUE(fs::exists(dir / "report/x_diff.png"));
  EXPECT_TRUE(fs::exists(dir / "report/x_panel.png"));
  EXPECT_EQ(perigran("compare " + (dir / "a/x.png").string() + " " + (dir / "b/x.png").string() +
                     " --tolerance 100 --max-share 0.6"),
            0);
  EXPECT_EQ(
      perigran("compare " + (dir / "a/x.png").string() + " " + (dir / "missing.png").string()), 2);
  EXPECT_EQ(perigran("compare " + (dir / "a").string() + " " + (dir / "b/x.png").string()), 2);
  // The report folder keeps the --out contract: images of pairs no longer compared are removed,
  // a folder with other files needs --force.
  write_png(dir / "a/y.png", grey);
  write_png(dir / "b/y.png", grey);
  fs::remove(dir / "a/x.png");
  fs::remove(dir / "b/x.png");
  EXPECT_EQ(perigran("compare " + (dir / "a").string() + " " + (dir / "b").string() + " --out " +
                     (dir / "report").string()),
            0);
  EXPECT_TRUE(fs::exists(dir / "report/y_panel.png"));
  EXPECT_FALSE(fs::exists(dir / "report/x_panel.png"));
  EXPECT_EQ(perigran("compare " + (dir / "a").string() + " " + (dir / "b").string() + " --out " +
                     (dir / "b").string()),
            2);
}

} // namespace

namespace {
std::string command_output(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buffer[256];
    while (fgets(buffer, sizeof buffer, p))
      out += buffer;
    pclose(p);
  }
  return out;
}
// "codec,width,height,rate,frames" of the first video stream, as ffprobe counts them.
std::string probe(const fs::path& movie) {
  return command_output("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                        "stream=codec_name,width,height,r_frame_rate,nb_read_frames -of csv=p=0 " +
                        movie.string());
}

TEST(RenderCommand, MovieHasTheFramesSizeAndRateAskedFor) {
  // ffprobe counts the frames, ffmpeg decodes the first one.
  if (const std::string why = perigran::testing::ffprobe_unusable(); !why.empty())
    GTEST_SKIP() << why;
  if (const std::string why = perigran::testing::ffmpeg_unusable(); !why.empty())
    GTEST_SKIP() << why;
  const fs::path dir = fixture("movie");
  ASSERT_EQ(perigran("render " + (dir / "run").string() + " --movie " +
                     (dir / "out/run.mp4").string() + " --fps 7 --size 64x48"),
            0);
  const std::string info = probe(dir / "out/run.mp4");
  EXPECT_TRUE(info.rfind("h264,", 0) == 0 || info.rfind("mpeg4,", 0) == 0) << info;
  EXPECT_NE(info.find(",64,48,7/1,3"), std::string::npos) << info;
  // The first video frame is the picture render draws as a PNG, label included (up to the
  // encoder's loss).
  ASSERT_EQ(perigran("render " + (dir / "run").string() + " --out " + (dir / "png").string() +
                     " --size 64x48"),
            0);
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i " + (dir / "out/run.mp4").string() +
                         " -vframes 1 " + (dir / "first.png").string())
                            .c_str()),
            0);
  const Image png = read_png(dir / "png/frame_000000.png"), decoded = read_png(dir / "first.png");
  ASSERT_EQ(png.pixels.size(), decoded.pixels.size());
  double difference = 0;
  for (std::size_t i = 0; i < png.pixels.size(); ++i)
    difference += std::abs(int(png.pixels[i]) - int(decoded.pixels[i]));
  EXPECT_LT(difference / png.pixels.size(), 12.0) << "mean difference per channel, of 255";
  // Two runs side by side, at an odd size (padded to even for YUV 4:2:0), every second frame.
  ASSERT_EQ(perigran("render " + (dir / "run").string() + " --beside " + (dir / "run").string() +
                     " --movie " + (dir / "pair.mp4").string() + " --size 41x31 --every 2"),
            0);
  const std::string pair = probe(dir / "pair.mp4");
  EXPECT_NE(pair.find(",12/1,2"), std::string::npos) << "default 12 frames/s, 2 frames: " << pair;
  // Refusals: a movie and a montage; --fps without a movie; a movie beside --out.
  EXPECT_EQ(perigran("render " + (dir / "run").string() + " --movie " + (dir / "x.mp4").string() +
                     " --montage 2"),
            2);
  EXPECT_EQ(
      perigran("render " + (dir / "run").string() + " --out " + (dir / "y").string() + " --fps 5"),
      2);
  EXPECT_EQ(perigran("render " + (dir / "run").string() + " --out " + (dir / "y").string() +
                     " --movie " + (dir / "z.mp4").string()),
            2);
  EXPECT_EQ(
      perigran("render " + (dir / "run").string() + " --movie " + (dir / "z.unknown").string()), 2);
  // A container FFmpeg knows but that cannot hold the encoder's video: refused before anything
  // is drawn, and no file is left.
  std::string err;
  EXPECT_EQ(perigran_stderr(
                "render " + (dir / "run").string() + " --movie " + (dir / "m.gif").string(), err),
            2);
  EXPECT_NE(err.find("container cannot hold"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "m.gif"));
}

} // namespace
