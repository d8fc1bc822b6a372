// perigran paraview DIR: writes DIR/view.py, a ParaView Python script that opens the run's frames
// as perigran render shows them: spheres at their true radii, coloured by the velocity along the
// wave, the wall cut away on the viewer's side, the side view's camera.
//   paraview --script=DIR/view.py                    interactive
//   pvbatch DIR/view.py --screenshot OUT.png [--time T] [--size WxH]   headless (xvfb-run -a)
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>

#include "cli/commands.h"
#include "sim/io/run_file.h"

namespace perigran::cli {

namespace {

namespace fs = std::filesystem;

// The script; its settings are those of docs/outputs.md's "Opening the outputs in ParaView" and of
// perigran render's side view (eye on +x, up = −z so the wave travels upward, the half of the
// wall with x > 0 removed).
const char* kScript =
    R"PY(# Written by `perigran paraview`: this run's frames, set up as `perigran render` shows them.
#   paraview --script=view.py                                   (interactive)
#   pvbatch view.py --screenshot OUT.png [--time T] [--size WxH]  (headless: xvfb-run -a pvbatch ...)
import os
import sys

from paraview.simple import *

HERE = os.path.dirname(os.path.abspath(__file__))
TUBE_LENGTH = @L@   # tube.length
WAVE_SPEED = @C@    # c = strain_rate * wavelength
WALL = "@WALL@"     # effects.wall

args = sys.argv[1:]
def option(name, default=None):
    return args[args.index(name) + 1] if name in args and args.index(name) + 1 < len(args) else default

view = GetActiveViewOrCreate("RenderView")
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.OrientationAxesVisibility = 0

def true_radius_spheres(display):
    # Point Gaussian with the Sphere shader, scaled by the radius array, no scale function:
    # each point is drawn as a sphere of its own radius.
    display.SetRepresentationType("Point Gaussian")
    display.ShaderPreset = "Sphere"
    display.GaussianRadius = 1.0
    display.ScaleByArray = 1
    display.SetScaleArray = ["POINTS", "radius"]
    display.UseScaleFunction = 0

particles = PVDReader(registrationName="particles", FileName=os.path.join(HERE, "particles.pvd"))
# u = -v_z: the velocity along the wave (it travels toward -z), as J and the kymograph use it.
along = Calculator(registrationName="u along the wave", Input=particles)
along.ResultArrayName = "u_along_wave"
along.Function = "-velocity_Z"
shown = Show(along, view)
true_radius_spheres(shown)
ColorBy(shown, ("POINTS", "u_along_wave"))
lut = GetColorTransferFunction("u_along_wave")
lut.ApplyPreset("Viridis (matplotlib)", True)
lut.RescaleTransferFunction(0.0, max(1e-6, 1.2 * WAVE_SPEED))
shown.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = "u along the wave"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0, 0, 0]

wall_file = os.path.join(HERE, "wall.pvd")
if os.path.exists(wall_file):
    wall = PVDReader(registrationName="wall", FileName=wall_file)
    # The cutaway: the half of the wall facing the viewer (x > 0) is clipped away.
    cut = Clip(registrationName="wall, cut away on the viewer's side", Input=wall)
    cut.ClipType = "Plane"
    cut.ClipType.Origin = [0.0, 0.0, 0.0]
    cut.ClipType.Normal = [1.0, 0.0, 0.0]
    cut.Invert = 1  # keep x < 0
    if WALL == "lattice":
        # Real sphere glyphs (diameter 2 r: VTK's sphere source has radius 0.5): 9984 Point
        # Gaussian sprites overlap so densely that their dark rims turn the far wall black.
        balls = Glyph(registrationName="wall spheres", Input=cut, GlyphType="Sphere")
        balls.ScaleArray = ["POINTS", "radius"]
        balls.ScaleFactor = 2.0
        balls.GlyphMode = "All Points"
        balls.GlyphType.ThetaResolution = 12
        balls.GlyphType.PhiResolution = 12
        wall_shown = Show(balls, view)
    else:
        wall_shown = Show(cut, view)  # the smooth wall's surface
    ColorBy(wall_shown, None)
    wall_shown.AmbientColor = wall_shown.DiffuseColor = [0.75, 0.75, 0.78]

# The side view: looking along -x at the tube, its axis vertical, the wave travelling upward.
view.CameraParallelProjection = 1
view.CameraFocalPoint = [0.0, 0.0, TUBE_LENGTH / 2]
view.CameraPosition = [4 * TUBE_LENGTH, 0.0, TUBE_LENGTH / 2]
view.CameraViewUp = [0.0, 0.0, -1.0]
view.CameraParallelScale = 0.52 * TUBE_LENGTH

scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
times = list(particles.TimestepValues) if particles.TimestepValues else [0.0]
wanted = option("--time")
t = float(wanted) if wanted is not None else times[-1]
scene.AnimationTime = min(times, key=lambda x: abs(x - t))

out = option("--screenshot")
if out:
    width, height = (int(v) for v in option("--size", "800x800").split("x"))
    SaveScreenshot(out, view, ImageResolution=[width, height])
    print(out)
else:
    Render(view)
)PY";

void replace_all(std::string& text, const std::string& key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at))
    text.replace(at, key.size(), value), at += value.size();
}

int write_view(const std::string& dir) {
  const fs::path run_dir(dir), pvd = run_dir / "particles.pvd";
  if (!fs::exists(pvd)) {
    std::cerr << "perigran paraview: " << dir
              << ": no particles.pvd (the run wrote no frames: set output.frames_per_period or "
                 "output.frame_every)\n";
    return 2;
  }
  {
    std::ifstream in(pvd);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("<DataSet") == std::string::npos) {
      std::cerr << "perigran paraview: " << pvd.string()
                << ": lists no frames (the run ended before its first frame: see "
                   "output.frames_from)\n";
      return 2;
    }
  }
  std::string L = "50.0", c = "1.83", wall = "lattice";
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
  std::string script = kScript;
  replace_all(script, "@L@", L);
  replace_all(script, "@C@", c);
  replace_all(script, "@WALL@", wall);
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
