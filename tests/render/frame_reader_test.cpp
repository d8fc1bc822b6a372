#include "fixture_run.h"
#include "render/input_error.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace perigran::render;
namespace fs = std::filesystem;

namespace {

TEST(FrameReader, RunFolderRoundTripKeepsPositionsArraysAndLabels) {
  const fs::path dir = fixtures::fresh_folder("series_round_trip");
  std::vector<ParticleFrame> frames{fixtures::make_small_frame(2.0, 200),
                                    fixtures::make_small_frame(1.0, 100)};
  fixtures::write_fixture_run(dir, frames);
  const std::vector<FrameFiles> listed = list_run_frames(dir);
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0].time, 1.0); // sorted by time
  ASSERT_TRUE(listed[0].wall.has_value());
  const ParticleFrame back = read_frame(listed[1]);
  EXPECT_EQ(back.time, 2.0);
  EXPECT_EQ(back.step, 200);
  EXPECT_TRUE(back.has_j_over_jtilde);
  EXPECT_DOUBLE_EQ(back.j_over_jtilde, frames[0].j_over_jtilde);
  ASSERT_EQ(back.transported.size(), frames[0].transported.size());
  ASSERT_EQ(back.wall.size(), frames[0].wall.size());
  EXPECT_EQ(back.transported.centres[3].z, frames[0].transported.centres[3].z);
  EXPECT_EQ(back.transported.velocities[3].z, frames[0].transported.velocities[3].z);
  EXPECT_EQ(back.wall.ids[5], 5); // the run's writer numbers the spheres of a series 0, 1, ...
  EXPECT_EQ(back.wall.radii[5], 0.5);
}

TEST(FrameReader, CollectionParserReadsTheRunsFormatAndRejectsOthers) {
  const fs::path dir = fixtures::fresh_folder("series_pvd");
  std::ofstream(dir / "a.pvd")
      << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
         "header_type=\"UInt64\">\n<Collection>\n"
         "<DataSet timestep=\"5.4800000000000102\" group=\"\" part=\"0\" "
         "file=\"frames/particles_0000000100.vtp\"/>\n"
         "<DataSet timestep='0' file='frames/particles_0000000000.vtp'/>\n"
         "</Collection>\n</VTKFile>\n";
  const auto entries = read_collection(dir / "a.pvd");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].time, 0.0);
  EXPECT_EQ(entries[1].time, 5.4800000000000102); // all 17 digits kept
  EXPECT_EQ(entries[1].file, dir / "frames/particles_0000000100.vtp");
  std::ofstream(dir / "b.pvd")
      << "<VTKFile type=\"Collection\"><Collection><DataSet file=\"x.vtp\"/>";
  EXPECT_THROW(read_collection(dir / "b.pvd"), InputError);
  std::ofstream(dir / "c.pvd")
      << "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"1x\" file=\"x\"/>";
  EXPECT_THROW(read_collection(dir / "c.pvd"), InputError);
  std::ofstream(dir / "d.pvd") << "hello";
  EXPECT_THROW(read_collection(dir / "d.pvd"), InputError);
  EXPECT_THROW(read_collection(dir / "missing.pvd"), InputError);
  EXPECT_THROW(list_run_frames(dir / "no_such_run"), InputError);
  EXPECT_THROW(list_run_frames(dir), InputError); // a folder without particles.pvd
}

TEST(FrameReader, MissingOrTruncatedFrameFilesAreBadInput) {
  const fs::path dir = fixtures::fresh_folder("series_bad_frames");
  fixtures::write_fixture_run(
      dir, {fixtures::make_small_frame(0.0, 0), fixtures::make_small_frame(1.0, 100)});
  const auto listed = list_run_frames(dir);
  fs::remove(*listed[0].wall);
  EXPECT_THROW(read_frame(listed[0]), InputError);
  const fs::path particles = listed[1].particles;
  fs::resize_file(particles, fs::file_size(particles) / 2);
  EXPECT_THROW(read_frame(listed[1]), InputError);
  fs::resize_file(particles, 0);
  EXPECT_THROW(read_frame(listed[1]), InputError);
}

TEST(FrameReader, AWallCollectionMissingAFrameTimeIsBadInput) {
  const fs::path dir = fixtures::fresh_folder("series_wall_mismatch");
  fixtures::write_fixture_run(
      dir, {fixtures::make_small_frame(0.0, 0), fixtures::make_small_frame(1.0, 100)});
  perigran::FrameSeriesWriter walls(dir.string(), perigran::frame_layout::kWall);
  walls.restore({{0.0, fixtures::frame_file_name("wall", 0)}});
  walls.write_collection();
  EXPECT_THROW(list_run_frames(dir), InputError);
  fs::remove(dir / "wall.pvd"); // no wall collection at all: transported spheres only
  const auto listed = list_run_frames(dir);
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_FALSE(listed[0].wall.has_value());
  EXPECT_EQ(read_frame(listed[0]).wall.size(), 0u);
}

} // namespace
