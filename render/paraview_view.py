# Written by `perigran paraview`: this run's frames, set up as `perigran render` shows them.
#   paraview --script=view.py                                   (interactive)
#   pvbatch view.py --screenshot OUT.png [--time T] [--size WxH]  (headless: xvfb-run -a pvbatch ...)
import os
import sys

from paraview.simple import *

HERE = os.path.dirname(os.path.abspath(__file__))
TUBE_LENGTH = @L@   # tube.length
WAVE_SPEED = @C@    # c = strain_rate * wavelength
WALL = "@WALL@"     # effects.wall
WALL_RGB = [@WALL_RGB@]  # the colour perigran render gives the wall (Fig. 1 of the paper)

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
    wall_shown.AmbientColor = wall_shown.DiffuseColor = WALL_RGB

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
