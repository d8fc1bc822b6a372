// The thin .vtp encoder (sim/io/vtp_spheres.h) against VTK's own writer: byte for byte the same
// files, for real states of the paper's scene (spheres in double, the wall in float), polydisperse
// spheres, values that print in exponent form and frames that fall back to VTK; and what VTK's
// reader reads from them is exactly what was written.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "sim/io/frame_writer.h"
#include "sim/run/simulation.h"
#include "sim/setup/random.h"
#include "sim/wall/wall_frame.h"
#include "test_scenes.h"

namespace perigran {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Two series of the same frames, one per encoder, in two folders.
struct TwoWriters {
  fs::path root =
      fs::temp_directory_path() / ("perigran-vtp-" + std::to_string(::getpid()) + "-" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  FrameSeriesWriter thin{(root / "thin").string(), "s", FrameEncoder::Thin};
  FrameSeriesWriter vtk{(root / "vtk").string(), "s", FrameEncoder::Vtk};
  ~TwoWriters() { fs::remove_all(root); }
  template <class M>
  void write(std::int64_t step, double t, double Jn, const M& x, const M& v, double radius,
             const Eigen::VectorXd* d = nullptr) {
    thin.write(step, t, Jn, x, v, radius, d);
    vtk.write(step, t, Jn, x, v, radius, d);
  }
  // Every file of the thin series equals the VTK series' file of the same name.
  void expect_same_bytes() const {
    ASSERT_EQ(thin.entries().size(), vtk.entries().size());
    for (const auto& [t, file] : thin.entries()) {
      const std::string a = read_bytes(root / "thin" / file), b = read_bytes(root / "vtk" / file);
      ASSERT_FALSE(b.empty()) << file;
      EXPECT_TRUE(a == b) << file << ": " << a.size() << " bytes against VTK's " << b.size()
                          << "; first difference at byte "
                          << std::distance(
                                 a.begin(),
                                 std::mismatch(a.begin(), a.end(), b.begin(), b.end()).first);
    }
  }
};

TEST(VtpSpheres, RealFramesOfThePapersSceneAreVtksBytes) {
  Scene scene = testing::paper_scene();
  Simulation sim(scene);
  Wall wall = make_wall(scene);
  WallFrame wf;
  TwoWriters particles, walls;
  for (int k = 0; k < 4; ++k) {
    if (k > 0) {
      ASSERT_FALSE(sim.run(700));
    }
    const auto& s = sim.state();
    particles.write(s.step, s.time, 0.25 * k, s.position, s.velocity, 0.5);
    visit_wall(wall, [&](auto& w) {
      w.update(s.time);
      w.frame(wf);
    });
    ASSERT_GT(wf.sphere_diameter, 0);
    walls.write(s.step, s.time, 0.25 * k, wf.points, wf.velocities, 0.5 * wf.sphere_diameter);
  }
  particles.expect_same_bytes();
  walls.expect_same_bytes();
}

TEST(VtpSpheres, PolydisperseAndExponentValuesAreVtksBytes) {
  TwoWriters w;
  const int n = 37;
  Eigen::Matrix3Xd x(3, n), v(3, n);
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      x(c, i) = std::pow(-1.7, i % 9) * std::pow(10.0, (i * 7 + c * 3) % 41 - 20);
      v(c, i) = (i == 3 ? 0.0 : std::sin(1.0 + i + 5 * c)) * 1e-7;
    }
    d[i] = 0.7 + 0.6 * i / (n - 1.0);
  }
  w.write(0, 0.0, 0.0, x, v, 0.5, &d);
  w.write(123456789012345, 1.0 / 3.0, -2.5e-17, x, v, 0.5, &d);
  w.write(5, 7e22, 1.0, x, v, 0.25); // one radius, then the same arrays again
  w.write(6, 7.5e22, 1.0, x, v, 0.25);
  Eigen::Matrix3Xf xf = x.cast<float>(), vf = v.cast<float>();
  TwoWriters f;
  f.write(1, 0.1, 0.2, xf, vf, 0.3);
  f.write(2, 0.2, 0.4, xf, vf, 0.3);
  w.expect_same_bytes();
  f.expect_same_bytes();
}

TEST(VtpSpheres, AFrameWithAValueThatIsNotFiniteIsWrittenByVtk) {
  TwoWriters w;
  Eigen::Matrix3Xd x = Eigen::Matrix3Xd::Constant(3, 4, 1.0), v = x;
  w.write(1, 1.0, 1.0, x, v, 0.5);
  v(1, 2) = std::numeric_limits<double>::quiet_NaN();
  w.write(2, 2.0, 1.0, x, v, 0.5);
  v(1, 2) = 0;
  w.write(3, 3.0, std::numeric_limits<double>::quiet_NaN(), x, v, 0.5); // J~ = 0
  x(0, 0) = std::numeric_limits<double>::infinity();
  w.write(4, 4.0, 1.0, x, v, 0.5);
  w.expect_same_bytes();
}

