#include "render/render_job.h"

#include "render/annotations.h"
#include "render/frame_reader.h"
#include "render/input_error.h"
#include "render/montage.h"
#include "render/movie_writer.h"
#include "render/png_io.h"
#include "render/sphere_instances.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <ostream>

namespace fs = std::filesystem;

namespace perigran::render {

namespace {

bool same_time(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

std::string numbered(const char* stem, std::size_t index) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%06zu.png", stem, index);
  return name;
}

void make_folder(const fs::path& folder) {
  std::error_code error;
  fs::create_directories(folder, error);
  if (error || !fs::is_directory(folder))
    throw InputError("cannot create output folder " + folder.string());
}

// Pairs frames of the second run with those of the first at the same times.
std::vector<std::optional<FrameFiles>> match_beside(const std::vector<FrameFiles>& first,
                                                    const std::vector<FrameFiles>& second) {
  std::vector<std::optional<FrameFiles>> matched(first.size());
  for (std::size_t i = 0; i < first.size(); ++i)
    for (const FrameFiles& f : second)
      if (same_time(f.time, first[i].time)) {
        matched[i] = f;
        break;
      }
  return matched;
}

void widen(ValueRange& range, const SphereSet& spheres, ColourBy colour_by) {
  for (const Vec3& v : spheres.velocities) {
    const double value = colour_value(colour_by, v);
    range.low = std::min(range.low, value);
    range.high = std::max(range.high, value);
  }
}

const char* colour_title(ColourBy c) {
  return c == ColourBy::speed ? "speed" : c == ColourBy::u ? "u = -vz" : "";
}

// A render never stops halfway: every file the chosen frames need is checked before the first
// is drawn, and all the missing ones are named at once.
void check_frames_present(const std::vector<FrameFiles>& all,
                          const std::vector<std::optional<FrameFiles>>& beside,
                          const std::vector<std::size_t>& chosen) {
  std::vector<std::string> missing;
  auto need = [&](const fs::path& file) {
    std::error_code error;
    if (!fs::is_regular_file(file, error)) missing.push_back(file.string());
  };
  for (std::size_t i : chosen) {
    for (const FrameFiles* f : {&all[i], beside.empty() || !beside[i] ? nullptr : &*beside[i]}) {
      if (!f) continue;
      need(f->particles);
      if (f->wall) need(*f->wall);
    }
  }
  if (missing.empty()) return;
  std::string list;
  const std::size_t shown = std::min<std::size_t>(missing.size(), 10);
  for (std::size_t k = 0; k < shown; ++k)
    list += "\n  " + missing[k];
  if (missing.size() > shown)
    list += "\n  ... and " + std::to_string(missing.size() - shown) + " more";
  throw InputError(std::to_string(missing.size()) +
                   " frame file(s) that the run's .pvd lists are missing, so nothing is drawn "
                   "(select the frames that are there with --from/--to):" +
                   list);
}

} // namespace

SceneBounds frame_bounds_of(const ParticleFrame& frame) {
  const double inf = std::numeric_limits<double>::infinity();
  SceneBounds b{{inf, inf, inf}, {-inf, -inf, -inf}};
  double r_max = 0.0;
  for (const SphereSet* set : {&frame.wall, &frame.transported})
    for (std::size_t i = 0; i < set->size(); ++i) {
      const Vec3 c = set->centres[i];
      b.lower = {std::min(b.lower.x, c.x), std::min(b.lower.y, c.y), std::min(b.lower.z, c.z)};
      b.upper = {std::max(b.upper.x, c.x), std::max(b.upper.y, c.y), std::max(b.upper.z, c.z)};
      r_max = std::max(r_max, set->radii[i]);
    }
  if (!(b.lower.x <= b.upper.x))
    return tube_bounds(2.0, 50.0, 0.5); // empty scene: the paper's tube
  // Symmetric about the axis, so the side view centres the tube even if the frame does not fill it.
  const double radial = std::max(
      {std::abs(b.lower.x), std::abs(b.upper.x), std::abs(b.lower.y), std::abs(b.upper.y)});
  return {{-radial - r_max, -radial - r_max, b.lower.z - r_max},
          {radial + r_max, radial + r_max, b.upper.z + r_max}};
}

Camera make_camera(const CameraRequest& request, const SceneBounds& bounds, double aspect) {
  if (!(request.zoom > 0.0)) throw InputError("--zoom must be positive");
  if (!(request.fov_y_degrees > 0.0 && request.fov_y_degrees < 180.0))
    throw InputError("--fov must be in (0, 180) degrees");
  try {
    if (request.eye)
      return explicit_camera(*request.eye, request.target.value_or(bounds.centre()),
                             request.up.value_or(Vec3{0, 0, -1}), request.projection, bounds,
                             aspect, request.zoom, request.fov_y_degrees);
    Camera camera = preset_camera(request.preset, bounds, aspect, request.projection, request.zoom,
                                  request.target);
    if (request.up) {
      camera.up = *request.up;
      (void)camera_basis(camera);
    }
    if (request.projection == Projection::perspective &&
        request.fov_y_degrees != camera.fov_y_degrees) {
      camera.fov_y_degrees = request.fov_y_degrees;
      frame_bounds(camera, bounds, aspect, request.zoom);
    }
    return camera;
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("impossible camera: ") + e.what());
  }
}

