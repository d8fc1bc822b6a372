// The reading side of the frames `perigran run` saves (layout: sim/io/frame_layout.h, written by
// sim/io/frame_writer.h): the ParaView collections DIR/particles.pvd and DIR/wall.pvd, each listing
// one .vtp file per saved step. Reading is per frame, so a sequence is streamed and memory does not
// grow with its length. Every reader refuses what it cannot read safely with an InputError.
#pragma once
#include "render/particle_frame.h"

#include <filesystem>
#include <optional>
#include <vector>

namespace perigran::render {

struct CollectionEntry {
  double time = 0.0;
  std::filesystem::path file; // resolved against the collection's folder
};

// Parses the <DataSet timestep=".." file=".."/> entries of a .pvd file, sorted by time.
// Throws InputError if the file is missing or malformed.
std::vector<CollectionEntry> read_collection(const std::filesystem::path& pvd);

struct FrameFiles {
  double time = 0.0;
  std::filesystem::path particles;
  std::optional<std::filesystem::path> wall;
};

// The frames of a run folder in time order. The wall collection is optional (a run may save
// only the transported spheres); when present, wall frames are matched to particle frames by
// time. Throws InputError if DIR/particles.pvd is missing or malformed.
std::vector<FrameFiles> list_run_frames(const std::filesystem::path& run_dir);

// Reads one frame. Throws InputError if a file is missing, truncated or lacks the points.
ParticleFrame read_frame(const FrameFiles& files);

// Reads one .vtp of spheres; time, step and J/J̃ come from its FieldData when present. With
// surface_out, a file of polygons without radii (a smooth wall's surface) sets it and reads as no
// spheres; without it, such a file is an InputError.
SphereSet read_sphere_file(const std::filesystem::path& vtp, ParticleFrame* labels_out = nullptr,
                           bool* surface_out = nullptr);

} // namespace perigran::render
