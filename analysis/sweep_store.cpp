#include "analysis/sweep_store.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "analysis/h5_tables.h"

namespace perigran::analysis {

namespace {
constexpr const char* kFormat = "format";         // the root's attribute: "perigran-sweep 1"
constexpr const char* kParameters = "parameters"; // one column per grid key
} // namespace

namespace fs = std::filesystem;

namespace {
struct Manifest {
  std::string path, fingerprint;
  int shard = -1, shards = -1;
};

Manifest read_manifest(const fs::path& path) {
  Manifest m;
  m.path = path.string();
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  if (line != "perigran-sweep-shard 1")
    throw SweepError(m.path + ": not a perigran shard manifest");
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    const std::string tag = line.substr(0, space),
                      value = space == std::string::npos ? "" : line.substr(space + 1);
    if (tag == "fingerprint")
      m.fingerprint = value;
    else if (tag == "shard")
      m.shard = static_cast<int>(parse_integer(value, m.path + ": shard", 0, 1000000));
    else if (tag == "shards")
      m.shards = static_cast<int>(parse_integer(value, m.path + ": shards", 1, 1000000));
  }
  return m;
}

std::string point_name(std::size_t p) {
  return fs::path(SweepPlan::point_directory("", p)).filename().string();
}
} // namespace

