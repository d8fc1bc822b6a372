#include "analysis/ensemble.h"

#include <cstdio>
#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>

#include "analysis/h5_tables.h"
#include "analysis/run_pool.h"
#include "analysis/sweep_plan.h"
#include "sim/io/run_file.h"
#include "sim/number_text.h"

namespace perigran::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double number(const RunFileContents& run, const std::string& file, const std::string& key) {
  const std::string text = run.attribute(key);
  if (text.empty()) throw std::runtime_error(file + ": /scene has no attribute " + key);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0')
    throw std::runtime_error(file + ": /scene attribute " + key + " = \"" + text +
                             "\" is not a number");
  return value;
}

// A count from /scene (N, steps, timeseries_every): a finite whole number >= 0.
std::int64_t count(const RunFileContents& run, const std::string& file, const std::string& key) {
  const double v = number(run, file, key);
  if (!(v >= 0 && v <= 1e15) || v != std::floor(v))
    throw std::runtime_error(file + ": /scene attribute " + key + " = " + run.attribute(key) +
                             " is not a whole number >= 0");
  return static_cast<std::int64_t>(v);
}

// Scene attributes that may differ between the members of an ensemble.
bool differs_between_members(const std::string& key) {
  return key == "run.seed" || key == "seed" || key == "source" || key == "output.flush_seconds" ||
         key == "resolved_toml"; // the whole scene as text, seed included
}

std::vector<double> line_row(const Line& l) {
  return {l.slope, l.intercept, l.t_begin, l.t_end};
}
Line line_from(const std::vector<double>& row) {
  Line l;
  l.slope = row.at(0), l.intercept = row.at(1), l.t_begin = row.at(2), l.t_end = row.at(3);
  return l;
}
} // namespace

std::size_t chi_J_peak_window(const EnsembleSummary& s) {
  if (s.t.size() < 2) return 1;
  const double dt = (s.t.back() - s.t.front()) / static_cast<double>(s.t.size() - 1);
  return period_window(s.parameters.period, dt);
}