TEST(VtpSpheres, VtksReaderReadsBackExactlyWhatWasWritten) {
  Scene scene = testing::paper_scene();
  Simulation sim(scene);
  ASSERT_FALSE(sim.run(500));
  const auto& s = sim.state();
  const fs::path dir =
      fs::temp_directory_path() / ("perigran-vtp-read-" + std::to_string(::getpid()));
  {
    FrameSeriesWriter writer(dir.string(), "p");
    writer.write(s.step, s.time, 0.75, s.position, s.velocity, 0.5);
    writer.write(s.step + 1, s.time + 1, 0.5, s.position, s.velocity, 0.5);
    for (const auto& [t, file] : writer.entries()) {
      vtkNew<vtkXMLPolyDataReader> reader;
      reader->SetFileName((dir / file).c_str());
      reader->Update();
      vtkPolyData* poly = reader->GetOutput();
      ASSERT_EQ(poly->GetNumberOfPoints(), s.size()) << file;
      ASSERT_EQ(poly->GetNumberOfVerts(), s.size());
      EXPECT_EQ(poly->GetNumberOfPolys(), 0);
      vtkDataArray* id = poly->GetPointData()->GetArray("id");
      vtkDataArray* radius = poly->GetPointData()->GetArray("radius");
      vtkDataArray* velocity = poly->GetPointData()->GetArray("velocity");
      ASSERT_TRUE(id && radius && velocity);
      EXPECT_STREQ(poly->GetPointData()->GetScalars()->GetName(), "radius");
      for (vtkIdType i = 0; i < s.size(); ++i) {
        EXPECT_EQ(id->GetTuple1(i), static_cast<double>(i));
        EXPECT_EQ(radius->GetTuple1(i), 0.5);
        double p[3];
        poly->GetPoint(i, p);
        for (int c = 0; c < 3; ++c) {
          ASSERT_EQ(p[c], s.position(c, i)) << file << " sphere " << i;
          ASSERT_EQ(velocity->GetComponent(i, c), s.velocity(c, i));
        }
      }
      EXPECT_EQ(poly->GetFieldData()->GetArray("TIME")->GetTuple1(0), t);
      EXPECT_EQ(poly->GetFieldData()->GetArray("J_over_Jtilde")->GetTuple1(0),
                t == s.time ? 0.75 : 0.5);
      EXPECT_EQ(poly->GetFieldData()->GetArray("step")->GetTuple1(0),
                static_cast<double>(t == s.time ? s.step : s.step + 1));
    }
  }
  fs::remove_all(dir);
}

// A frame under a new name is written in place (no reader looks at it before the .pvd lists it);
// one whose name is already there (a resumed run writing a frame again, which the .pvd on disk may
// list) and the .pvd itself are replaced whole by a rename: a reader holding the old file keeps
// reading the old bytes. Checked through a hard link to the old file.
TEST(VtpSpheres, AnExistingFrameOrListingIsReplacedWholeANewOneWrittenInPlace) {
  Eigen::Matrix3Xd x = Eigen::Matrix3Xd::Random(3, 5), v = Eigen::Matrix3Xd::Zero(3, 5);
  const fs::path dir =
      fs::temp_directory_path() / ("perigran-vtp-replace-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto slurp = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  {
    FrameSeriesWriter writer(dir.string(), "p");
    writer.write(1, 1.0, 0.5, x, v, 0.5);
    writer.write_collection();
    const fs::path frame = dir / writer.entries()[0].second, pvd = dir / "p.pvd";
    ASSERT_TRUE(fs::exists(frame));
    EXPECT_EQ(fs::hard_link_count(frame), 1u);
    fs::create_hard_link(frame, dir / "old-frame");
    fs::create_hard_link(pvd, dir / "old-pvd");
    const std::string old_frame = slurp(frame), old_pvd = slurp(pvd);
    x(0, 0) += 1; // the frame at step 1 written again, with other positions
    FrameSeriesWriter again(dir.string(), "p");
    again.write(1, 1.0, 0.5, x, v, 0.5);
    again.write(2, 2.0, 0.5, x, v, 0.5);
    again.write_collection();
    EXPECT_EQ(slurp(dir / "old-frame"), old_frame); // the old inode untouched
    EXPECT_NE(slurp(frame), old_frame);             // the name holds the new frame
    EXPECT_EQ(slurp(dir / "old-pvd"), old_pvd);
    EXPECT_NE(slurp(pvd), old_pvd);
    EXPECT_EQ(fs::hard_link_count(frame), 1u); // a new inode
    for (const auto& e : fs::recursive_directory_iterator(dir))
      EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
  fs::remove_all(dir);
}

} // namespace
} // namespace perigran

// The thin encoder prints a header's extremes with std::to_chars (general, 11 digits), which the
// standard defines as printf's "%.11g", VTK's format: the same characters, here checked on
// doubles of every magnitude and sign, whole numbers, halfway cases of the 11th digit, zeros.
TEST(VtpSpheres, ExtremesPrintAsPrintfsElevenDigits) {
  perigran::SplitMix64 rng(11);
  std::vector<double> values = {0.0,           -0.0,          0.5,    1.0,   -1.0,
                                49.427434123,  0.55418870062, 1e-300, 1e300, 123456789012.5,
                                1.00000000005, 9.99999999995, 2.5e-5};
  for (int k = 0; k < 20000; ++k) {
    const double mantissa = rng.uniform() * 2 - 1;
    const int exponent = static_cast<int>(rng.uniform() * 80) - 40;
    values.push_back(std::ldexp(mantissa, exponent));
    values.push_back(std::round(mantissa * 1e6)); // whole numbers
  }
  for (const double v : values) {
    char expected[40], got[40];
    std::snprintf(expected, sizeof expected, "%.11g", v);
    *std::to_chars(got, got + sizeof got - 1, v, std::chars_format::general, 11).ptr = '\0';
    ASSERT_STREQ(got, expected) << v;
  }
}
