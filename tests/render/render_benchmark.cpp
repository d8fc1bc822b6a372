// Frames per second for the paper's scene (9984 wall + 200 transported spheres) at 800×800,
// each frame read from .vtp files, drawn with the cutaway, labelled, and written as PNG.
//   LP_NUM_THREADS=1 build-render/tests/render/render_benchmark
#include "fixture_run.h"
#include "render/png_io.h"
#include "render/render_job.h"

#include <benchmark/benchmark.h>

#include <cstdlib>

using namespace perigran::render;
namespace fs = std::filesystem;

namespace {

void frame_read_draw_write(benchmark::State& state, ViewPreset preset, Projection projection) {
  if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "1", 1); // before the context exists
  const fs::path dir = fs::temp_directory_path() / "perigran_render_benchmark";
  fs::remove_all(dir);
  std::vector<ParticleFrame> frames;
  for (int i = 0; i < 4; ++i) {
    ParticleFrame f = fixtures::make_paper_like_frame(11 + i);
    f.step = 100 * i;
    f.time = 5.48 * i;
    frames.push_back(f);
  }
  fixtures::write_fixture_run(dir, frames);
  const std::vector<FrameFiles> files = list_run_frames(dir);
  SphereRenderer renderer;
  RenderRequest request;
  request.camera.preset = preset;
  request.camera.projection = projection;
  request.width = request.height = 800;
  const Camera camera = make_camera(request.camera, frame_bounds_of(read_frame(files[0])), 1.0);
  std::size_t n = 0;
  for (auto _ : state) {
    const ParticleFrame frame = read_frame(files[n % files.size()]);
    const Image image = draw_annotated_frame(renderer, frame, camera, request, {});
    write_png(dir / "frame.png", image);
    ++n;
  }
  state.counters["frames_per_second"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
  state.SetLabel(renderer.gl_renderer());
  fs::remove_all(dir);
}

void BM_SideOrthographic(benchmark::State& s) {
  frame_read_draw_write(s, ViewPreset::side, Projection::orthographic);
}
void BM_ObliquePerspective(benchmark::State& s) {
  frame_read_draw_write(s, ViewPreset::oblique, Projection::perspective);
}

void BM_SidePerspective(benchmark::State& s) {
  frame_read_draw_write(s, ViewPreset::side, Projection::perspective);
}
void BM_EndOrthographic(benchmark::State& s) {
  frame_read_draw_write(s, ViewPreset::end_on, Projection::orthographic);
}
void BM_EndPerspective(benchmark::State& s) {
  frame_read_draw_write(s, ViewPreset::end_on, Projection::perspective);
}
void BM_ObliqueOrthographic(benchmark::State& s) {
  frame_read_draw_write(s, ViewPreset::oblique, Projection::orthographic);
}

} // namespace

// Every view, both projections.
BENCHMARK(BM_SideOrthographic)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_SidePerspective)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_EndOrthographic)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_EndPerspective)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_ObliqueOrthographic)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_ObliquePerspective)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK_MAIN();
