// perigran info DIR/run.h5: a human summary of a run file.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <numeric>

#include "commands.h"
#include "io/run_file.h"

namespace perigran::cli {

namespace {

int info(const std::string& path) {
  RunFileContents c;
  try {
    c = read_run_file(path);
  } catch (const std::exception& e) {
    std::cerr << "perigran: " << e.what() << "\n";
    return 2;
  }
  auto a = [&](const char* k) { return c.attribute(k); };
  std::printf("%s  (perigran %s, format %s)\n", path.c_str(), a("perigran_version").c_str(),
              a("format_version").c_str());
  std::printf("  scene        %s\n", a("source").c_str());
  std::printf("  control      w = %s, strain rate = %s, density = %s (N = %s)\n", a("control.w").c_str(),
              a("control.strain_rate").c_str(), a("rho_bar").c_str(), a("N").c_str());
  std::printf("  tube         a = %s, L = %s, lambda = %s, b = %s, c = %s, N_wall = %s (%s x %s)\n",
              a("tube.a").c_str(), a("tube.length").c_str(), a("tube.wavelength").c_str(),
              a("b").c_str(), a("c").c_str(), a("N_wall").c_str(), a("N_layers").c_str(),
              a("N_wall_per_layer").c_str());
  std::printf("  run          %s, dt = %s, seed = %s, initial = %s, J_tilde = %s\n",
              a("integrator").c_str(), a("dt").c_str(), a("seed").c_str(), a("initial").c_str(),
              a("J_tilde").c_str());
  if (c.t.empty()) {
    std::printf("  time series  empty\n");
  } else {
    const std::size_t n = c.t.size(), half = n / 2;
    const double mean_late =
        std::accumulate(c.J_over_Jtilde.begin() + half, c.J_over_Jtilde.end(), 0.0) / (n - half);
    std::printf("  time series  %zu rows, t = %g ... %g (step %lld)\n", n, c.t.front(), c.t.back(),
                static_cast<long long>(c.step.back()));
    std::printf("  J/J_tilde    last %.4f, mean over the second half %.4f\n", c.J_over_Jtilde.back(),
                mean_late);
    std::printf("  overlap      largest %.4g d; contacts at the end %lld\n",
                *std::max_element(c.max_overlap.begin(), c.max_overlap.end()),
                static_cast<long long>(c.contacts.back()));
  }
  long long net = 0;
  for (const auto& e : c.crossings) net += e.direction;
  std::printf("  crossings    %zu events at the section, net %+lld along the wave", c.crossings.size(), net);
  if (!c.t.empty() && c.t.back() > c.t.front())
    std::printf(" (J_z' = %.4g over the run)", net / (c.t.back() - c.t.front()));
  std::printf("\n  log\n");
  for (const auto& l : c.log)
    std::printf("    t = %-10.4g step %-9lld %-8s %s\n", l.t, static_cast<long long>(l.step),
                l.kind.c_str(), l.message.c_str());
  return 0;
}

} // namespace

void add_info_command(CLI::App& app, int& exit_status) {
  auto path = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("info", "Print a summary of a run file (run.h5)");
  cmd->add_option("file", *path, "run.h5")->required();
  cmd->callback([path, &exit_status] { exit_status = info(*path); });
}

} // namespace perigran::cli
