// The ParaView script `perigran paraview` writes as DIR/view.py: the run's frames set up as
// `perigran render` shows them (true radii, coloured by u = −v_z, the wall in render's colour and
// cut away on the viewer's side, the side view's camera). The script is render/paraview_view.py,
// embedded at build time; its @NAME@ fields are filled from the run.
#pragma once
#include <filesystem>
#include <string>

namespace perigran::render {

struct ParaviewViewSettings {
  std::string tube_length = "50";  // tube.length, as run.h5 stores it
  std::string wave_speed = "1.83"; // c = strain_rate · wavelength
  std::string wall = "lattice";    // effects.wall
};

// The script with the settings filled in.
std::string paraview_view_script(const ParaviewViewSettings& settings);

// Throws InputError when `run_dir` holds no particles.pvd or it lists no frames, naming why.
void check_frames_to_view(const std::filesystem::path& run_dir);

} // namespace perigran::render