Image draw_annotated_frame(SphereRenderer& renderer, const ParticleFrame& frame,
                           const Camera& camera, const RenderRequest& request,
                           const ValueRange& range, bool with_colour_bar) {
  SceneStyle style;
  style.colour_by = request.colour_by;
  style.colour_range = range;
  style.cutaway.half_angle_degrees = request.cutaway_degrees;
  style.draw_wall = request.draw_wall;
  Image image = renderer.render(frame, camera, request.width, request.height, style);
  if (request.labels)
    draw_corner_label(image, frame_label(frame.time, frame.has_j_over_jtilde, frame.j_over_jtilde));
  if (with_colour_bar && request.colour_by != ColourBy::none)
    draw_colour_bar(image, range, colour_title(request.colour_by));
  return image;
}

Image padded_to_even(const Image& image) {
  if (image.width % 2 == 0 && image.height % 2 == 0) return image;
  Image out(image.width + image.width % 2, image.height + image.height % 2);
  for (int y = 0; y < image.height; ++y)
    std::copy_n(image.pixels.begin() + std::size_t(y) * image.width * 3, image.width * 3,
                out.pixels.begin() + std::size_t(y) * out.width * 3);
  return out;
}

RenderSummary run_render(const RenderRequest& request, SphereRenderer& renderer,
                         std::ostream& log) {
  const auto started = std::chrono::steady_clock::now();
  const int limit = renderer.max_image_size();
  if (request.width < 1 || request.height < 1 || request.width > limit || request.height > limit)
    throw InputError("--size " + std::to_string(request.width) + "x" +
                     std::to_string(request.height) +
                     " is outside what the renderer can draw (1 to " + std::to_string(limit) +
                     " pixels per side)");
  if (request.cutaway_degrees < 0.0 || request.cutaway_degrees > 180.0)
    throw InputError("--cutaway must be between 0 and 180 degrees");

  if (request.movie) check_movie_name(*request.movie);

  const std::vector<FrameFiles> all = list_run_frames(request.run_dir);
  if (all.empty())
    throw InputError(request.run_dir.string() +
                     "/particles.pvd lists no frames: the run ended before its first frame (see "
                     "output.frames_from and output.frames_per_period in docs/scene-keys.md)");
  std::vector<std::optional<FrameFiles>> beside_all;
  if (request.beside_run_dir) {
    beside_all = match_beside(all, list_run_frames(*request.beside_run_dir));
    if (std::none_of(beside_all.begin(), beside_all.end(),
                     [](const auto& f) { return f.has_value(); }))
      throw InputError("the runs " + request.run_dir.string() + " and " +
                       request.beside_run_dir->string() + " saved no frame at a common time");
    const auto unmatched =
        std::count_if(beside_all.begin(), beside_all.end(), [](const auto& f) { return !f; });
    if (unmatched > 0)
      std::cerr
          << "perigran render: note: " << unmatched << " of " << all.size() << " frames of "
          << request.run_dir.string() << " have no frame of " << request.beside_run_dir->string()
          << " at the same time and are left out (save both runs' frames at the same steps)\n";
  }
  std::vector<double> times;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (!request.beside_run_dir || beside_all[i]) times.push_back(all[i].time);
  std::vector<std::size_t> usable; // indices into `all` of the frames `times` lists
  for (std::size_t i = 0; i < all.size(); ++i)
    if (!request.beside_run_dir || beside_all[i]) usable.push_back(i);
  std::vector<std::size_t> chosen;
  for (std::size_t k : select_frames(times, request.selection))
    chosen.push_back(usable[k]);

  check_frames_present(all, beside_all, chosen);

  // One camera and one colour range for the whole sequence, so frames are comparable.
  const ParticleFrame first = read_frame(all[chosen.front()]);
  if (first.wall_is_surface)
    std::cerr << "perigran render: note: wall.pvd holds the smooth wall's surface (effects.wall = "
                 "\"smooth\"), "
                 "and the renderer draws spheres only: the wall is left out (ParaView shows the "
                 "surface)\n";
  const SceneBounds bounds = frame_bounds_of(first);
  const double aspect = double(request.width) / double(request.height);
  const Camera camera = make_camera(request.camera, bounds, aspect);
  ValueRange range{0.0, 1.0};
  if (request.colour_by != ColourBy::none) {
    if (request.colour_range) {
      range = *request.colour_range;
    } else {
      // Only the small particle files are read for this pass; the wall files are not needed.
      range = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
      for (std::size_t i : chosen) {
        widen(range, read_sphere_file(all[i].particles), request.colour_by);
        if (request.beside_run_dir)
          widen(range, read_sphere_file(beside_all[i]->particles), request.colour_by);
      }
      if (!(range.low <= range.high)) range = {0.0, 1.0};
    }
  }

  const bool montage = request.selection.montage > 0;
  if (montage && request.movie) throw InputError("--movie and --montage: choose one");
  std::unique_ptr<MovieWriter> movie;
  fs::path montage_file;
  if (request.movie) {
    if (request.movie->has_parent_path()) make_folder(request.movie->parent_path());
  } else if (montage && request.out.extension() == ".png") {
    montage_file = request.out;
    if (montage_file.has_parent_path()) make_folder(montage_file.parent_path());
  } else {
    make_folder(request.out);
    montage_file = request.out / "montage.png";
  }

  const std::string name_a = request.run_dir.filename().empty()
                                 ? request.run_dir.parent_path().filename().string()
                                 : request.run_dir.filename().string();
  const std::string name_b =
      request.beside_run_dir ? request.beside_run_dir->filename().string() : "";

  RenderSummary summary;
  std::vector<Image> tiles;
  std::vector<std::string> tile_captions;
  for (std::size_t n = 0; n < chosen.size(); ++n) {
    if (request.interrupted && request.interrupted()) {
      summary.interrupted = true;
      break;
    }
    const std::size_t i = chosen[n];
    const ParticleFrame frame = n == 0 ? first : read_frame(all[i]);
    // Montages and side-by-side pairs get one colour bar for the whole picture instead.
    const bool bar_per_frame = !montage && !request.beside_run_dir;
    Image image = draw_annotated_frame(renderer, frame, camera, request, range, bar_per_frame);
    ++summary.frames_drawn;
    if (request.beside_run_dir) {
      const Image other =
          draw_annotated_frame(renderer, read_frame(*beside_all[i]), camera, request, range, false);
      ++summary.frames_drawn;
      image = compose_row({image, other}, 4, {235, 235, 235}, {name_a, name_b});
      if (!montage && request.colour_by != ColourBy::none)
        image = with_colour_bar_strip(image, range, colour_title(request.colour_by));
    }
    if (montage) {
      tiles.push_back(std::move(image));
      continue;
    }
    if (request.movie) {
      // YUV 4:2:0 needs even sides: a white column or row is added where one is odd.
      image = padded_to_even(image);
      if (!movie)
        movie =
            std::make_unique<MovieWriter>(*request.movie, image.width, image.height, request.fps);
      movie->write(image);
      continue;
    }
    const fs::path file = request.out / numbered("frame", n);
    write_png(file, image);
    summary.images.push_back(file);
  }
  if (movie) {
    movie->close();
    summary.images.push_back(*request.movie);
  }
  if (montage && !summary.interrupted) {
    Image picture = compose_row(tiles, 6, {255, 255, 255});
    if (request.colour_by != ColourBy::none)
      picture = with_colour_bar_strip(picture, range, colour_title(request.colour_by));
    write_png(montage_file, picture);
    summary.images.push_back(montage_file);
  }
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  // With --beside each picture holds two frames (one of each run): both counts are said.
  const std::string what = request.beside_run_dir
                               ? std::to_string(summary.frames_drawn / 2) +
                                     " picture(s) of two runs (" +
                                     std::to_string(summary.frames_drawn) + " frames)"
                               : std::to_string(summary.frames_drawn) + " frame(s)";
  log << "rendered " << what << " at " << request.width << "x" << request.height << " in "
      << format_number(summary.seconds, 3) << " s ("
      << format_number(summary.frames_drawn / summary.seconds, 3) << " frames/s, "
      << renderer.gl_renderer() << ") into "
      << (movie ? request.movie->string() + " (" + movie->codec() + ", " +
                      std::to_string(request.fps) + " frames/s)"
          : montage ? montage_file.string()
                    : request.out.string())
      << "\n";
  return summary;
}

} // namespace perigran::render
