// /fields in run.h5 (the kymograph's data) and the frame schedule in time
// (output.frames_per_period, output.frames_from, the aliasing warning).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include <hdf5.h>

#include "cli_runner.h"
#include "sim/io/frame_layout.h"
#include "sim/observe/tube_fields.h"
#include "sim/session/run_session.h"
#include "test_scenes.h"

namespace fs = std::filesystem;
using namespace perigran;

TEST(TubeFields, EveryCentreLandsInOneBinAndTheMeanIsAlongTheWave) {
  ParticleState s(5);
  const double L = 10;
  const double z[5] = {0.0, 0.99, 1.0, 9.999999, 5.5};
  const double vz[5] = {1, 3, -2, 4, 0.5};
  for (int i = 0; i < 5; ++i) {
    s.position.col(i) << 0, 0, z[i];
    s.velocity.col(i) << 7, 7, vz[i]; // x, y velocities never enter
  }
  s.time = 2.5;
  TubeFields f;
  bin_along_tube(s, L, 10, f);
  EXPECT_EQ(f.t, 2.5);
  const std::vector<std::int32_t> expected_count = {2, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(f.count, expected_count);
  // u = kWaveDirection · v_z = −v_z: bin 0 holds z = 0 and 0.99.
  EXPECT_DOUBLE_EQ(f.mean_vz[0], -(1 + 3) / 2.0);
  EXPECT_DOUBLE_EQ(f.mean_vz[1], 2.0);
  EXPECT_DOUBLE_EQ(f.mean_vz[5], -0.5);
  EXPECT_DOUBLE_EQ(f.mean_vz[9], -4.0);
  EXPECT_TRUE(std::isnan(f.mean_vz[2]));
}

// On a real run: every row counts all N spheres, the rows fall on the time series' steps, and the
// fields carry the flux: Σ_k count_k · mean_vz_k = Σ_i u_i = J L (unit masses).
TEST(Fields, EveryRowCountsNAndCarriesTheFluxOfTheTimeSeries) {
  const Scene scene = perigran::testing::paper_scene(
      {"run.steps=400", "output.frame_every=0", "output.fields_every=20",
       "output.timeseries_every=20", "output.field_bins=37"});
  const fs::path dir = perigran::testing::fresh_dir("fields", "run");
  fs::create_directories(dir);
  {
    auto session = RunSession::start(scene, dir);
    ASSERT_FALSE(session->simulation().run(400));
    session->finish();
    session->close();
  }
  const RunFields f = read_run_fields((dir / "run.h5").string());
  const RunFileContents c = read_run_file((dir / "run.h5").string());
  ASSERT_EQ(f.bins, 37);
  ASSERT_EQ(f.z_edges.size(), 38u);
  EXPECT_EQ(f.z_edges.front(), 0.0);
  EXPECT_DOUBLE_EQ(f.z_edges.back(), scene.tube.length);
  ASSERT_EQ(f.t.size(), 21u);
  ASSERT_EQ(f.t, c.t);
  double largest_flux = 0;
  for (std::size_t row = 0; row < f.t.size(); ++row) {
    std::int64_t total = 0;
    double momentum = 0, scale = 0;
    for (std::int64_t k = 0; k < f.bins; ++k) {
      const auto n = f.count[row * f.bins + k];
      const double u = f.mean_vz[row * f.bins + k];
      total += n;
      EXPECT_EQ(n == 0, std::isnan(u)) << "row " << row << " bin " << k;
      if (n > 0) momentum += n * u, scale += n * std::fabs(u);
    }
    EXPECT_EQ(total, scene.derived.N) << "row " << row;
    // mean_vz is stored in single precision: each bin's mean to 6e-8 of itself.
    EXPECT_NEAR(momentum / scene.tube.length, c.J[row], 1e-7 * (1e-9 + scale / scene.tube.length));
    largest_flux = std::max(largest_flux, std::fabs(c.J[row]));
  }
  EXPECT_GT(largest_flux, 0.1) << "the spheres moved, so the check above compared something";
  // A window in time reads only its rows.
  const RunFields w = read_run_fields((dir / "run.h5").string(), f.t[5], f.t[9]);
  ASSERT_EQ(w.t.size(), 5u);
  EXPECT_TRUE(std::equal(w.count.begin(), w.count.end(), f.count.begin() + 5 * f.bins));
  fs::remove_all(dir);
}

// output.compress_fields changes how /fields is stored (shuffle and deflate on both tables, or no
// filter), never what it holds.
TEST(Fields, CompressedOrNotTheyHoldTheSameValues) {
  auto filters = [](const fs::path& file, const char* name) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
    const hid_t dcpl = H5Dget_create_plist(ds);
    const int n = H5Pget_nfilters(dcpl);
    H5Pclose(dcpl);
    H5Dclose(ds);
    H5Fclose(f);
    return n;
  };
  RunFields read[2];
  for (int compress = 0; compress < 2; ++compress) {
    const Scene scene = perigran::testing::paper_scene(
        {"run.steps=700", "output.frame_every=0", "output.fields_every=5",
         "output.field_bins=2048", // chunks of 131072 / 2048 = 64 rows
         std::string("output.compress_fields=") + (compress ? "true" : "false")});
    const fs::path dir = perigran::testing::fresh_dir("fields", compress ? "deflated" : "plain");
    fs::create_directories(dir);
    {
      auto session = RunSession::start(scene, dir);
      ASSERT_FALSE(session->simulation().run(700));
      session->finish();
      session->close();
    }
    for (const char* table : {run_layout::kFieldsCount, run_layout::kFieldsMeanVz})
      EXPECT_EQ(filters(dir / "run.h5", table), compress ? 2 : 0) << table;
    read[compress] = read_run_fields((dir / "run.h5").string());
    fs::remove_all(dir);
  }
  ASSERT_EQ(read[0].t.size(), 141u); // rows 0, 5, …, 700: two whole chunks of 64 and a part
  EXPECT_EQ(read[0].t, read[1].t);
  EXPECT_EQ(read[0].count, read[1].count);
  ASSERT_EQ(read[0].mean_vz.size(), read[1].mean_vz.size());
  for (std::size_t k = 0; k < read[0].mean_vz.size(); ++k)
    ASSERT_TRUE(read[0].mean_vz[k] == read[1].mean_vz[k] ||
                (std::isnan(read[0].mean_vz[k]) && std::isnan(read[1].mean_vz[k])))
        << k;
}

