// perigran paraview DIR: writes DIR/view.py, a ParaView Python script that opens the run's frames
// as perigran render shows them: spheres at their true radii, coloured by the velocity along the
// wave, the wall cut away on the viewer's side, the side view's camera.
//   paraview --script=DIR/view.py                    interactive
//   pvbatch DIR/view.py --screenshot OUT.png [--time T] [--size WxH]   headless (xvfb-run -a)
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "render/input_error.h"
#include "render/paraview_view.h"
#include "sim/io/run_file.h"

namespace perigran::cli {

namespace {

namespace fs = std::filesystem;

int write_view(const std::string& dir) {
  const fs::path run_dir(dir);
  try {
    render::check_frames_to_view(run_dir);
  } catch (const render::InputError& e) {
    std::cerr << "perigran paraview: " << e.what() << "\n";
    return 2;
  }
  render::ParaviewViewSettings view;
  std::string &L = view.tube_length, &c = view.wave_speed, &wall = view.wall;
  const fs::path run_file = run_dir / "run.h5";
  if (fs::exists(run_file)) {
    try {
      const RunFileContents r = read_run_file(run_file.string());
      L = r.attribute("tube.length"), c = r.attribute("c"), wall = r.attribute("effects.wall");
      for (const std::string* v : {&L, &c})
        (void)std::stod(*v); // numbers, or the file is not a run's
    } catch (const std::exception& e) {
      std::cerr << "perigran paraview: " << e.what() << "\n";
      return 2;
    }
  } else {
    std::cerr << "perigran paraview: note: " << dir
              << " has no run.h5: the view assumes the paper's tube (L = 50, c = 1.83)\n";
  }
  const std::string script = render::paraview_view_script(view);
  const fs::path out = run_dir / "view.py";
  std::ofstream f(out);
  f << script;
  if (!f) {
    std::cerr << "perigran paraview: " << out.string() << ": cannot write\n";
    return 1;
  }
  std::cout << out.string() << "\n"
            << "  paraview --script=" << out.string() << "\n"
            << "  xvfb-run -a pvbatch " << out.string() << " --screenshot view.png [--time T]\n";
  return 0;
}

} // namespace

void add_paraview_command(CLI::App& app, int& exit_status) {
  auto dir = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand(
      "paraview", "Write DIR/view.py: the run's frames set up in ParaView as perigran render shows "
                  "them (true radii, coloured by u, wall cut away, side view)");
  cmd->add_option("dir", *dir, "run folder holding particles.pvd")->required();
  cmd->callback([dir, &exit_status] { exit_status = write_view(*dir); });
}

} // namespace perigran::cli
