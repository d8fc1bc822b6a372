// run.h5 and the VTK series, read back with HDF5 and with VTK's own readers (those ParaView uses),
// and the command line's handling of bad input and of a killed run.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include "cli_runner.h"
#include "sim/io/run_file.h"
#include "test_scenes.h"

namespace fs = std::filesystem;
using namespace perigran;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("perigran-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

int run_cli(const std::string& args) {
  const std::string command = std::string(PERIGRAN_EXECUTABLE) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string scene_path() {
  return perigran::testing::paper_scene_path();
}

// The DataSet entries of a .pvd, parsed with VTK's XML parser.
std::vector<std::pair<double, std::string>> read_collection(const fs::path& pvd) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(pvd.c_str());
  EXPECT_EQ(parser->Parse(), 1) << pvd;
  std::vector<std::pair<double, std::string>> out;
  vtkXMLDataElement* root = parser->GetRootElement();
  if (!root) return out;
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  for (int i = 0; collection && i < collection->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* e = collection->GetNestedElement(i);
    out.emplace_back(std::stod(e->GetAttribute("timestep")), e->GetAttribute("file"));
  }
  return out;
}

} // namespace

TEST(Outputs, RunFileAndFramesReadBack) {
  const fs::path dir = fresh_dir("outputs");
  ASSERT_EQ(
      run_cli("run " + scene_path() + " --out " + dir.string() +
              " --set run.steps=300 --set output.timeseries_every=10 --set output.frame_every=100"),
      0);

  const RunFileContents c = read_run_file((dir / "run.h5").string());
  EXPECT_EQ(c.attribute("N"), "200");
  EXPECT_EQ(c.attribute("N_wall"), "9984");
  EXPECT_EQ(c.attribute("b"), "0.5");
  EXPECT_EQ(c.attribute("integrator"), "semi_implicit_euler");
  EXPECT_EQ(c.attribute("seed"), "1");
  EXPECT_EQ(c.attribute("format_version"), "1");
  EXPECT_FALSE(c.attribute("perigran_version").empty());
  EXPECT_EQ(c.attribute("control.w"), "2");
  EXPECT_NEAR(std::stod(c.attribute("J_tilde")), 7.32, 1e-12);
  EXPECT_NEAR(std::stod(c.attribute("dt")), 0.0548, 1e-15);
  EXPECT_NEAR(std::stod(c.attribute("c")), 1.83, 1e-12);

  ASSERT_EQ(c.t.size(), 31u); // steps 0, 10, …, 300
  for (std::size_t i = 0; i < c.t.size(); ++i) {
    EXPECT_EQ(c.step[i], static_cast<std::int64_t>(10 * i));
    EXPECT_NEAR(c.t[i], 10 * i * 0.0548, 1e-9);
    EXPECT_NEAR(c.J_over_Jtilde[i], c.J[i] / 7.32, 1e-12);
    EXPECT_GE(c.kinetic_energy[i], 0.0);
  }
  EXPECT_EQ(c.J[0], 0.0); // the rest start
  EXPECT_GT(c.contacts.back(), 0);
  ASSERT_GE(c.log.size(), 3u);
  EXPECT_EQ(c.log.front().kind, "start");
  EXPECT_EQ(c.log.back().kind, "end");
  EXPECT_EQ(c.log.back().step, 300);
  for (const auto& e : c.crossings) {
    EXPECT_TRUE(e.direction == 1 || e.direction == -1);
    EXPECT_GE(e.particle, 0);
    EXPECT_LT(e.particle, 200);
    EXPECT_LE(e.t, 300 * 0.0548 + 1e-9);
  }

  for (const char* name : {"particles", "wall"}) {
    const auto entries = read_collection(dir / (std::string(name) + ".pvd"));
    ASSERT_EQ(entries.size(), 4u) << name; // steps 0, 100, 200, 300
    for (std::size_t k = 0; k < entries.size(); ++k) {
      EXPECT_NEAR(entries[k].first, 100 * k * 0.0548, 1e-9);
      vtkNew<vtkXMLPolyDataReader> reader;
      reader->SetFileName((dir / entries[k].second).c_str());
      reader->Update();
      vtkPolyData* poly = reader->GetOutput();
      const vtkIdType expected_points = std::string(name) == "wall" ? 9984 : 200;
      ASSERT_EQ(poly->GetNumberOfPoints(), expected_points) << entries[k].second;
      EXPECT_EQ(poly->GetNumberOfVerts(), expected_points);
      for (const char* array : {"id", "radius", "velocity"})
        ASSERT_NE(poly->GetPointData()->GetArray(array), nullptr) << array;
      EXPECT_EQ(poly->GetPointData()->GetArray("velocity")->GetNumberOfComponents(), 3);
      EXPECT_DOUBLE_EQ(poly->GetPointData()->GetArray("radius")->GetTuple1(7), 0.5);
      EXPECT_DOUBLE_EQ(poly->GetPointData()->GetArray("id")->GetTuple1(7), 7.0);
      vtkDataArray* time = poly->GetFieldData()->GetArray("TIME");
      ASSERT_NE(time, nullptr);
      // A file holds the time it was written at: a wall frame listed again at a later time of
      // the same phase (output.reuse_wall_frames) keeps its first entry's.
      std::size_t first = 0;
      while (entries[first].second != entries[k].second)
        ++first;
      EXPECT_NEAR(time->GetTuple1(0), entries[first].first, 1e-9);
    }
  }
  // No temporary files are left behind.
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  fs::remove_all(dir);
}

