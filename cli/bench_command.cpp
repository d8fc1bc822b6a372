// perigran bench [SCENE] [--steps N]: steps/s on one core, with outputs off and on
// (sim/session/bench.h says what is measured).
#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "cli/run_options.h"
#include "sim/session/bench.h"

namespace perigran::cli {

namespace {

// The paper's scene of the source tree this perigran was built from, so that bench runs from any
// folder (a relative default worked only at the repository's root).
const std::string kDefaultScene = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/paper.toml";

struct BenchArgs {
  std::string scene_path = kDefaultScene;
  std::vector<std::string> overrides;
  BenchOptions options;
};

} // namespace

void add_bench_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench", "Measure steps/s on one core, with outputs off and on");
  cmd->add_option("scene", args->scene_path, "Scene file (default " + kDefaultScene + ")");
  cmd->add_option("--set", args->overrides, "Override a scene key: section.key=value");
  cmd->add_option("--steps", args->options.steps, "Steps per measurement")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--frame-every", args->options.frame_every,
                  "Steps between frames in the outputs-on run")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--later-from", args->options.later_from,
                  "Step from which the second outputs-off figure is measured, where the paper's "
                  "scene has jammed (default 60000; 0: skip it)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--block", args->options.block,
                  "Steps per block when an outputs-on run and an outputs-off run alternate "
                  "(default 10000)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--outputs-off-only", args->options.outputs_off_only,
                "Measure the step loop alone (no outputs-on runs: for large scenes)");
  cmd->callback([args, &exit_status] {
    Scene scene;
    if (!load_scene_or_report(args->scene_path, args->overrides, scene)) {
      exit_status = 2;
      return;
    }
    exit_status = report_errors([&] { return run_bench(scene, args->options, stdout); });
  });
}

} // namespace perigran::cli