std::string shard_manifest_path(const std::string& out_dir, int shard, int shards) {
  return (fs::path(out_dir) / "shards" /
          ("shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".txt"))
      .string();
}

void write_shard_manifest(const std::string& out_dir, const SweepPlan& plan, int shard,
                          int shards) {
  fs::create_directories(fs::path(out_dir) / "shards");
  const std::string path = shard_manifest_path(out_dir, shard, shards);
  std::ofstream(path + ".tmp") << "perigran-sweep-shard 1\nfingerprint " << plan.fingerprint
                               << "\nshard " << shard << "\nshards " << shards << "\n";
  fs::rename(path + ".tmp", path);
}

void adopt_plan(const std::string& out_dir, const SweepPlan& plan) {
  fs::create_directories(out_dir);
  const std::string path = (fs::path(out_dir) / "plan.txt").string();
  if (fs::exists(path)) {
    const SweepPlan existing = read_plan_file(path);
    if (existing.fingerprint != plan.fingerprint && plan.points.size() == 1) {
      // An ensemble asked for another number of seeds: the same plan otherwise?
      SweepPlan same_runs = plan;
      same_runs.runs = existing.runs;
      if (plan_fingerprint(same_runs) == existing.fingerprint) {
        if (plan.runs < existing.runs)
          throw SweepError("--out " + out_dir + ": holds an ensemble of " +
                           std::to_string(existing.runs) + " runs; --runs " +
                           std::to_string(plan.runs) + " would leave some out (pass --runs " +
                           std::to_string(existing.runs) + " or more to keep or extend it)");
        std::cerr << "perigran: extending the ensemble in " << out_dir << " from " << existing.runs
                  << " to " << plan.runs << " runs; the first " << existing.runs << " are kept\n";
        write_plan_file(path, plan);
        return;
      }
    }
    // Plans written before the fingerprint ignored the order of --set carry the fingerprint of
    // their settings as given.
    if (existing.fingerprint != plan.fingerprint &&
        existing.fingerprint != plan_fingerprint_as_given(plan)) {
      const std::string kind = plan.grid_keys.empty() ? "ensemble" : "sweep";
      const std::string held = existing.grid_keys.empty() ? "ensemble" : "sweep";
      throw SweepError("--out " + out_dir + ": holds " +
                       (held == kind ? "a different " + kind
                                     : (held == "ensemble" ? "an ensemble" : "a sweep")) +
                       " (plan.txt fingerprint " + existing.fingerprint + ", this " + kind + " " +
                       plan.fingerprint +
                       "; the scene file, the grid, runs or --set values differ): use another "
                       "--out");
    }
    return;
  }
  write_plan_file(path, plan);
}

std::string collect_sweep(const std::string& out_dir) {
  const std::string plan_path = (fs::path(out_dir) / "plan.txt").string();
  if (!fs::exists(plan_path)) throw SweepError(out_dir + ": not a sweep directory (no plan.txt)");
  const SweepPlan plan = read_plan_file(plan_path);

  const fs::path shard_dir = fs::path(out_dir) / "shards";
  std::vector<Manifest> manifests;
  if (fs::is_directory(shard_dir))
    for (const auto& entry : fs::directory_iterator(shard_dir))
      if (entry.path().extension() == ".txt") manifests.push_back(read_manifest(entry.path()));
  std::sort(manifests.begin(), manifests.end(),
            [](const Manifest& a, const Manifest& b) { return a.path < b.path; });
  if (manifests.empty())
    throw SweepError(
        out_dir +
        ": no finished shard (shards/ holds no shard-I-of-N.txt; run `perigran sweep` first)");
  for (const auto& m : manifests)
    if (m.fingerprint != plan.fingerprint)
      throw SweepError(m.path + ": fingerprint " + m.fingerprint + ", but plan.txt has " +
                       plan.fingerprint +
                       ": this shard ran a different sweep (scene, grid, runs or --set differ)");
  // A whole-sweep manifest (0 of 1) covers every run by itself: a sweep run whole into the folder
  // of a sharded one (or the other way round) is complete without the shards' manifests.
  for (const auto& m : manifests)
    if (m.shards == 1) {
      const Manifest whole = m;
      manifests = {whole};
      break;
    }
  // Otherwise every manifest must agree on n.
  for (const auto& m : manifests)
    if (m.shards != manifests.front().shards)
      throw SweepError(m.path + ": shard " + std::to_string(m.shard) + " of " +
                       std::to_string(m.shards) + ", but " + manifests.front().path +
                       " is one of " + std::to_string(manifests.front().shards) +
                       " shards: the shards must split the sweep the same way");
  const int n = manifests.front().shards;
  std::set<int> present;
  for (const auto& m : manifests)
    present.insert(m.shard);
  for (int i = 0; i < n; ++i)
    if (!present.count(i))
      throw SweepError(out_dir + ": shard " + std::to_string(i) + "/" + std::to_string(n) +
                       " has not finished (no " + shard_manifest_path(out_dir, i, n) + ")");

  std::vector<EnsembleSummary> points;
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    std::vector<std::string> dirs;
    for (int k = 0; k < plan.runs; ++k) {
      const std::string dir = SweepPlan::run_directory(out_dir, p, k);
      if (!run_finished(dir))
        throw SweepError(
            dir + ": run " + std::to_string(k) + " of point " + std::to_string(p) +
            " has not finished, though its shard says so (was it removed or not copied?)");
      dirs.push_back(dir);
    }
    try {
      points.push_back(summarize_run_folders(dirs));
      for (const auto& note : points.back().notes)
        std::cerr << "perigran: note: point " << p << ": " << note << "\n";
    } catch (const std::runtime_error& e) {
      throw SweepError(std::string(e.what()));
    }
  }
  const std::string path = (fs::path(out_dir) / "sweep.h5").string();
  write_sweep_file(path + ".tmp", plan, points);
  fs::rename(path + ".tmp", path);
  return path;
}

void write_sweep_file(const std::string& path, const SweepPlan& plan,
                      const std::vector<EnsembleSummary>& points) {
  h5::Handle file = h5::create_file(path);
  h5::set_attribute(file, kFormat, std::string("perigran-sweep 1"));
  h5::set_attribute(file, "fingerprint", plan.fingerprint);
  h5::set_attribute(file, "points", static_cast<std::int64_t>(points.size()));
  h5::set_attribute(file, "runs_per_point", static_cast<std::int64_t>(plan.runs));
  std::string keys;
  for (const auto& k : plan.grid_keys)
    keys += (keys.empty() ? "" : ",") + k;
  h5::set_attribute(file, "grid_keys", keys);
  {
    h5::Handle parameters = h5::create_group(file, kParameters);
    for (std::size_t j = 0; j < plan.grid_keys.size(); ++j) {
      std::vector<std::string> column;
      for (const auto& p : plan.points)
        column.push_back(p.at(j));
      h5::write(parameters, plan.grid_keys[j], column);
    }
  }
  std::vector<double> w, strain_rate, density, J_st_mean, J_st_sem, tau_mean, chi_tau, chi_J_max,
      t_chi_J_max;
  std::vector<std::int64_t> N, transitions, runs;
  std::vector<std::string> initial;
  for (const auto& s : points) {
    w.push_back(s.parameters.w), strain_rate.push_back(s.parameters.strain_rate);
    density.push_back(s.parameters.density), N.push_back(s.parameters.N),
        initial.push_back(s.parameters.initial);
    J_st_mean.push_back(s.J_st_mean), J_st_sem.push_back(s.J_st_sem);
    tau_mean.push_back(s.tau.tau_mean), chi_tau.push_back(s.tau.chi_tau),
        transitions.push_back(s.tau.transitions);
    runs.push_back(static_cast<std::int64_t>(s.runs.size()));
    chi_J_max.push_back(s.chi_J_max), t_chi_J_max.push_back(s.t_chi_J_max);
  }
  h5::write(file, "w", w);
  h5::write(file, "strain_rate", strain_rate);
  h5::write(file, "density", density);
  h5::write(file, "N", N);
  h5::write(file, "initial", initial);
  h5::write(file, "J_st_mean", J_st_mean);
  h5::write(file, "J_st_sem", J_st_sem);
  h5::write(file, "tau_mean", tau_mean);
  h5::write(file, "chi_tau", chi_tau);
  h5::write(file, "transitions", transitions);
  h5::write(file, "runs", runs);
  h5::write(file, "chi_J_max", chi_J_max);
  h5::write(file, "t_chi_J_max", t_chi_J_max);
  h5::Handle group = h5::create_group(file, "points");
  for (std::size_t p = 0; p < points.size(); ++p) {
    h5::Handle g = h5::create_group(group, point_name(p));
    write_ensemble(g, points[p]);
  }
}

bool is_sweep_file(hid_t file) {
  return H5Aexists(file, kFormat) > 0 && H5Lexists(file, kParameters, H5P_DEFAULT) > 0;
}

namespace {
SweepResults read_sweep_contents(const std::string& path) {
  h5::Handle file = h5::open_file_read(path);
  if (!h5::has_attribute(file, kFormat) ||
      h5::string_attribute(file, kFormat) != "perigran-sweep 1")
    throw SweepError(path +
                     ": not a perigran sweep.h5 (attribute format is not \"perigran-sweep 1\")");
  SweepResults r;
  r.fingerprint = h5::string_attribute(file, "fingerprint");
  const std::string keys = h5::string_attribute(file, "grid_keys");
  for (std::size_t start = 0; start < keys.size();) {
    const auto comma = keys.find(',', start);
    r.grid_keys.push_back(
        keys.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    start = comma == std::string::npos ? keys.size() : comma + 1;
  }
  const std::int64_t points = h5::int_attribute(file, "points");
  if (points < 0 || points > 1000000)
    throw SweepError(path + ": attribute points = " + std::to_string(points) +
                     ", expected 0 ... 1e6");
  const auto count = static_cast<std::size_t>(points);
  h5::Handle parameters = h5::open_group(file, kParameters);
  std::vector<std::vector<std::string>> columns;
  for (const auto& k : r.grid_keys) {
    columns.push_back(h5::read_strings(parameters, k));
    if (columns.back().size() != count)
      throw SweepError(path + ": /parameters/" + k + " holds " +
                       std::to_string(columns.back().size()) + " values for " +
                       std::to_string(count) + " points");
  }
  h5::Handle group = h5::open_group(file, "points");
  for (std::size_t p = 0; p < count; ++p) {
    std::vector<std::string> values;
    for (const auto& c : columns)
      values.push_back(c.at(p));
    r.values.push_back(values);
    h5::Handle g = h5::open_group(group, point_name(p));
    r.points.push_back(read_ensemble(g));
  }
  return r;
}
} // namespace

SweepResults read_sweep_file(const std::string& path) {
  try {
    return read_sweep_contents(path);
  } catch (const std::logic_error& e) { // an index or length a damaged file made inconsistent
    throw SweepError(path + ": inconsistent contents (" + e.what() + ")");
  }
}

} // namespace perigran::analysis