// An output set to 0 steps writes nothing, not even at step 0 (the initial observation).
TEST(Outputs, AnOutputEveryZeroStepsWritesNoRowAtStepZeroEither) {
  const fs::path dir = fresh_dir("every-zero");
  ASSERT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() +
                    " --set run.steps=50 --set output.timeseries_every=0"
                    " --set output.fields_every=10 --set output.frames_per_period=0"),
            0);
  const RunFileContents c = read_run_file((dir / "run.h5").string());
  EXPECT_TRUE(c.t.empty()) << c.t.size() << " rows";
  EXPECT_TRUE(c.step.empty());
  fs::remove_all(dir);
}

TEST(Outputs, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = fresh_dir("bad");
  EXPECT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() + " --set control.w=3.5"), 2);
  EXPECT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() + " --set control.N=-3"), 2);
  EXPECT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() + " --set run.dt=2"), 2);
  EXPECT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() + " --set bogus.key=1"), 2);
  EXPECT_EQ(run_cli("run /nonexistent.toml --out " + dir.string()), 2);
  EXPECT_EQ(run_cli("run " + scene_path()), 2); // --out missing
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(run_cli("info /nonexistent/run.h5"), 2);
}

TEST(Outputs, ExistingOutputIsNeverOverwrittenWithoutForce) {
  const fs::path dir = fresh_dir("force");
  ASSERT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() + " --set run.steps=20"), 0);
  const auto written = fs::last_write_time(dir / "run.h5");
  EXPECT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() + " --set run.steps=20"), 2);
  EXPECT_EQ(fs::last_write_time(dir / "run.h5"), written);
  EXPECT_EQ(
      run_cli("run " + scene_path() + " --out " + dir.string() + " --set run.steps=30 --force"), 0);
  EXPECT_EQ(read_run_file((dir / "run.h5").string()).step.back(), 30);
  EXPECT_EQ(run_cli("info " + (dir / "run.h5").string()), 0);
  fs::remove_all(dir);
}

// A writer killed between the series of one flush leaves them at different lengths (the test
// below kills at a random moment; this one makes that moment): the reader gives the rows that
// every series holds.
TEST(Outputs, SeriesLeftAtDifferentLengthsReadAsTheRowsAllHold) {
  const fs::path dir = fresh_dir("torn");
  ASSERT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() + " --set run.steps=200"), 0);
  const std::size_t rows = read_run_file((dir / "run.h5").string()).t.size();
  ASSERT_EQ(rows, 21u); // steps 0, 10, ..., 200
  {
    const hid_t f = H5Fopen((dir / "run.h5").string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t ds =
        H5Dopen2(f, run_layout::column_path(run_layout::kTimeseries, run_layout::kContacts).c_str(),
                 H5P_DEFAULT);
    const hsize_t shorter[1] = {rows - 3};
    ASSERT_GE(H5Dset_extent(ds, shorter), 0);
    H5Dclose(ds);
    H5Fclose(f);
  }
  const RunFileContents c = read_run_file((dir / "run.h5").string());
  EXPECT_EQ(c.t.size(), rows - 3);
  for (const std::size_t n : {c.step.size(), c.J.size(), c.J_over_Jtilde.size(),
                              c.kinetic_energy.size(), c.max_overlap.size(), c.contacts.size()})
    EXPECT_EQ(n, rows - 3);
  fs::remove_all(dir);
}

