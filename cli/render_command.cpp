// perigran render DIR --out FRAMES: draws the frames a run saved (particles.pvd / wall.pvd
// and their .vtp files) into numbered PNGs or one montage, off-screen through OSMesa.
#include "cli/commands.h"
#include "sim/session/output_folder.h"

#include "render/frame_reader.h"
#include "render/input_error.h"
#include "render/option_values.h"
#include "render/render_job.h"
#include "sim/io/frame_layout.h"
#include "sim/io/run_file.h"

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace perigran::cli {

namespace {

struct RenderOptions {
  std::string run_dir, beside, out, movie, view = "side", size = "800x800", colour_by = "none",
                                           range;
  int fps = 12;
  CLI::Option* fps_option = nullptr;
  std::string eye, target, up;
  int every = 1, montage = 0;
  double from = 0, to = 0, zoom = 1.0, fov = 30.0, cutaway = 90.0;
  bool perspective = false, no_wall = false, no_labels = false;
  CLI::Option* from_option = nullptr;
  CLI::Option* to_option = nullptr;
  CLI::Option* montage_option = nullptr;
  bool force = false;
};

render::RenderRequest to_request(const RenderOptions& o) {
  using namespace render;
  RenderRequest r;
  r.run_dir = o.run_dir;
  if (!o.beside.empty()) r.beside_run_dir = o.beside;
  r.out = o.out;
  const auto preset = parse_view_preset(o.view);
  if (!preset)
    throw InputError("unknown --view \"" + o.view + "\" (expected side, end or oblique)");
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
  if (o.colour_by == "vz")
    throw InputError("--color-by vz: perigran colours by u = -v_z, the velocity along the wave, "
                     "with the sign J, the kymograph and view.py use: give --color-by u");
  if (!colour_by)
    throw InputError("unknown --color-by \"" + o.colour_by + "\" (expected speed, u or none)");
  r.colour_by = *colour_by;
  if (!o.range.empty() && r.colour_by == ColourBy::none)
    throw InputError("--range " + o.range + " colours nothing without --color-by speed or u");
  if (!o.range.empty()) {
    const auto v = parse_number_list(o.range, ',', "--range");
    if (v.size() != 2 || !(v[0] < v[1]))
      throw InputError("--range \"" + o.range + "\" must be LOW,HIGH with LOW < HIGH");
    r.colour_range = ValueRange{v[0], v[1]};
  }
  if (!o.movie.empty()) r.movie = o.movie, r.fps = o.fps;
  r.cutaway_degrees = o.cutaway;
  r.draw_wall = !o.no_wall;
  r.labels = !o.no_labels;
  return r;
}

// The --out contract (output_folder.h): a frame sequence goes into a folder, never a .png name; a
// montage into a folder or a .png file. Returns the folder's earlier render outputs (to clear
// once the new ones are written), or nullopt after printing why --out is refused.
std::optional<std::vector<std::string>> check_out(const RenderOptions& o) {
  namespace fs = std::filesystem;
  if (o.movie.empty() && o.fps_option->count()) {
    std::cerr << "perigran render: --fps " << o.fps << " sets a movie's frame rate: add --movie "
              << "OUT.mp4\n";
    return std::nullopt;
  }
  if (!o.movie.empty()) {
    if (!o.out.empty()) {
      std::cerr << "perigran render: --out " << o.out << " and --movie " << o.movie
                << ": a movie is one file; give one of them\n";
      return std::nullopt;
    }
    std::error_code ec;
    if (fs::is_directory(o.movie, ec)) {
      std::cerr << "perigran render: --movie " << o.movie << ": is a folder, expected a file\n";
      return std::nullopt;
    }
    return std::vector<std::string>{};
  }
  if (o.out.empty()) {
    std::cerr << "perigran render: --out FOLDER (PNGs), --out FILE.png --montage N, or --movie "
                 "FILE.mp4: say where the pictures go\n";
    return std::nullopt;
  }
  if (o.montage_option->count() && o.montage < 1) {
    std::cerr << "perigran render: --montage " << o.montage
              << ": expected the number of frames in the montage (>= 1)\n";
    return std::nullopt;
  }
  const fs::path out(o.out);
  const bool png_name = out.extension() == ".png" || out.extension() == ".PNG";
  if (png_name && o.montage == 0) {
    std::cerr << "perigran render: --out " << o.out
              << ": a single image's name, but without --montage N render writes one PNG per frame "
                 "into a folder; "
                 "give a folder, or --montage N for one picture\n";
    return std::nullopt;
  }
  if (png_name) { // one montage file: its folder must exist or be creatable; the file is replaced
    std::error_code ec;
    if (fs::exists(out, ec) && !fs::is_regular_file(out, ec)) {
      std::cerr << "perigran render: --out " << o.out << ": exists and is not a file\n";
      return std::nullopt;
    }
    const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(parent, ec)) {
      const OwnOutputs none{"render", {}};
      if (!prepare_output_folder(parent.string(), none, false).ok) return std::nullopt;
    }
    return std::vector<std::string>{};
  }
  const OwnOutputs own{"render", {"frame_*.png", "montage.png"}};
  const FolderCheck folder = prepare_output_folder(o.out, own, o.force);
  if (!folder.ok) return std::nullopt;
  return folder.own;
}

// Frames that sample the wave at one phase (frame_every · dt near a whole number of periods)
// make a frozen-looking montage or movie: say so, with the period from run.h5 when it is there.
void warn_if_aliased(const RenderOptions& options) {
  namespace fs = std::filesystem;
  const fs::path run_file = fs::path(options.run_dir) / "run.h5";
  std::error_code ec;
  if (!fs::exists(run_file, ec)) return;
  double period = 0;
  try {
    period = std::stod(read_run_file(run_file.string()).attribute("period"));
  } catch (const std::exception&) {
    return; // no readable period: nothing to compare with (the render itself reports bad files)
  }
  const auto frames = render::list_run_frames(options.run_dir);
  // The median time between the frames taken every `every`-th (0: too few frames).
  auto spacing = [&](std::size_t every) {
    std::vector<double> gaps;
    for (std::size_t i = every; i < frames.size(); i += every)
      gaps.push_back(frames[i].time - frames[i - every].time);
    if (gaps.empty()) return 0.0;
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    return gaps[gaps.size() / 2];
  };
  const std::size_t every = static_cast<std::size_t>(std::max(1, options.every));
  const double chosen = spacing(every);
  const std::string warning = frame_layout::aliasing_warning(chosen, period);
  if (warning.empty()) return;
  if (every > 1 && frame_layout::aliasing_warning(spacing(1), period).empty()) {
    // The saved frames follow the wave; --every picks one phase of them: name that.
    std::cerr << "perigran render: warning: --every " << every << " takes frames " << chosen
              << " time units apart, " << chosen / period << " wave periods (T = " << period
              << "): each shows the wave at almost the same phase, so montages and movies look "
                 "frozen; choose an --every that does not divide into whole periods\n";
    return;
  }
  std::cerr << "perigran render: warning: " << warning << "\n";
}

volatile std::sig_atomic_t g_render_signal = 0;
extern "C" void on_render_signal(int sig) {
  g_render_signal = sig;
}

int render_and_write(const RenderOptions& options) {
  try {
    render::RenderRequest request = to_request(options);
    // Ctrl-C ends the render after the frame being drawn: a movie is closed and plays.
    g_render_signal = 0;
    std::signal(SIGINT, on_render_signal);
    std::signal(SIGTERM, on_render_signal);
    request.interrupted = [] { return g_render_signal != 0; };
    const auto earlier = check_out(options);
    if (!earlier) return 2;
    warn_if_aliased(options);
    render::SphereRenderer renderer;
    const render::RenderSummary summary = render::run_render(request, renderer, std::cout);
    if (summary.interrupted) {
      std::cerr << "perigran render: interrupted by "
                << (g_render_signal == SIGINT ? "SIGINT" : "SIGTERM") << " after "
                << summary.frames_drawn << " frame(s)"
                << (!options.movie.empty() ? "; " + options.movie + " holds them and plays"
                    : options.montage > 0  ? "; no montage written"
                                           : "; the images written so far are kept")
                << "\n";
      return 128 + static_cast<int>(g_render_signal);
    }
    std::vector<std::string> written;
    for (const auto& image : summary.images)
      written.push_back(image.filename().string());
    if (!options.movie.empty()) return 0;
    return remove_stale(options.out, *earlier, written, "render") ? 0 : 1;
  } catch (const render::InputError& e) {
    std::cerr << "perigran render: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "perigran render: failed: " << e.what() << "\n";
    return 1;
  }
}

// A refused or failed render leaves no folder it created itself: an empty --out folder would
// read as a render that drew nothing.
int render_run(const RenderOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool existed = options.out.empty() || fs::exists(options.out, ec);
  const int status = render_and_write(options);
  if (status != 0 && !existed && fs::is_directory(options.out, ec) && fs::is_empty(options.out, ec))
    fs::remove(options.out, ec);
  return status;
}

} // namespace

