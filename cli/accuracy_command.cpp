// perigran accuracy [--quick] [--out DIR] [--scene FILE]: what accuracy costs. For time steps
// dt/4 … 4dt (dt = 5.48e-2; --quick: dt/2, dt, 2dt with shorter runs), each integrator and each
// wall model, measures the restitution error, the elastic energy drift, the deviation of J_st/J̃
// from a small-step reference, wall penetrations and the wall-clock cost per unit of simulated
// time (definitions: accuracy/accuracy_study.h, docs/accuracy.md). Writes accuracy.csv,
// accuracy.md and accuracy.png into --out (default: the current folder).
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "accuracy/accuracy_report.h"
#include "accuracy/accuracy_study.h"
#include "cli/commands.h"
#include "sim/session/output_folder.h"

namespace perigran::cli {

namespace {

struct AccuracyArgs {
  bool quick = false;
  bool tiny = false; // hidden: runs short enough for the test suite
  bool force = false;
  std::string out = "accuracy-study"; // not accuracy/: that is a source folder at the root
  std::string scene_path;             // empty: the built-in paper scene
  std::vector<std::string> overrides;
};

int accuracy(const AccuracyArgs& args) {
  namespace fs = std::filesystem;
  using namespace perigran::accuracy;
  BaseScene base;
  if (!args.scene_path.empty()) {
    std::ifstream in(args.scene_path, std::ios::binary);
    if (!in) {
      std::cerr << "perigran: " << args.scene_path << ": cannot open the scene file\n";
      return 2;
    }
    std::stringstream text;
    text << in.rdbuf();
    base.toml = text.str();
    base.name = args.scene_path;
  }
  // The study sets these per case itself; a --set of one would be replaced without a word.
  for (const auto& o : args.overrides)
    for (const char* varied :
         {"run.dt=", "run.integrator=", "effects.wall=", "contact.law=", "contact.k="})
      if (o.rfind(varied, 0) == 0) {
        std::cerr << "perigran accuracy: --set " << o << ": the study varies "
                  << std::string(varied, std::strlen(varied) - 1)
                  << " itself (every integrator, wall model, contact law and dt/4 ... 4 dt); leave "
                     "it out\n";
        return 2;
      }
  base.overrides = args.overrides;
  if (!args.overrides.empty()) {
    base.name += " with";
    for (const auto& o : args.overrides)
      base.name += " --set " + o;
  }
  try {
    base.load({});
  } catch (const SceneError& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 2;
  }
  // Its three files are replaced; anything else in the folder needs --force (and is left alone).
  const OwnOutputs own{"accuracy", {"accuracy.md", "accuracy.csv", "accuracy.png"}};
  if (!prepare_output_folder(args.out, own, args.force).ok) return 2;
  const StudyPlan plan = args.tiny    ? StudyPlan::tiny()
                         : args.quick ? StudyPlan::quick()
                                      : StudyPlan::full();
  std::string command = "perigran accuracy";
  if (args.tiny)
    command += " --tiny";
  else if (args.quick)
    command += " --quick";
  if (!args.scene_path.empty()) command += " --scene " + args.scene_path;
  for (const auto& o : args.overrides)
    command += " --set " + o;
  std::printf("%s: %s plan, %zu steps x %zu integrators x %zu wall models, on %s\n",
              command.c_str(), plan.name.c_str(), plan.dt_factors.size(), plan.integrators.size(),
              plan.walls.size(), base.name.c_str());
  std::fflush(stdout);
  const StudyResult study = run_study(base, plan, [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  });
  const fs::path dir(args.out);
  try {
    write_csv(dir / "accuracy.csv", study);
    write_markdown(dir / "accuracy.md", study, command);
  } catch (const std::exception& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 1;
  }
  bool plotted = false;
  if (!study.rows.empty()) {
    try {
      write_plot(dir / "accuracy.png", study);
      plotted = true;
    } catch (
        const std::exception& e) { // the tables are written: a missing figure is said, not fatal
      std::cerr << "perigran: " << e.what() << "\n";
    }
  }
  std::printf("wrote %s, %s%s%s (%.0f s)\n", (dir / "accuracy.md").c_str(),
              (dir / "accuracy.csv").c_str(), plotted ? " and " : "",
              plotted ? (dir / "accuracy.png").c_str() : "", study.total_seconds);
  return study.rows.empty() ? 1 : 0;
}

} // namespace

void add_accuracy_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<AccuracyArgs>();
  auto* cmd = app.add_subcommand("accuracy", "Measure what accuracy costs: errors and wall-clock "
                                             "cost per integrator, wall model and time step");
  cmd->add_flag("--quick", args->quick, "dt/2, dt and 2dt with shorter runs (about a minute)");
  cmd->add_flag("--tiny", args->tiny, "Very short runs, for the test suite")->group("");
  cmd->add_option("--out", args->out,
                  "Folder for accuracy.md, accuracy.csv and accuracy.png (default: accuracy)");
  cmd->add_flag("--force", args->force,
                "Write into an --out folder that holds other files (they are left alone)");
  cmd->add_option("--scene", args->scene_path,
                  "Scene file to start from (default: the paper's scene)");
  cmd->add_option("--set", args->overrides,
                  "Override a key of that scene: section.key=value (repeatable)");
  cmd->callback([args, &exit_status] { exit_status = accuracy(*args); });
}

} // namespace perigran::cli