TEST(Outputs, RunKilledWithSigkillLeavesAReadableFile) {
  const fs::path dir = fresh_dir("kill");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Flush at every opportunity (every 256 steps) so the test does not wait.
    const std::string out = dir.string();
    execl(PERIGRAN_EXECUTABLE, PERIGRAN_EXECUTABLE, "run", scene_path().c_str(), "--out",
          out.c_str(), "--set", "run.steps=100000000", "--set", "output.flush_seconds=0", "--set",
          "output.frame_every=0", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until a few flushes have happened, then kill without warning.
  for (int i = 0; i < 100; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (fs::exists(dir / "run.h5") && fs::file_size(dir / "run.h5") > 60000) break;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const RunFileContents c = read_run_file((dir / "run.h5").string());
  EXPECT_GT(c.t.size(), 10u);
  EXPECT_EQ(c.t.size(), c.J.size());
  EXPECT_EQ(c.t.size(), c.contacts.size());
  for (std::size_t i = 1; i < c.t.size(); ++i)
    ASSERT_GT(c.t[i], c.t[i - 1]);
  EXPECT_EQ(c.log.front().kind, "start"); // and no "end": it was killed
  EXPECT_NE(c.log.back().kind, "end");
  // Following it waits for a flush that never comes, then says so (exit 1).
  std::string out;
  EXPECT_EQ(perigran::testing::run_cli("info " + dir.string() + " --follow --idle 1", &out), 1);
  EXPECT_NE(out.find("nothing flushed for 1 s and no end logged"), std::string::npos) << out;
  fs::remove_all(dir);
}

// info --follow beside a run being written (SWMR): a line per flush, then the end, exit 0.
TEST(Outputs, InfoFollowsARunWhileItIsWrittenToItsEnd) {
  const fs::path dir = fresh_dir("follow");
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string out = dir.string();
    execl(PERIGRAN_EXECUTABLE, PERIGRAN_EXECUTABLE, "run", scene_path().c_str(), "--out",
          out.c_str(), "--set", "run.steps=60000", "--set", "output.flush_seconds=0.1", "--set",
          "output.frame_every=0", static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 200 && !fs::exists(dir / "run.h5"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::string out;
  const int follow =
      perigran::testing::run_cli("info " + dir.string() + " --follow --idle 60", &out);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(follow, 0) << out;
  EXPECT_NE(out.find("(60000 steps planned"), std::string::npos) << out;
  EXPECT_NE(out.find("the run logged its end at step 60000"), std::string::npos) << out;
  EXPECT_NE(out.find("step 60000/60000"), std::string::npos) << "the last rows were seen: " << out;
  fs::remove_all(dir);
}

TEST(Outputs, SameSeedSameSceneSameBytes) {
  const fs::path a = fresh_dir("bytes-a"), b = fresh_dir("bytes-b");
  // flush_seconds = 0: flushes every 256 steps, at the same steps under any load (a wall-clock
  // interval keeps the data but lets HDF5 lay the file out differently).
  const std::string common = " --set run.steps=400 --set output.frame_every=200 --set run.seed=5"
                             " --set output.flush_seconds=0";
  ASSERT_EQ(run_cli("run " + scene_path() + " --out " + a.string() + common), 0);
  ASSERT_EQ(run_cli("run " + scene_path() + " --out " + b.string() + common), 0);
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  for (const char* file : {"run.h5", "particles.pvd", "frames/particles_0000000400.vtp",
                           "frames/wall_0000000200.vtp"}) { // step 400 lists step 200's wall
    const std::string x = bytes(a / file), y = bytes(b / file);
    EXPECT_FALSE(x.empty()) << file;
    EXPECT_TRUE(x == y) << file << " differs between two identical runs";
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(WallFrames, ASmoothWallRunShowsTheSurfaceItSimulated) {
  // effects.wall = "smooth": wall.pvd holds the surface r = S(t, z) = a + b sin(2π(ct + z)/λ) as
  // triangles, not the lattice's spheres (which were not in the simulation).
  const fs::path dir = fresh_dir("smooth-wall-frames");
  ASSERT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() +
                    " --set run.steps=100 --set output.frame_every=100 --set effects.wall=smooth"
                    " --set control.w=1.0 --set run.initial=comoving"
                    " --set output.reuse_wall_frames=false"), // each frame exact at its time
            0);
  const Scene scene = perigran::testing::paper_scene({"effects.wall=smooth", "control.w=1.0"});
  const auto entries = read_collection(dir / "wall.pvd");
  ASSERT_EQ(entries.size(), 2u);
  for (const auto& [t, file] : entries) {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName((dir / file).c_str());
    reader->Update();
    vtkPolyData* poly = reader->GetOutput();
    EXPECT_EQ(poly->GetNumberOfVerts(), 0) << "no spheres";
    EXPECT_EQ(poly->GetPointData()->GetArray("radius"), nullptr);
    ASSERT_GT(poly->GetNumberOfPolys(), 10000) << file;
    ASSERT_NE(poly->GetPointData()->GetArray("velocity"), nullptr);
    double worst = 0;
    for (vtkIdType p = 0; p < poly->GetNumberOfPoints(); ++p) {
      double x[3];
      poly->GetPoint(p, x);
      const double S =
          scene.tube.a + scene.derived.b * std::sin(2 * M_PI * (scene.derived.c * t + x[2]) /
                                                    scene.tube.wavelength);
      worst = std::max(worst, std::fabs(std::hypot(x[0], x[1]) - S));
    }
    EXPECT_LT(worst, 1e-5) << file; // single precision
  }
  fs::remove_all(dir);
}

// The wall is periodic in time. Frames every 100 steps are 1.0028 wave periods apart, so their
// phases creep by 0.0028 λ: one within half a step's advance (c dt / 2 = 0.005 λ) of a frame
// already written is listed with that frame's file, which shows the wall where it is to within
// the motion of half a step, π b c dt / λ. output.reuse_wall_frames = false writes every one.
TEST(WallFrames, APhaseAlreadyWrittenIsListedWithThatFramesFile) {
  const Scene scene = perigran::testing::paper_scene({});
  const double bound =
      M_PI * scene.derived.b * scene.derived.c * scene.run.dt / scene.tube.wavelength;
  for (bool reuse : {true, false}) {
    const fs::path dir = fresh_dir(reuse ? "wall-reuse" : "wall-no-reuse");
    ASSERT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() +
                      " --set run.steps=1000 --set output.frames_per_period=0"
                      " --set output.frame_every=100 --set output.reuse_wall_frames=" +
                      (reuse ? "true" : "false")),
              0);
    const auto walls = read_collection(dir / "wall.pvd");
    const auto particles = read_collection(dir / "particles.pvd");
    ASSERT_EQ(walls.size(), 11u);
    ASSERT_EQ(particles.size(), 11u);
    std::set<std::string> files;
    for (std::size_t k = 0; k < walls.size(); ++k) {
      EXPECT_DOUBLE_EQ(walls[k].first, particles[k].first);
      const bool first_listing = files.insert(walls[k].second).second;
      vtkNew<vtkXMLPolyDataReader> reader;
      reader->SetFileName((dir / walls[k].second).c_str());
      reader->Update();
      vtkPolyData* poly = reader->GetOutput();
      ASSERT_EQ(poly->GetNumberOfPoints(), 9984);
      // Wall-sphere centres lie on r = a + d_w/2 + b sin(2π(ct + z)/λ) at the listed time.
      const double t = walls[k].first;
      double worst = 0;
      for (vtkIdType p = 0; p < poly->GetNumberOfPoints(); ++p) {
        double x[3];
        poly->GetPoint(p, x);
        const double r = scene.tube.a + 0.5 * scene.tube.wall_diameter +
                         scene.derived.b * std::sin(2 * M_PI * (scene.derived.c * t + x[2]) /
                                                    scene.tube.wavelength);
        worst = std::max(worst, std::fabs(std::hypot(x[0], x[1]) - r));
      }
      // With reuse every listing, the first too, shows the wall at the grid phase nearest its
      // time: at most half a step's advance of the wave away.
      (void)first_listing;
      EXPECT_LT(worst, (reuse ? bound : 0) + 1e-5) << walls[k].second << " at t = " << t;
    }
    if (reuse) {
      EXPECT_LT(files.size(), 8u) << "phases 0.0028 λ apart share files";
      EXPECT_GT(files.size(), 2u) << "phases more than 0.005 λ apart do not";
    } else {
      EXPECT_EQ(files.size(), 11u);
    }
    fs::remove_all(dir);
  }
}

// However many wall frames a run writes, their files number at most the phase grid's
// M = ⌈λ / (c dt)⌉ (100 on the paper's scene): here a frame every step for three periods, whose
// phases visit every grid phase three times.
TEST(WallFrames, TheWallFilesOfARunNumberAtMostTheStepsInAPeriod) {
  const Scene scene = perigran::testing::paper_scene({});
  const auto M =
      static_cast<std::size_t>(std::ceil(scene.tube.wavelength / (scene.derived.c * scene.run.dt)));
  ASSERT_EQ(M, 100u);
  const fs::path dir = fresh_dir("wall-grid");
  ASSERT_EQ(run_cli("run " + scene_path() + " --out " + dir.string() +
                    " --set run.steps=300 --set output.frame_every=1"),
            0);
  const auto walls = read_collection(dir / "wall.pvd");
  ASSERT_EQ(walls.size(), 301u);
  std::set<std::string> files;
  for (const auto& entry : walls)
    files.insert(entry.second);
  EXPECT_LE(files.size(), M);
  EXPECT_GE(files.size(), M - 1) << "a phase every 1/99.7 of a period visits the whole grid";
  std::size_t on_disk = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames"))
    on_disk += e.path().filename().string().rfind("wall_", 0) == 0;
  EXPECT_EQ(on_disk, files.size()); // every file written is listed
  fs::remove_all(dir);
}