EnsembleSummary summarize_runs(const std::vector<std::string>& run_files) {
  if (run_files.empty()) throw std::runtime_error("an ensemble needs at least one run");
  EnsembleSummary s;
  std::vector<std::pair<std::string, std::string>> first_scene;
  std::vector<std::vector<double>> times;
  double hold_periods = 20, jammed_level = 0.8;
  std::set<std::string> missing_keys; // noted once each
  std::int64_t planned_rows = 0;      // rows of a run that goes to its last step
  for (std::size_t k = 0; k < run_files.size(); ++k) {
    const std::string& file = run_files[k];
    const RunFileContents run = read_run_file(file);
    if (run.t.size() < 2) throw std::runtime_error(file + ": fewer than two time-series rows");
    if (k == 0) {
      first_scene = run.scene;
      auto& p = s.parameters;
      p.w = number(run, file, "control.w");
      p.strain_rate = number(run, file, "control.strain_rate");
      p.density = number(run, file, "rho_bar");
      p.N = count(run, file, "N");
      p.J_tilde = number(run, file, "J_tilde");
      p.period = number(run, file, "period");
      p.a = number(run, file, "tube.a");
      p.initial = run.attribute("initial");
      // Keys that run files from before run.stop_when lack take their defaults.
      if (!run.attribute("run.stop_hold_periods").empty())
        hold_periods = number(run, file, "run.stop_hold_periods");
      if (!run.attribute("run.jammed_level").empty())
        jammed_level = number(run, file, "run.jammed_level");
      const auto every = count(run, file, "output.timeseries_every");
      if (every > 0) planned_rows = count(run, file, "run.steps") / every + 1;
      // The grid of runs that stopped jammed is extended to the planned end (below); a planned
      // length beyond 5e7 rows (400 MB per series) is a damaged file, not a run.
      if (planned_rows > 50000000)
        throw std::runtime_error(file + ": /scene run.steps / output.timeseries_every = " +
                                 std::to_string(planned_rows) +
                                 " rows, more than an ensemble holds (5e7)");
    } else {
      for (const auto& [key, value] : first_scene) {
        if (differs_between_members(key)) continue;
        const std::string other = run.attribute(key);
        if (other.empty() != value.empty()) { // a key newer than one of the two files
          if (missing_keys.insert(key).second)
            s.notes.push_back(
                (other.empty() ? file : run_files[0]) + " (and maybe others) has no scene key " +
                key + " (written by a perigran before the key existed; its default applied)");
          continue;
        }
        if (other != value)
          throw std::runtime_error(file + ": scene parameter " + key + " = " + other + ", but " +
                                   run_files[0] + " has " + value +
                                   " (an ensemble's runs differ only in the seed)");
      }
    }
    RunSummary r;
    r.seed = count(run, file, "seed");
    for (const auto& entry : run.log)
      if (entry.is(run_layout::LogKind::stop)) r.t_stop = entry.t;
    s.runs.push_back(r);
    s.J_runs.push_back(run.J_over_Jtilde);
    times.push_back(run.t);
  }
  // The common grid: the longest run's. Runs that stopped jammed are extended with their hold
  // level; a run cut short for any other reason cuts every run to its length (with a note).
  std::size_t longest = 0, shortest_unstopped = std::numeric_limits<std::size_t>::max();
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (times[k].size() > times[longest].size()) longest = k;
    if (!std::isfinite(s.runs[k].t_stop))
      shortest_unstopped = std::min(shortest_unstopped, times[k].size());
  }
  std::size_t length = std::min(times[longest].size(), shortest_unstopped);
  if (length < times[longest].size())
    s.notes.push_back(
        "a run ended early without a jammed stop (a guard or an interruption): every run is cut to "
        "t = " +
        significant(times[longest][length - 1], 6) + ", where the shortest such run ends");
  s.t.assign(times[longest].begin(), times[longest].begin() + static_cast<std::ptrdiff_t>(length));
  const bool every_run_stopped_jammed = std::all_of(
      s.runs.begin(), s.runs.end(), [](const RunSummary& r) { return std::isfinite(r.t_stop); });
  if (!every_run_stopped_jammed && planned_rows > static_cast<std::int64_t>(length))
    s.notes.push_back("the run" + std::string(s.runs.size() > 1 ? "s end" : " ends") + " at t = " +
                      significant(s.t.back(), 6) + ", before the " + std::to_string(planned_rows) +
                      " rows run.steps plans (interrupted, or still running): every number is "
                      "over the time they ran");
  if (every_run_stopped_jammed && length == times[longest].size() &&
      planned_rows > static_cast<std::int64_t>(length) && length >= 2) {
    // Every run stopped jammed before its last step: the grid goes on to the planned end.
    const double spacing = s.t[1] - s.t[0];
    const double t_last = s.t.back();
    for (std::int64_t k = 1; static_cast<std::int64_t>(s.t.size()) < planned_rows; ++k)
      s.t.push_back(t_last + spacing * static_cast<double>(k));
    length = s.t.size();
  }
  const double hold = hold_periods * s.parameters.period;
  int extended = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::size_t own = std::min(length, times[k].size());
    for (std::size_t i = 0; i < own; ++i)
      if (std::abs(times[k][i] - s.t[i]) > 1e-9 * std::max(1.0, std::abs(s.t[i])))
        throw std::runtime_error(run_files[k] + ": time grid differs from " + run_files[longest] +
                                 " at row " + std::to_string(i));
    auto& y = s.J_runs[k];
    if (own < length) { // stopped jammed: the rest of the planned run is its hold level
      double sum = 0;
      int n = 0;
      for (std::size_t i = 0; i < own; ++i)
        if (times[k][i] >= times[k][own - 1] - hold) sum += y[i], ++n;
      y.resize(own);
      y.resize(length, n ? sum / n : y.back());
      ++extended;
    } else {
      y.resize(length);
    }
  }
  if (extended)
    s.notes.push_back(std::to_string(extended) + " of " + std::to_string(times.size()) +
                      " runs stopped jammed (run.stop_when); their J/J~ after the stop is their "
                      "mean over the hold "
                      "window");

  TransitionOptions options;
  options.period = s.parameters.period;
  options.jammed_level = jammed_level;
  std::vector<double> taus;
  double sum = 0;
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    auto& r = s.runs[k];
    r.transition = find_transition(s.t, s.J_runs[k], options);
    r.J_st = stationary_mean(s.t, s.J_runs[k], options.stationary_fraction);
    taus.push_back(r.transition.found ? r.transition.tau : kNaN);
    sum += r.J_st;
  }
  const double M = static_cast<double>(s.runs.size());
  s.J_st_mean = sum / M;
  double ss = 0;
  for (const auto& r : s.runs)
    ss += (r.J_st - s.J_st_mean) * (r.J_st - s.J_st_mean);
  // Standard error of the mean over runs: sqrt(Σ(J_st,k − mean)² / (M (M − 1))).
  s.J_st_sem = s.runs.size() > 1 ? std::sqrt(ss / (M * (M - 1))) : kNaN;
  s.tau = tau_statistics(taus);
  const EnsembleMoments m = ensemble_moments(s.t, s.J_runs, chi_J_peak_window(s));
  s.J_mean = m.J_mean;
  s.chi_J = m.chi_J;
  s.chi_J_max = m.chi_J_max;
  s.t_chi_J_max = m.t_chi_J_max;
  return s;
}

