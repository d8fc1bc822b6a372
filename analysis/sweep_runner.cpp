#include "analysis/sweep_runner.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#ifdef PERIGRAN_HAVE_MPI
#include <mpi.h>
#endif

#include "analysis/run_pool.h"
#include "analysis/study_folder.h"
#include "analysis/sweep_plan.h"
#include "analysis/sweep_store.h"

namespace perigran::analysis {

namespace fs = std::filesystem;

namespace {

struct Prepared {
  SweepPlan plan;
  int shard = 0, shards = 1;
  std::vector<std::size_t> units; // this shard's, in order
};

// Loads the plan and selects this shard's units; returns 2 on bad input (message printed).
int prepare(const SweepOptions& args, Prepared& p, bool adopt) {
  try {
    std::tie(p.shard, p.shards) = parse_shard(args.shard);
    if (args.jobs < 1)
      throw SweepError("--jobs " + std::to_string(args.jobs) + ": expected an integer >= 1");
    p.plan = load_sweep_file(args.sweep_path, args.overrides);
  } catch (const SweepError& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 2;
  }
  if (adopt && !adopt_study_folder(args.out_dir, p.plan, args.force, "sweep", p.shards == 1))
    return 2;
  if (adopt && !p.plan.frames_requested())
    std::cerr << "perigran: note: the runs of a sweep write no VTK frames (they are for "
                 "statistics); --set output.frames_per_period=N (or frame_every) to have them\n";
  for (std::size_t u = 0; u < p.plan.units(); ++u)
    if (u % static_cast<std::size_t>(p.shards) == static_cast<std::size_t>(p.shard))
      p.units.push_back(u);
  return 0;
}

// The end of a shard: its manifest, and for the whole sweep, sweep.h5.
int finish(const SweepOptions& args, const Prepared& p) {
  write_shard_manifest(args.out_dir, p.plan, p.shard, p.shards);
  if (p.shards > 1) {
    std::cerr << "perigran: shard " << p.shard << "/" << p.shards << " finished (" << p.units.size()
              << " runs); when every shard has, run: perigran collect " << args.out_dir << "\n";
    return 0;
  }
  try {
    const std::string written = collect_sweep(args.out_dir); // its notes print before the path
    std::cerr << "perigran: " << written << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 1;
  }
}

std::string describe(const SweepPlan& plan, std::size_t unit) {
  char point[16];
  std::snprintf(point, sizeof point, "p%04zu", plan.point_of(unit)); // its folder, points/pNNNN
  std::string text = point;
  const auto& values = plan.points[plan.point_of(unit)];
  for (std::size_t j = 0; j < values.size(); ++j)
    text += (j ? ", " : " (") + plan.grid_keys[j] + " = " + values[j];
  if (!values.empty()) text += ")";
  char run[16];
  std::snprintf(run, sizeof run, "run-%03d", plan.run_of(unit));
  return text + ", " + run;
}

int run_local(const SweepOptions& args) {
  Prepared p;
  if (const int status = prepare(args, p, true)) return status;
  std::vector<RunJob> jobs;
  for (std::size_t u : p.units)
    jobs.push_back(p.plan.job(args.out_dir, u));
  if (!study_fits_on_disk(jobs, args.out_dir, args.force, "sweep")) return 2;
  std::size_t finished_before = 0;
  for (const auto& j : jobs)
    finished_before += run_finished(j.directory);
  std::cerr << "perigran: sweep of " << p.plan.points.size() << " points x " << p.plan.runs
            << " runs; shard " << p.shard << "/" << p.shards << " has " << jobs.size() << " runs, "
            << finished_before << " already finished\n";
  try {
    StudyProgress progress(jobs.size(), finished_before);
    const int failures =
        run_jobs(own_executable(), jobs, args.jobs, [&](std::size_t index, int status) {
          std::cerr << "perigran: " << progress.one_ended() << " "
                    << describe(p.plan, p.units[index]) << " " << describe_exit(jobs[index], status)
                    << "\n";
        });
    if (interrupted()) {
      std::cerr << "perigran: interrupted; run the same command again to resume\n";
      return 130;
    }
    if (failures) {
      std::cerr << "perigran: " << failures
                << " runs failed; run the same command again to retry them\n";
      return 1;
    }
    return finish(args, p);
  } catch (const std::exception& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 1;
  }
}

#ifdef PERIGRAN_HAVE_MPI
bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

constexpr int kTagRequest = 1, kTagWork = 2;

int run_mpi(const SweepOptions& args, int rank, int size) {
  // Every rank reads the plan (it is deterministic); only rank 0 writes into DIR.
  Prepared p;
  int status = prepare(args, p, rank == 0);
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (status) return status;
  if (rank == 0) {
    std::size_t next = 0, failures = 0;
    int active = size - 1;
    std::cerr << "perigran: MPI sweep of " << p.plan.points.size() << " points x " << p.plan.runs
              << " runs on " << size - 1 << " worker ranks; shard " << p.shard << "/" << p.shards
              << " has " << p.units.size() << " runs\n";
    std::size_t finished_before = 0;
    for (std::size_t u : p.units)
      finished_before += run_finished(p.plan.job(args.out_dir, u).directory);
    StudyProgress progress(p.units.size(), finished_before);
    while (active > 0) {
      // A worker asks for work and reports the result of its last unit: {unit, status} or {-1, 0}.
      long long report[2];
      MPI_Status from;
      MPI_Request request;
      MPI_Irecv(report, 2, MPI_LONG_LONG, MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &request);
      int arrived = 0;
      while (!arrived) { // poll with a pause: a blocking receive would spin a core the runs need
        MPI_Test(&request, &arrived, &from);
        if (!arrived) usleep(20000);
      }
      if (report[0] >= 0) {
        const RunJob job = p.plan.job(args.out_dir, static_cast<std::size_t>(report[0]));
        const int status = static_cast<int>(report[1]);
        std::cerr << "perigran: " << progress.one_ended() << " "
                  << describe(p.plan, static_cast<std::size_t>(report[0])) << " "
                  << describe_exit(job, status) << " (rank " << from.MPI_SOURCE << ")\n";
        if (!exit_counts_as_done(job, status)) ++failures;
      }
      while (next < p.units.size() &&
             run_finished(p.plan.job(args.out_dir, p.units[next]).directory))
        ++next;
      long long unit = -1;
      if (next < p.units.size())
        unit = static_cast<long long>(p.units[next++]);
      else
        --active;
      MPI_Send(&unit, 1, MPI_LONG_LONG, from.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
    }
    if (failures) {
      std::cerr << "perigran: " << failures
                << " runs failed; run the same command again to retry them\n";
      return 1;
    }
    return finish(args, p);
  }
  const std::string executable = own_executable();
  long long report[2] = {-1, 0};
  while (true) {
    MPI_Send(report, 2, MPI_LONG_LONG, 0, kTagRequest, MPI_COMM_WORLD);
    long long unit = -1;
    MPI_Recv(&unit, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (unit < 0) return 0;
    report[0] = unit;
    report[1] = run_job(executable, p.plan.job(args.out_dir, static_cast<std::size_t>(unit)));
  }
}
#endif

} // namespace

int run_sweep(const SweepOptions& args) {
#ifdef PERIGRAN_HAVE_MPI
  if (launched_by_mpirun()) {
    MPI_Init(nullptr, nullptr);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int status = 0;
    if (size < 2) {
      status = rank == 0 ? run_local(args) : 0;
    } else {
      status = run_mpi(args, rank, size);
    }
    // The sweep's status is rank 0's; every rank returns it, so mpirun reports it.
    MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Finalize();
    return status;
  }
#endif
  return run_local(args);
}

} // namespace perigran::analysis
