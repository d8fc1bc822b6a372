#include "analysis/file_info.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>

#include "analysis/ensemble.h"
#include "analysis/file_kind.h"
#include "analysis/plots.h"
#include "analysis/run_pool.h"
#include "analysis/sweep_store.h"
#include "analysis/transport_cost.h"
#include "sim/hdf5/file_diagnosis.h"
#include "sim/io/run_file.h"
#include "sim/session/folder_lock.h"
#include "sim/session/run_session.h"

namespace perigran::analysis {

namespace {

// printf to a stream.
[[gnu::format(printf, 2, 3)]] void print(std::ostream& out, const char* format, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  if (n < static_cast<int>(sizeof buffer)) {
    out << buffer;
    return;
  }
  std::string longer(static_cast<std::size_t>(n) + 1, '\0');
  va_start(args, format);
  std::vsnprintf(longer.data(), longer.size(), format, args);
  va_end(args);
  out << longer.c_str();
}

namespace fs = std::filesystem;

std::string status_counts(const EnsembleSummary& e) {
  std::map<std::string, int> counts;
  for (const auto& r : e.runs)
    ++counts[to_string(r.transition.status)];
  std::string s;
  for (const auto& [name, n] : counts)
    s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + name;
  return s;
}

void print_ensemble_line(const EnsembleSummary& e, std::ostream& out) {
  // No run had a transition: <tau> is not a number to print ("nan"), but a word.
  char tau[32];
  if (std::isfinite(e.tau.tau_mean))
    std::snprintf(tau, sizeof tau, "%.4g", e.tau.tau_mean);
  else
    std::snprintf(tau, sizeof tau, "none");
  print(out,
        "J_st/J~ = %.4f +- %.4f, <tau> = %s (%d of %zu runs: %s), chi_J max %.4g at t = %.4g\n",
        e.J_st_mean, e.J_st_sem, tau, e.tau.transitions, e.runs.size(), status_counts(e).c_str(),
        e.chi_J_max, e.t_chi_J_max);
  if (!e.excluded.empty())
    print(out, "               %zu more runs stopped by a guard and left out of these numbers\n",
          e.excluded.size());
}

int ensemble_info(const std::string& path, std::ostream& out) {
  const EnsembleSummary e = read_ensemble_file(path);
  const auto& p = e.parameters;
  print(out, "%s  (an ensemble of %zu runs)\n", path.c_str(), e.runs.size());
  print(out, "  control      w = %g, strain rate = %g, density = %g (N = %lld), initial = %s\n",
        p.w, p.strain_rate, p.density, static_cast<long long>(p.N), p.initial.c_str());
  if (!e.t.empty())
    print(out, "  time grid    %zu rows, t = %g ... %g\n", e.t.size(), e.t.front(), e.t.back());
  print(out, "  result       ");
  print_ensemble_line(e, out);
  print(out, "  runs         seed      status       tau         J_st/J~\n");
  for (const auto& r : e.runs)
    print(out, "               %-9lld %-12s %-11.5g %.4f\n", static_cast<long long>(r.seed),
          to_string(r.transition.status), r.transition.tau, r.J_st);
  return 0;
}

int sweep_info(const std::string& path, std::ostream& out) {
  const SweepResults s = read_sweep_file(path);
  std::string keys;
  for (const auto& k : s.grid_keys)
    keys += (keys.empty() ? "" : ", ") + k;
  print(out, "%s  (a sweep of %zu points over %s)\n", path.c_str(), s.points.size(), keys.c_str());
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    std::string values;
    for (std::size_t j = 0; j < s.grid_keys.size(); ++j)
      values += (j ? ", " : "") + s.grid_keys[j] + " = " + s.values[i][j];
    print(out, "  %-44s ", values.c_str());
    print_ensemble_line(s.points[i], out);
  }
  return 0;
}

} // namespace