namespace {
constexpr const char* kRuns = "J_runs"; // one row of J/J~ per run
} // namespace

bool is_ensemble_file(hid_t file) {
  return H5Lexists(file, kRuns, H5P_DEFAULT) > 0;
}

void write_ensemble(hid_t group, const EnsembleSummary& s) {
  h5::write(group, "t", s.t);
  h5::write(group, "J_mean", s.J_mean);
  h5::write(group, "chi_J", s.chi_J);
  h5::write(group, kRuns, s.J_runs);
  std::vector<std::int64_t> seeds, transition, status;
  std::vector<double> tau, J_st, t_stop, tau_bound, startup_end, plateau_end, reach, plateau;
  std::vector<std::vector<double>> gentle, steep;
  for (const auto& r : s.runs) {
    seeds.push_back(r.seed);
    transition.push_back(r.transition.found ? 1 : 0);
    tau.push_back(r.transition.found ? r.transition.tau : kNaN);
    status.push_back(static_cast<std::int64_t>(r.transition.status));
    tau_bound.push_back(r.transition.tau_bound);
    startup_end.push_back(r.transition.t_startup_end);
    plateau_end.push_back(r.transition.t_plateau_end);
    reach.push_back(r.transition.t_reach);
    plateau.push_back(r.transition.y_before);
    J_st.push_back(r.J_st);
    t_stop.push_back(r.t_stop);
    gentle.push_back(line_row(r.transition.gentle));
    steep.push_back(line_row(r.transition.steep));
  }
  h5::write(group, "seed", seeds);
  h5::write(group, "tau", tau);
  h5::write(group, "transition", transition);
  h5::write(group, "status", status);
  h5::write(group, "tau_bound", tau_bound);
  h5::write(group, "t_startup_end", startup_end);
  h5::write(group, "t_plateau_end", plateau_end);
  h5::write(group, "t_reach", reach);
  h5::write(group, "J_plateau", plateau);
  h5::set_attribute(group, "status_names",
                    std::string("0 none, 1 found, 2 startup, 3 unsettled, 4 no_crossing"));
  h5::write(group, "J_st", J_st);
  h5::write(group, "t_stop", t_stop);
  h5::write(group, "fit_gentle", gentle);
  h5::write(group, "fit_steep", steep);
  h5::set_attribute(group, "chi_J_max", s.chi_J_max);
  h5::set_attribute(group, "t_chi_J_max", s.t_chi_J_max);
  h5::set_attribute(group, "tau_mean", s.tau.tau_mean);
  h5::set_attribute(group, "chi_tau", s.tau.chi_tau);
  h5::set_attribute(group, "transitions", static_cast<std::int64_t>(s.tau.transitions));
  h5::set_attribute(group, "runs", static_cast<std::int64_t>(s.runs.size()));
  h5::set_attribute(group, "J_st_mean", s.J_st_mean);
  h5::set_attribute(group, "J_st_sem", s.J_st_sem);
  const auto& p = s.parameters;
  h5::set_attribute(group, "w", p.w);
  h5::set_attribute(group, "strain_rate", p.strain_rate);
  h5::set_attribute(group, "density", p.density);
  h5::set_attribute(group, "N", p.N);
  h5::set_attribute(group, "initial", p.initial);
  h5::set_attribute(group, "J_tilde", p.J_tilde);
  h5::set_attribute(group, "period", p.period);
  h5::set_attribute(group, "a", p.a);
  if (!s.excluded.empty()) {
    std::vector<std::int64_t> seeds;
    std::vector<std::string> reasons;
    for (const auto& e : s.excluded)
      seeds.push_back(e.seed), reasons.push_back(e.reason);
    h5::write(group, "excluded_seeds", seeds);
    h5::write(group, "excluded_reasons", reasons);
  }
}

