#include "render/paraview_view.h"

#include "render/colour.h"
#include "render/input_error.h"
#include "render/paraview_view_script.h" // generated from paraview_view.py: kParaviewViewScript
#include "sim/io/frame_layout.h"

#include <charconv>
#include <fstream>
#include <iterator>

namespace perigran::render {

namespace fs = std::filesystem;

namespace {
void replace_all(std::string& text, const std::string& key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at))
    text.replace(at, key.size(), value), at += value.size();
}

// "0.62, 0.88, 0.55": each float in its shortest form.
std::string python_rgb(Rgb c) {
  std::string out;
  for (float v : {c.r, c.g, c.b}) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, v).ptr;
    out += (out.empty() ? "" : ", ") + std::string(text, end);
  }
  return out;
}
} // namespace

std::string paraview_view_script(const ParaviewViewSettings& settings) {
  std::string script = kParaviewViewScript;
  replace_all(script, "@L@", settings.tube_length);
  replace_all(script, "@C@", settings.wave_speed);
  replace_all(script, "@WALL@", settings.wall);
  replace_all(script, "@WALL_RGB@", python_rgb(kWallGreen));
  return script;
}

void check_frames_to_view(const fs::path& run_dir) {
  const fs::path pvd = run_dir / frame_layout::collection_name(frame_layout::kParticles);
  if (!fs::exists(pvd))
    throw InputError(run_dir.string() + ": no " + pvd.filename().string() +
                     " (the run wrote no frames: set output.frames_per_period or "
                     "output.frame_every)");
  std::ifstream in(pvd);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.find("<DataSet") == std::string::npos)
    throw InputError(pvd.string() + ": lists no frames (the run ended before its first frame: see "
                                    "output.frames_from)");
}

} // namespace perigran::render
