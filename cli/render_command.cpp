// perigran render DIR --out FRAMES: draws the frames a run saved (particles.pvd / wall.pvd
// and their .vtp files) into numbered PNGs or one montage, off-screen through OSMesa.
#include "commands.h"

#include "render/input_error.h"
#include "render/option_values.h"
#include "render/render_job.h"

#include <iostream>
#include <memory>

namespace perigran::cli {

namespace {

struct RenderOptions {
  std::string run_dir, beside, out, view = "side", size = "800x800", colour_by = "none", range;
  std::string eye, target, up;
  int every = 1, montage = 0;
  double from = 0, to = 0, zoom = 1.0, fov = 30.0, cutaway = 90.0;
  bool perspective = false, no_wall = false, no_labels = false;
  CLI::Option* from_option = nullptr;
  CLI::Option* to_option = nullptr;
};

render::RenderRequest to_request(const RenderOptions& o) {
  using namespace render;
  RenderRequest r;
  r.run_dir = o.run_dir;
  if (!o.beside.empty()) r.beside_run_dir = o.beside;
  r.out = o.out;
  const auto preset = parse_view_preset(o.view);
  if (!preset) throw InputError("unknown --view \"" + o.view + "\" (expected side, end or oblique)");
  r.camera.preset = *preset;
  r.camera.projection = o.perspective ? Projection::perspective : Projection::orthographic;
  r.camera.zoom = o.zoom;
  r.camera.fov_y_degrees = o.fov;
  if (!o.eye.empty()) r.camera.eye = parse_vector(o.eye, "--eye");
  if (!o.target.empty()) r.camera.target = parse_vector(o.target, "--target");
  if (!o.up.empty()) r.camera.up = parse_vector(o.up, "--up");
  std::tie(r.width, r.height) = parse_image_size(o.size);
  r.selection.every = o.every;
  r.selection.montage = o.montage;
  if (o.from_option->count()) r.selection.from = o.from;
  if (o.to_option->count()) r.selection.to = o.to;
  const auto colour_by = parse_colour_by(o.colour_by);
  if (!colour_by) throw InputError("unknown --color-by \"" + o.colour_by + "\" (expected speed, vz or none)");
  r.colour_by = *colour_by;
  if (!o.range.empty()) {
    const auto v = parse_number_list(o.range, ',', "--range");
    if (v.size() != 2 || !(v[0] < v[1])) throw InputError("--range \"" + o.range + "\" must be LOW,HIGH with LOW < HIGH");
    r.colour_range = ValueRange{v[0], v[1]};
  }
  r.cutaway_degrees = o.cutaway;
  r.draw_wall = !o.no_wall;
  r.labels = !o.no_labels;
  return r;
}

int render_run(const RenderOptions& options) {
  try {
    const render::RenderRequest request = to_request(options);
    render::SphereRenderer renderer;
    render::run_render(request, renderer, std::cout);
    return 0;
  } catch (const render::InputError& e) {
    std::cerr << "perigran render: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "perigran render: failed: " << e.what() << "\n";
    return 1;
  }
}

} // namespace

void add_render_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = app.add_subcommand("render", "Render the frames saved by `perigran run` to PNG images (off-screen)");
  cmd->add_option("dir", o->run_dir, "run folder (the --out of perigran run, holding particles.pvd)")->required();
  cmd->add_option("--out", o->out, "output folder for frame_NNNNNN.png; with --montage a folder or a .png file")
      ->required();
  cmd->add_option("--view", o->view, "camera preset: side (axis vertical, wave upward), end, oblique")
      ->capture_default_str();
  cmd->add_option("--size", o->size, "image size WIDTHxHEIGHT in pixels")->capture_default_str();
  cmd->add_option("--every", o->every, "use every K-th saved frame")->capture_default_str();
  o->from_option = cmd->add_option("--from", o->from, "first time to render");
  o->to_option = cmd->add_option("--to", o->to, "last time to render");
  cmd->add_option("--color-by", o->colour_by, "colour transported spheres by speed, vz or none (viridis, with a bar)")
      ->capture_default_str();
  cmd->add_option("--range", o->range, "colour-map range LOW,HIGH (default: over the selected frames)");
  cmd->add_option("--montage", o->montage, "one image of N frames side by side in time order (like Fig. 1(b))");
  cmd->add_option("--beside", o->beside, "a second run folder drawn to the right at the same times");
  cmd->add_flag("--perspective", o->perspective, "perspective instead of orthographic projection");
  cmd->add_option("--fov", o->fov, "vertical field of view in degrees (perspective)")->capture_default_str();
  cmd->add_option("--zoom", o->zoom, "magnification about the target")->capture_default_str();
  cmd->add_option("--eye", o->eye, "explicit camera position x,y,z (overrides --view)");
  cmd->add_option("--target", o->target, "point looked at x,y,z (default: centre of the tube)");
  cmd->add_option("--up", o->up, "camera up vector x,y,z (default -z: the paper's wave travels upward)");
  cmd->add_option("--cutaway", o->cutaway, "half-angle in degrees of the wall wedge removed facing the viewer (0: none)")
      ->capture_default_str();
  cmd->add_flag("--no-wall", o->no_wall, "draw the transported spheres only");
  cmd->add_flag("--no-labels", o->no_labels, "leave out the time and J/J~ label");
  cmd->callback([o, &exit_status] { exit_status = render_run(*o); });
}

} // namespace perigran::cli
