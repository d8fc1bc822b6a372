// perigran ensemble SCENE.toml --runs M [--jobs J] --out DIR [--set section.key=value ...]
// M runs of the scene differing only in the seed (run k: the scene's run.seed + k), J at a time,
// each in DIR/run-KKK/ (run.h5, run.log); then DIR/ensemble.h5 (analysis/ensemble.h).
// Running it again in the same DIR finishes what is missing and redoes interrupted runs.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "analysis/ensemble.h"
#include "analysis/run_pool.h"
#include "analysis/study_folder.h"
#include "analysis/sweep_plan.h"
#include "analysis/sweep_store.h"
#include "cli/commands.h"

namespace perigran::cli {

namespace fs = std::filesystem;
using namespace perigran::analysis;

namespace {

struct EnsembleArgs {
  std::string scene_path, out_dir;
  int runs = 0, jobs = 1;
  bool force = false;
  std::string guard_stops = "fail";
  std::vector<std::string> overrides;
};

std::string run_directory(const std::string& out_dir, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%03d", k);
  return (fs::path(out_dir) / name).string();
}

int run_ensemble(const EnsembleArgs& args) {
  if (args.jobs < 1) {
    std::cerr << "perigran: --jobs " << args.jobs << ": expected an integer >= 1\n";
    return 2;
  }
  SweepPlan plan;
  try {
    if (args.guard_stops != "fail" && args.guard_stops != "exclude")
      throw SweepError("--guard-stops " + args.guard_stops + ": expected fail or exclude");
    plan = ensemble_plan(args.scene_path, args.runs, args.overrides, args.guard_stops == "exclude");
  } catch (const SweepError& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 2;
  }
  if (!adopt_study_folder(args.out_dir, plan, args.force, "ensemble", true)) return 2;
  if (!plan.frames_requested())
    std::cerr << "perigran: note: the runs of an ensemble write no VTK frames (they are for "
                 "statistics); --set output.frames_per_period=N (or frame_every) to have them\n";
  std::vector<RunJob> jobs;
  for (int k = 0; k < plan.runs; ++k) {
    RunJob job = plan.job(args.out_dir, static_cast<std::size_t>(k));
    job.directory = run_directory(args.out_dir, k);
    jobs.push_back(std::move(job));
  }
  if (!study_fits_on_disk(jobs, args.out_dir, args.force, "ensemble")) return 2;
  try {
    int done = 0;
    for (const auto& j : jobs)
      done += run_finished(j.directory);
    if (done)
      std::cerr << "perigran: " << done << " of " << plan.runs << " runs already finished in "
                << args.out_dir << "\n";
    StudyProgress progress(jobs.size(), static_cast<std::size_t>(done));
    const int failures =
        run_jobs(own_executable(), jobs, args.jobs, [&](std::size_t index, int status) {
          std::cerr << "perigran: " << progress.one_ended() << " "
                    << fs::path(jobs[index].directory).filename().string() << " (seed "
                    << plan.base_seed + index << ") " << describe_exit(jobs[index], status) << "\n";
        });
    if (interrupted()) {
      std::cerr << "perigran: interrupted; run the same command again to finish the ensemble\n";
      return 130;
    }
    if (failures) {
      std::cerr << "perigran: " << failures << " of " << plan.runs
                << " runs failed; ensemble.h5 not written\n";
      return 1;
    }
    std::vector<std::string> dirs;
    for (const auto& j : jobs)
      dirs.push_back(j.directory);
    const EnsembleSummary s = summarize_run_folders(dirs);
    for (const auto& note : s.notes)
      std::cerr << "perigran: note: " << note << "\n";
    const std::string path = (fs::path(args.out_dir) / "ensemble.h5").string();
    write_ensemble_file(path, s);
    std::fprintf(stderr,
                 "perigran: %s\n  w = %g, strain rate = %g, density = %g, initial = %s\n"
                 "  transitions %d/%zu, <tau> = %.4g, chi_tau = %.4g, J_st/J~ = %.4f +- %.4g, "
                 "chi_J max = %.4g at t = %.4g%s\n",
                 path.c_str(), s.parameters.w, s.parameters.strain_rate, s.parameters.density,
                 s.parameters.initial.c_str(), s.tau.transitions, s.runs.size(), s.tau.tau_mean,
                 s.tau.chi_tau, s.J_st_mean, s.J_st_sem, s.chi_J_max, s.t_chi_J_max,
                 s.runs.size() < 2 ? " (one run: no spread, chi_J and the error need two or more)"
                                   : "");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 1;
  }
}

} // namespace

void add_ensemble_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<EnsembleArgs>();
  auto* cmd = app.add_subcommand(
      "ensemble", "Run M seeds of one scene; write their runs and ensemble.h5 into --out");
  cmd->add_option("scene", args->scene_path, "Scene file (TOML)")->required();
  cmd->add_option("--runs", args->runs, "Number of runs (seeds run.seed, run.seed + 1, ...)")
      ->required();
  cmd->add_option("--jobs", args->jobs, "Runs at a time (default 1)");
  cmd->add_option("--out", args->out_dir, "Output directory (the same ensemble there resumes)")
      ->required();
  cmd->add_option("--guard-stops", args->guard_stops,
                  "A run stopped by a guard fails the ensemble (fail), or is left out of its "
                  "statistics and counted (exclude)")
      ->capture_default_str();
  cmd->add_flag("--force", args->force,
                "Replace another study in --out, or write beside foreign files");
  cmd->add_option("--set", args->overrides, "Override a scene key: section.key=value (repeatable)");
  cmd->callback([args, &exit_status] { exit_status = run_ensemble(*args); });
}

} // namespace perigran::cli