TEST(Fields, OffMeansNoGroupAndAClearMessage) {
  const Scene scene = perigran::testing::paper_scene({"run.steps=20", "output.fields_every=0"});
  const fs::path dir = perigran::testing::fresh_dir("fields", "off");
  fs::create_directories(dir);
  {
    auto session = RunSession::start(scene, dir);
    session->simulation().run(20);
    session->finish();
    session->close();
  }
  try {
    read_run_fields((dir / "run.h5").string());
    FAIL() << "a run without /fields was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("output.fields_every = 0"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

namespace {
std::vector<double> pvd_times(const fs::path& pvd) {
  std::ifstream in(pvd);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<double> times;
  const std::regex entry("timestep=\"([^\"]+)\"");
  for (auto m = std::sregex_iterator(text.begin(), text.end(), entry); m != std::sregex_iterator();
       ++m)
    times.push_back(std::stod((*m)[1]));
  return times;
}
} // namespace

// n frames per period T at the steps nearest to k T / n (T / (n dt) = 99.7 / 12 steps here, not
// a whole number), none before output.frames_from, and the .pvd lists their true times.
TEST(FrameSchedule, FramesPerPeriodFallAtTheStepsNearestToKTOverN) {
  const Scene scene = perigran::testing::paper_scene(
      {"run.steps=300", "output.frame_every=0", "output.frames_per_period=12",
       "output.frames_from=3.0", "output.wall_frames=false"});
  const fs::path dir = perigran::testing::fresh_dir("frames", "per-period");
  fs::create_directories(dir);
  {
    auto session = RunSession::start(scene, dir);
    ASSERT_FALSE(session->simulation().run(300));
    session->finish();
    session->close();
  }
  const double dt = scene.run.dt, T = scene.derived.period;
  const double apart = T / (12 * dt);
  std::vector<double> expected;
  for (int k = 0;; ++k) {
    const double step = std::nearbyint(k * apart);
    if (step > 300) break;
    if (step * dt >= 3.0) expected.push_back(step * dt);
  }
  const std::vector<double> got = pvd_times(dir / "particles.pvd");
  ASSERT_EQ(got.size(), expected.size());
  ASSERT_GE(got.size(), 30u); // 36 in 300 steps, less those before t = 3
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_NEAR(got[i], expected[i], 1e-9 * (1 + expected[i])) << "frame " << i;
  // Successive frames move the wave's phase by 1/12 of a period (± a step: each end rounds).
  for (std::size_t i = 1; i < got.size(); ++i)
    EXPECT_NEAR((got[i] - got[i - 1]) / T, 1.0 / 12, dt / T + 1e-9);
  fs::remove_all(dir);
}

TEST(FrameSchedule, TwoSchedulesOrMoreFramesThanStepsAreRefusedByName) {
  auto refused = [](const std::vector<std::string>& overrides, const std::string& words) {
    try {
      perigran::testing::paper_scene(overrides);
      ADD_FAILURE() << "accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  // Two schedules in one file are refused; a --set of one replaces the file's other.
  try {
    load_scene_string("[output]\nframe_every = 100\nframes_per_period = 12\n", {}, "two.toml");
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("two schedules"), std::string::npos) << e.what();
  }
  try {
    load_scene_string("[output]\nframe_every = 100\nframes_from = 5.0\n", {}, "from.toml");
    ADD_FAILURE() << "accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("output.frames_from"), std::string::npos) << e.what();
  }
  const Scene paper = perigran::testing::paper_scene();
  EXPECT_EQ(paper.output.frames_per_period, 12);
  EXPECT_EQ(paper.output.frames_from, 1074.0);
  const Scene steps = perigran::testing::paper_scene({"output.frame_every=100"});
  EXPECT_EQ(steps.output.frame_every, 100);
  EXPECT_EQ(steps.output.frames_per_period, 0);
  EXPECT_EQ(steps.output.frames_from, 0.0);
  const Scene none = perigran::testing::paper_scene({"output.frame_every=0"});
  EXPECT_EQ(none.output.frame_every + none.output.frames_per_period, 0) << "0 still means none";
  // Turning the schedule in time off keeps a schedule in steps set before it.
  const Scene off =
      perigran::testing::paper_scene({"output.frame_every=100", "output.frames_per_period=0"});
  EXPECT_EQ(off.output.frame_every, 100);
  EXPECT_EQ(off.output.frames_per_period, 0);
  EXPECT_EQ(off.output.frames_from, 0.0);
  const Scene neither = perigran::testing::paper_scene({"output.frames_per_period=0"});
  EXPECT_EQ(neither.output.frame_every + neither.output.frames_per_period, 0);
  const Scene six = perigran::testing::paper_scene({"output.frames_per_period=6"});
  EXPECT_EQ(six.output.frames_per_period, 6);
  EXPECT_EQ(six.output.frames_from, 1074.0);
  refused({"output.frame_every=0", "output.frames_per_period=500"}, "at most 99");
  refused({"output.frame_every=0", "output.frames_per_period=-1"}, "output.frames_per_period");
  refused({"output.frames_from=-1"}, "output.frames_from");
  refused({"output.field_bins=0"}, "output.field_bins");
  refused({"output.fields_every=-3"}, "output.fields_every");
}

TEST(FrameSchedule, AFrameSpacingNearWholePeriodsIsWarnedAbout) {
  const double T = 5.464;
  EXPECT_NE(frame_layout::aliasing_warning(100 * 0.0548, T), "");        // 1.003 periods
  EXPECT_NE(frame_layout::aliasing_warning(500 * 0.0548, T), "");        // 5.014 periods
  EXPECT_EQ(frame_layout::aliasing_warning(8.3 * 0.0548, T), "");        // 1/12 period
  EXPECT_EQ(frame_layout::aliasing_warning(150 * 0.0548, T), "");        // 1.5 periods
  EXPECT_EQ(frame_layout::aliasing_warning(100 * 0.0548, HUGE_VAL), ""); // no wave
  // And a run with such a schedule says so on stderr.
  const fs::path dir = perigran::testing::fresh_dir("frames", "aliased");
  std::string out;
  EXPECT_EQ(perigran::testing::run_cli("run " + perigran::testing::paper_scene_path() + " --out " +
                                           dir.string() +
                                           " --set run.steps=200 --set output.frame_every=100",
                                       &out),
            0);
  EXPECT_NE(out.find("output.frame_every: frames 5.48 time units apart are 1.0028 wave periods"),
            std::string::npos)
      << out;
  fs::remove_all(dir);
}