void add_render_command(CLI::App& app, int& exit_status) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = app.add_subcommand(
      "render", "Render the frames saved by `perigran run` to PNG images (off-screen)");
  cmd->add_option("dir", o->run_dir,
                  "run folder (the --out of perigran run, holding particles.pvd)")
      ->required();
  cmd->add_option("--out", o->out,
                  "output folder for frame_NNNNNN.png; with --montage a folder or a .png file");
  cmd->add_option("--movie", o->movie,
                  "a video (.mp4: H.264, or MPEG-4 Part 2 without libx264) of the selected frames "
                  "instead of PNGs");
  o->fps_option =
      cmd->add_option("--fps", o->fps, "the movie's frames per second")->capture_default_str();
  cmd->add_option("--view", o->view,
                  "camera preset: side (axis vertical, wave upward), end, oblique")
      ->capture_default_str();
  cmd->add_option("--size", o->size, "image size WIDTHxHEIGHT in pixels")->capture_default_str();
  cmd->add_option("--every", o->every, "use every K-th saved frame")->capture_default_str();
  o->from_option = cmd->add_option("--from", o->from, "first time to render");
  o->to_option = cmd->add_option("--to", o->to, "last time to render");
  cmd->add_option("--color-by", o->colour_by,
                  "colour transported spheres by speed, u (= -v_z, the velocity along the wave) or "
                  "none (viridis, with a bar)")
      ->capture_default_str();
  cmd->add_option("--range", o->range,
                  "colour-map range LOW,HIGH (default: over the selected frames)");
  o->montage_option = cmd->add_option(
      "--montage", o->montage, "one image of N frames side by side in time order (like Fig. 1(b))");
  cmd->add_option("--beside", o->beside,
                  "a second run folder drawn to the right at the same times");
  cmd->add_flag("--perspective", o->perspective, "perspective instead of orthographic projection");
  cmd->add_option("--fov", o->fov, "vertical field of view in degrees (perspective)")
      ->capture_default_str();
  cmd->add_option("--zoom", o->zoom, "magnification about the target")->capture_default_str();
  cmd->add_option("--eye", o->eye, "explicit camera position x,y,z (overrides --view)");
  cmd->add_option("--target", o->target, "point looked at x,y,z (default: centre of the tube)");
  cmd->add_option("--up", o->up,
                  "camera up vector x,y,z (default -z: the paper's wave travels upward)");
  cmd->add_option("--cutaway", o->cutaway,
                  "half-angle in degrees of the wall wedge removed facing the viewer (0: none)")
      ->capture_default_str();
  cmd->add_flag("--force", o->force,
                "Write into an --out folder that holds other files (they are left alone)");
  cmd->add_flag("--no-wall", o->no_wall, "draw the transported spheres only");
  cmd->add_flag("--no-labels", o->no_labels, "leave out the time and J/J~ label");
  cmd->callback([o, &exit_status] { exit_status = render_run(*o); });
}

} // namespace perigran::cli