EnsembleSummary read_ensemble(hid_t group) {
  EnsembleSummary s;
  s.t = h5::read_doubles(group, "t");
  s.J_mean = h5::read_doubles(group, "J_mean");
  s.chi_J = h5::read_doubles(group, "chi_J");
  s.J_runs = h5::read_matrix(group, kRuns);
  const auto seeds = h5::read_int64s(group, "seed");
  // One entry per run in every per-run dataset, and whole fit lines: a damaged file says which.
  auto per_run = [&](const char* name, auto values) {
    if (values.size() != seeds.size())
      throw std::runtime_error(std::string(name) + ": " + std::to_string(values.size()) +
                               " entries for " + std::to_string(seeds.size()) + " runs");
    return values;
  };
  const auto transition = per_run("transition", h5::read_int64s(group, "transition"));
  const auto status = per_run("status", h5::read_int64s(group, "status"));
  const auto gentle = per_run("fit_gentle", h5::read_matrix(group, "fit_gentle"));
  const auto steep = per_run("fit_steep", h5::read_matrix(group, "fit_steep"));
  auto column = [&](const char* name) { return per_run(name, h5::read_doubles(group, name)); };
  const auto tau = column("tau"), J_st = column("J_st"), t_stop = column("t_stop");
  const auto tau_bound = column("tau_bound"), startup_end = column("t_startup_end");
  const auto plateau_end = column("t_plateau_end"), reach = column("t_reach");
  const auto plateau = column("J_plateau");
  for (const auto* fits : {&gentle, &steep})
    for (const auto& row : *fits)
      if (row.size() != line_row(Line{}).size())
        throw std::runtime_error("fit_gentle/fit_steep: rows of " + std::to_string(row.size()) +
                                 " values, expected " + std::to_string(line_row(Line{}).size()));
  for (std::int64_t v : status)
    if (v < 0 || v > 4)
      throw std::runtime_error("status: " + std::to_string(v) + ", expected 0 ... 4");
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    RunSummary r;
    r.seed = seeds[k];
    r.transition.found = transition.at(k) != 0;
    r.transition.tau = tau.at(k);
    r.transition.status = static_cast<TransitionStatus>(status.at(k));
    r.transition.tau_bound = tau_bound.at(k);
    r.transition.t_startup_end = startup_end.at(k);
    r.transition.t_plateau_end = plateau_end.at(k);
    r.transition.t_reach = reach.at(k);
    r.transition.y_before = plateau.at(k);
    r.transition.gentle = line_from(gentle.at(k));
    r.transition.steep = line_from(steep.at(k));
    r.J_st = J_st.at(k);
    r.t_stop = t_stop.at(k);
    s.runs.push_back(r);
  }
  s.chi_J_max = h5::double_attribute(group, "chi_J_max");
  s.t_chi_J_max = h5::double_attribute(group, "t_chi_J_max");
  s.tau.tau_mean = h5::double_attribute(group, "tau_mean");
  s.tau.chi_tau = h5::double_attribute(group, "chi_tau");
  s.tau.transitions = static_cast<int>(h5::int_attribute(group, "transitions"));
  s.J_st_mean = h5::double_attribute(group, "J_st_mean");
  s.J_st_sem = h5::double_attribute(group, "J_st_sem");
  auto& p = s.parameters;
  p.w = h5::double_attribute(group, "w");
  p.strain_rate = h5::double_attribute(group, "strain_rate");
  p.density = h5::double_attribute(group, "density");
  p.N = h5::int_attribute(group, "N");
  p.initial = h5::string_attribute(group, "initial");
  p.J_tilde = h5::double_attribute(group, "J_tilde");
  p.period = h5::double_attribute(group, "period");
  p.a = h5::double_attribute(group, "a");
  if (h5::exists(group, "excluded_seeds")) {
    const auto seeds = h5::read_int64s(group, "excluded_seeds");
    const auto reasons = h5::read_strings(group, "excluded_reasons");
    for (std::size_t k = 0; k < seeds.size(); ++k)
      s.excluded.push_back({seeds[k], reasons.at(k)});
  }
  return s;
}

