// `perigran render` as a library call: read a run's saved frames one at a time, draw each
// with labels (and colour bar), write numbered PNGs or one montage; optionally draw a second
// run beside the first at the same times. Memory stays that of one frame (N tiles for a
// montage), whatever the length of the run.
#pragma once
#include "render/camera.h"
#include "render/colour.h"
#include "render/frame_selection.h"
#include "render/sphere_renderer.h"

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace perigran::render {

struct CameraRequest {
  ViewPreset preset = ViewPreset::side;
  Projection projection = Projection::orthographic;
  double zoom = 1.0;
  double fov_y_degrees = 30.0;
  std::optional<Vec3> eye, target, up; // an eye makes the camera explicit
};

struct RenderRequest {
  std::filesystem::path run_dir;
  std::optional<std::filesystem::path> beside_run_dir; // second run drawn to the right
  std::filesystem::path out; // folder for frames; folder or .png file for a montage
  CameraRequest camera;
  int width = 800, height = 800;
  FrameSelection selection;
  ColourBy colour_by = ColourBy::none;
  std::optional<ValueRange> colour_range; // default: the range over the selected frames
  double cutaway_degrees = 90.0;
  bool draw_wall = true;
  bool labels = true;
  // A video instead of PNGs (MovieWriter): every selected frame, at fps frames a second.
  std::optional<std::filesystem::path> movie;
  int fps = 12;
  // Asked between frames: true stops the render there (SIGINT, SIGTERM); a movie is then closed
  // with the frames drawn so far, so the file plays.
  std::function<bool()> interrupted;
};

struct RenderSummary {
  std::vector<std::filesystem::path> images;
  int frames_drawn = 0;
  bool interrupted = false; // stopped by request.interrupted before the last selected frame
  double seconds = 0.0;     // reading, drawing and writing, wall clock
};

// The camera a request implies for a scene box and image aspect ratio.
Camera make_camera(const CameraRequest& request, const SceneBounds& bounds, double aspect);

// The box holding a frame (wall and transported spheres), padded by the largest radius.
SceneBounds frame_bounds_of(const ParticleFrame& frame);

// Throws InputError on bad input (missing/corrupt files, impossible sizes or selections).
RenderSummary run_render(const RenderRequest& request, SphereRenderer& renderer, std::ostream& log);

// Draws one frame with its label and colour bar as the request asks (used by run_render).
Image draw_annotated_frame(SphereRenderer& renderer, const ParticleFrame& frame,
                           const Camera& camera, const RenderRequest& request,
                           const ValueRange& range, bool with_colour_bar = true);

} // namespace perigran::render