int plot_run_flux(const std::string& path, const std::string& png, std::ostream& out,
                  std::ostream& err) {
  try {
    const RunFileContents c = read_run_file(path);
    Figure f;
    f.title = "J / J~ of " + c.attribute("source") + " (w = " + c.attribute("control.w") +
              ", strain rate " + c.attribute("control.strain_rate") + ")";
    f.x_label = "t  [(m/k)#u1/2#d]";
    f.y_label = "J / J̃";
    Curve flux;
    flux.x = c.t, flux.y = c.J_over_Jtilde, flux.color = 3, flux.label = "J / J̃";
    Curve level;
    level.x = {c.t.empty() ? 0.0 : c.t.front(), c.t.empty() ? 1.0 : c.t.back()};
    const std::string jammed = c.attribute("run.jammed_level");
    level.y = {std::stod(jammed.empty() ? "0.8" : jammed), 0};
    level.y[1] = level.y[0];
    level.color = 8, level.line_style = 2, level.label = "run.jammed_level";
    f.curves = {flux, level};
    save_png(f, png);
  } catch (const PlotPathError& e) {
    err << "perigran info: --plot " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "perigran info: --plot " << png << ": " << e.what() << "\n";
    return plots_available() ? 1 : 2;
  }
  print(out, "%s\n", png.c_str());
  return 0;
}

// Whether the run ended, was stopped, or was cut off, and how to go on.
namespace {

std::string run_state(const std::string& path, const RunFileContents& c) {
  const fs::path dir = fs::path(path).parent_path();
  const std::string where = dir.empty() ? "." : dir.string();
  const std::int64_t last_step = c.step.empty() ? 0 : c.step.back();
  for (auto it = c.log.rbegin(); it != c.log.rend(); ++it) {
    if (it->is(run_layout::LogKind::error))
      return "stopped by a guard at step " + std::to_string(it->step);
    if (it->is(run_layout::LogKind::end)) {
      if (it->message.rfind("interrupted", 0) == 0)
        return "interrupted at step " + std::to_string(it->step) +
               "; continue with: perigran run --resume " + where;
      return "finished at step " + std::to_string(it->step);
    }
  }
  std::string holder;
  if (FolderLock::held_elsewhere(dir.empty() ? fs::path(".") : dir, &holder))
    return "running: being written by " + holder;
  std::string checkpoint = "it wrote no checkpoint: run it again";
  try {
    const Checkpoint k = read_checkpoint((fs::path(where) / "checkpoint.h5").string());
    checkpoint = "its last checkpoint is at step " + std::to_string(k.state.step) +
                 "; continue with: perigran run --resume " + where;
  } catch (const std::exception&) {
  }
  return "cut off after step " + std::to_string(last_step) +
         " (its process ended without finishing: killed, out of memory, or its node failed); " +
         checkpoint;
}

int run_info(const std::string& path, std::ostream& out, std::ostream& err) {
  RunFileContents c;
  try {
    // A dead writer's open-for-writing mark is cleared, so that every reader opens the file.
    const std::string cleared = clear_stale_write_flag(path);
    if (!cleared.empty()) err << "perigran info: " << cleared << "\n";
  } catch (const std::exception&) {
    // A live writer holds it (read below through SWMR), or it cannot be written: read as it is.
  }
  try {
    c = read_run_file(path);
  } catch (const std::exception& e) {
    err << "perigran info: " << e.what() << "\n";
    return 2;
  }
  auto a = [&](const char* k) { return c.attribute(k); };
  print(out, "%s  (perigran %s, format %s)\n", path.c_str(), a("perigran_version").c_str(),
        a("format_version").c_str());
  print(out, "  scene        %s\n", a("source").c_str());
  print(out, "  control      w = %s, strain rate = %s, density = %s (N = %s)\n",
        a("control.w").c_str(), a("control.strain_rate").c_str(), a("rho_bar").c_str(),
        a("N").c_str());
  print(out, "  tube         a = %s, L = %s, lambda = %s, b = %s, c = %s, N_wall = %s (%s x %s)\n",
        a("tube.a").c_str(), a("tube.length").c_str(), a("tube.wavelength").c_str(), a("b").c_str(),
        a("c").c_str(), a("N_wall").c_str(), a("N_layers").c_str(), a("N_wall_per_layer").c_str());
  print(out, "  run          %s, dt = %s, seed = %s, initial = %s, J_tilde = %s\n",
        a("integrator").c_str(), a("dt").c_str(), a("seed").c_str(), a("initial").c_str(),
        a("J_tilde").c_str());
  print(out, "  state        %s\n", run_state(path, c).c_str());
  if (c.t.empty()) {
    print(out, "  time series  empty\n");
  } else {
    const std::size_t n = c.t.size(), half = n / 2;
    const double mean_late =
        std::accumulate(c.J_over_Jtilde.begin() + half, c.J_over_Jtilde.end(), 0.0) / (n - half);
    print(out, "  time series  %zu rows, t = %g ... %g (step %lld)\n", n, c.t.front(), c.t.back(),
          static_cast<long long>(c.step.back()));
    print(out, "  J/J_tilde    last %.4f, mean over the second half %.4f\n", c.J_over_Jtilde.back(),
          mean_late);
    print(out, "  overlap      largest %.4g d; contacts at the end %lld\n",
          *std::max_element(c.max_overlap.begin(), c.max_overlap.end()),
          static_cast<long long>(c.contacts.back()));
  }
  long long net = 0;
  for (const auto& e : c.crossings)
    net += e.direction;
  print(out, "  crossings    %zu events at the section, net %+lld along the wave",
        c.crossings.size(), net);
  if (!c.t.empty() && c.t.back() > c.t.front())
    print(out, " (J_z' = %.4g over the run)", net / (c.t.back() - c.t.front()));
  print(out, "\n");
  if (const auto cost = transport_cost(path))
    print(out, "  wall power   %s\n", describe(*cost).c_str());
  print(out, "  log\n");
  for (const auto& l : c.log)
    print(out, "    t = %-10.4g step %-9lld %-8s %s\n", l.t, static_cast<long long>(l.step),
          l.kind.c_str(), l.message.c_str());
  return 0;
}

} // namespace