EnsembleSummary summarize_run_folders(const std::vector<std::string>& run_dirs) {
  std::vector<std::string> files;
  std::vector<ExcludedRun> excluded;
  for (const auto& dir : run_dirs) {
    const std::string file = (std::filesystem::path(dir) / "run.h5").string();
    if (!run_excluded(dir)) {
      files.push_back(file);
      continue;
    }
    const RunFileContents c = read_run_file(file);
    ExcludedRun e{parse_integer(c.attribute("seed"), file + ": /scene seed", 0, INT64_MAX),
                  "stopped by a guard"};
    for (const auto& l : c.log)
      if (l.is(run_layout::LogKind::error)) e.reason = l.message;
    excluded.push_back(e);
  }
  if (files.empty())
    throw std::runtime_error(
        run_dirs.empty()
            ? "no runs"
            : "all " + std::to_string(run_dirs.size()) + " runs of " +
                  std::filesystem::path(run_dirs.front()).parent_path().string() + " (" +
                  std::filesystem::path(run_dirs.front()).filename().string() +
                  (run_dirs.size() > 1 ? ", ..." : "") +
                  ") were stopped by a guard, the first by \"" + excluded.front().reason +
                  "\": nothing to summarize (perigran info on the folder lists each run's reason)");
  EnsembleSummary s = summarize_runs(files);
  s.excluded = excluded;
  if (!excluded.empty()) {
    std::string seeds;
    for (const auto& e : excluded)
      seeds += (seeds.empty() ? "" : ", ") + std::to_string(e.seed);
    s.notes.push_back(std::to_string(excluded.size()) + " of " + std::to_string(run_dirs.size()) +
                      " runs stopped by a guard and left out (seeds " + seeds +
                      "); the statistics are over the others, which favours runs the wall held");
  }
  return s;
}

// Written to PATH.tmp and renamed (as sweep.h5 is): a kill or a full disk while it is written
// leaves the previous file or none, never half of one.
void write_ensemble_file(const std::string& path, const EnsembleSummary& summary) {
  const std::string temporary = path + ".tmp";
  {
    h5::Handle file = h5::create_file(temporary);
    write_ensemble(file, summary);
  }
  std::filesystem::rename(temporary, path);
}

EnsembleSummary read_ensemble_file(const std::string& path) {
  h5::Handle file = h5::open_file_read(path);
  try {
    return read_ensemble(file);
  } catch (const std::logic_error& e) { // an index or length a damaged file made inconsistent
    throw std::runtime_error(path + ": inconsistent contents (" + e.what() + ")");
  }
}

} // namespace perigran::analysis