int describe_file(const std::string& given, std::ostream& out, std::ostream& err) {
  std::string path = given;
  std::error_code ec;
  if (fs::is_directory(given, ec)) { // a run's, an ensemble's or a sweep's folder
    path.clear();
    for (const char* name : {"run.h5", "ensemble.h5", "sweep.h5"})
      if (fs::exists(fs::path(given) / name, ec)) {
        path = (fs::path(given) / name).string();
        break;
      }
    if (path.empty()) {
      if (const auto runs = study_run_states(given); !runs.empty()) {
        // A study that wrote no summary yet, or whose every run failed: say what each run did.
        std::size_t finished = 0;
        for (const auto& r : runs)
          finished += r.state == "finished";
        print(out,
              "%s: a study folder (plan.txt) without ensemble.h5 or sweep.h5: %zu of %zu "
              "runs finished\n",
              given.c_str(), finished, runs.size());
        for (const auto& r : runs)
          print(out, "  %-22s %s\n", r.run.c_str(), r.state.c_str());
        return 0;
      }
      err << "perigran info: " << given
          << ": a folder holding no run.h5, ensemble.h5 or sweep.h5 (expected the --out of "
             "perigran run, ensemble or sweep, or one of those files)\n";
      return 2;
    }
  }
  try {
    switch (file_kind(path)) {
    case FileKind::run:
      return run_info(path, out, err);
    case FileKind::ensemble:
      return ensemble_info(path, out);
    case FileKind::sweep:
      return sweep_info(path, out);
    case FileKind::foreign:
      err << "perigran info: " << path
          << ": an HDF5 file, but not a run.h5, ensemble.h5 or sweep.h5 (no /scene, no "
             "ensemble or sweep data)\n";
      return 2;
    }
  } catch (const std::exception& e) {
    err << "perigran info: " << e.what() << "\n";
  }
  return 2;
}

} // namespace perigran::analysis
