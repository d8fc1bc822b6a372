// The accuracy study's measurements against what is known analytically, and the outputs of
// `perigran accuracy --tiny` (columns, one row per case, values in their physical ranges).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../print_size.h"
#include "accuracy/accuracy_report.h"
#include "accuracy/accuracy_study.h"
#include "analysis/plots.h"
#include "render/png_io.h"

using namespace perigran;
using namespace perigran::accuracy;

namespace {

const BaseScene kPaper{};

double exact_restitution() {
  return std::exp(-M_PI * 5.48e-3 / std::sqrt(2 - 5.48e-3 * 5.48e-3));
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        field += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field), field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

} // namespace

TEST(AccuracyStudy, SemiImplicitEulerGivesThePapersRestitutionAtItsStep) {
  const RestitutionResult r =
      measure_restitution(kPaper, Integrator::SemiImplicitEuler, kPaperDt, "lattice", 12);
  EXPECT_NEAR(r.mean_e, exact_restitution(), 2e-4);
  EXPECT_LT(std::fabs(r.mean_error), 2e-4);
  // The worst contact phase is off by about 1e-3 at this step (docs/paper-notes.md §3).
  EXPECT_LT(r.worst_error, 1.1e-3);
  EXPECT_GT(r.worst_error, 5e-4);
  EXPECT_TRUE(r.note.empty());
}

TEST(AccuracyStudy, RestitutionErrorShrinksWithTheStep) {
  const RestitutionResult coarse =
      measure_restitution(kPaper, Integrator::VelocityVerlet, 2 * kPaperDt, "lattice", 8);
  const RestitutionResult fine =
      measure_restitution(kPaper, Integrator::VelocityVerlet, kPaperDt / 4, "lattice", 8);
  EXPECT_GT(coarse.worst_error / fine.worst_error,
            4.0); // 8× smaller step: at least linear convergence
}

TEST(AccuracyStudy, ExplicitEulerIsSuperElastic) {
  const RestitutionResult r =
      measure_restitution(kPaper, Integrator::ExplicitEuler, kPaperDt, "lattice", 4);
  EXPECT_GT(r.mean_e, 1.05);
}

TEST(AccuracyStudy, ElasticGasConservesEnergyWithTheSymplecticSchemes) {
  for (const Integrator integrator : {Integrator::SemiImplicitEuler, Integrator::VelocityVerlet}) {
    const EnergyResult r = measure_energy_drift(kPaper, integrator, kPaperDt, "lattice", 20, 100);
    EXPECT_TRUE(r.note.empty()) << r.note;
    EXPECT_NEAR(r.simulated_time, 100, kPaperDt);
    EXPECT_GT(r.collisions, 500) << "the test must exercise many contacts";
    // Semi-implicit Euler conserves a shadow energy that differs from E by O(ω dt) while
    // contacts are active, so E(T) scatters by about 1e-2 at dt; the drift (slope) is the
    // secular part and stays small.
    EXPECT_LT(std::fabs(r.relative_change), 2e-2) << to_string(integrator);
    EXPECT_LT(std::fabs(r.drift_per_time), 5e-5) << to_string(integrator);
  }
}

TEST(AccuracyStudy, ExplicitEulerCreatesEnergy) {
  const EnergyResult r =
      measure_energy_drift(kPaper, Integrator::ExplicitEuler, kPaperDt, "lattice", 20, 100);
  EXPECT_GT(r.relative_change, 0.5);
  EXPECT_GT(r.drift_per_time, 0);
}

TEST(AccuracyStudy, FlowOfThePapersSceneStartsFromRestAndStaysInTheTube) {
  const auto starts = place_starts(kPaper, "lattice", 1);
  ASSERT_EQ(starts.size(), 1u);
  const FlowResult r =
      measure_flow(kPaper, Integrator::SemiImplicitEuler, kPaperDt, "lattice", starts, 50, 10);
  EXPECT_TRUE(r.note.empty()) << r.note;
  EXPECT_EQ(r.penetrations, 0);
  EXPECT_EQ(r.escapes, 0);
  // From rest the spheres are picked up by the wave: 0 < J/J̃ < 1 over the second half.
  EXPECT_GT(r.jst_over_jtilde, 0.1);
  EXPECT_LT(r.jst_over_jtilde, 1.1);
  EXPECT_GT(r.seconds_per_time_unit, 0);
}

TEST(AccuracyStudy, EachCaseSetsItsWallModelWhateverTheBaseSceneSays) {
  BaseScene smooth_base;
  smooth_base.toml = "[effects]\nwall = \"smooth\"\n";
  EXPECT_EQ(smooth_base.load(case_overrides(Integrator::VelocityVerlet, kPaperDt, "lattice"))
                .effects.wall,
            WallModel::Lattice);
  const Scene s = kPaper.load(case_overrides(Integrator::ExplicitEuler, 2 * kPaperDt, "smooth"));
  EXPECT_EQ(s.effects.wall, WallModel::Smooth);
  EXPECT_EQ(s.run.integrator, Integrator::ExplicitEuler);
  EXPECT_EQ(s.run.dt, 2 * kPaperDt);
}

TEST(AccuracyStudy, UnknownWallModelIsSkippedWithANote) {
  StudyPlan plan = StudyPlan::tiny();
  plan.walls = {"no_such_wall"};
  const StudyResult study = run_study(kPaper, plan, [](const std::string&) {});
  EXPECT_TRUE(study.rows.empty());
  ASSERT_FALSE(study.notes.empty());
  EXPECT_NE(study.notes.front().find("no_such_wall"), std::string::npos);
}

TEST(AccuracyCommand, TinyRunWritesTheTableTheCsvAndThePlot) {
  namespace fs = std::filesystem;
  const fs::path out =
      fs::temp_directory_path() / ("perigran-accuracy-test-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string command = std::string(PERIGRAN_EXECUTABLE) + " accuracy --tiny --out " +
                              out.string() + " > " + (out.string() + ".log") + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  ASSERT_TRUE(fs::exists(out / "accuracy.md"));
  ASSERT_TRUE(fs::exists(out / "accuracy.png"));
  std::ifstream png(out / "accuracy.png", std::ios::binary);
  char signature[8] = {};
  png.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");

  std::ifstream csv(out / "accuracy.csv");
  ASSERT_TRUE(csv);
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i)
    column[header[i]] = i;
  for (const char* name : {"integrator", "wall", "dt", "restitution", "energy_drift",
                           "jst_deviation", "penetrations", "seconds_per_time_unit"})
    ASSERT_TRUE(column.count(name)) << "missing column " << name;

  std::map<std::string, int> rows_per_wall;
  int rows = 0;
  while (std::getline(csv, line)) {
    const auto f = split_csv_line(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    ++rows;
    ++rows_per_wall[f[column["wall"]]];
    const std::string integrator = f[column["integrator"]];
    const double dt = std::stod(f[column["dt"]]);
    const double e = std::stod(f[column["restitution"]]);
    // The row's law's restitution: the paper's closed form, or Hertz's two-body integration.
    const bool hertz = f[column["wall"]] == kHertzCase;
    const double e_law = std::stod(f[column["restitution_exact"]]);
    if (hertz) // speed-dependent, and well apart from the linear law's at the same η
      EXPECT_GT(e_law, exact_restitution() + 0.005) << line;
    else
      EXPECT_NEAR(e_law, exact_restitution(), 1e-9) << line; // printed to 10 digits
    const double drift = std::stod(f[column["energy_drift"]]);
    const double cost = std::stod(f[column["seconds_per_time_unit"]]);
    const long penetrations = std::stol(f[column["penetrations"]]);
    EXPECT_GT(cost, 0) << line;
    EXPECT_GE(penetrations, 0) << line;
    if (integrator == "explicit_euler") {
      EXPECT_GT(e, 1.0) << "explicit Euler must come out super-elastic: " << line;
      // It heats the gas: the energy drifts up, or the gas blows up before the end (at 2 dt
      // against the smooth wall's matched law, which is as stiff as the lattice).
      if (std::isnan(drift))
        EXPECT_NE(line.find("energy: blew up"), std::string::npos) << line;
      else
        EXPECT_GT(drift, 0) << line;
    } else {
      EXPECT_NEAR(e, e_law, 2e-3) << line;
      EXPECT_LT(std::fabs(drift), 1e-3) << line;
      // The lattice holds the spheres; the smooth wall (one spring k per sphere) lets the
      // wave's radial speed push centres through it (docs/accuracy.md), so only the lattice
      // is held to zero.
      if (f[column["wall"]] == "lattice" || hertz) {
        EXPECT_EQ(penetrations, 0) << line;
      }
      EXPECT_TRUE(std::isfinite(std::stod(f[column["jst_deviation"]]))) << line;
    }
    if (integrator == "semi_implicit_euler" && std::fabs(dt - kPaperDt) < 1e-12) {
      EXPECT_LT(std::fabs(e - e_law), 3e-4) << line;
      EXPECT_LT(std::stod(f[column["restitution_worst_error"]]), 1.1e-3) << line;
    }
  }
  // 3 integrators × 3 steps for each wall model the engine accepts (the lattice always).
  EXPECT_EQ(rows_per_wall["lattice"], 9);
  EXPECT_EQ(rows_per_wall[kHertzCase], 9);
  EXPECT_EQ(rows % 9, 0);
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}

namespace {
// A made-up study: three integrators, two wall models, four steps each.
StudyResult made_up_study() {
  StudyResult study;
  const Integrator integrators[] = {Integrator::ExplicitEuler, Integrator::SemiImplicitEuler,
                                    Integrator::VelocityVerlet};
  for (int g = 0; g < 3; ++g)
    for (const char* wall : {"lattice", "smooth"})
      for (double factor : {2.0, 1.0, 0.5, 0.25}) {
        AccuracyRow r;
        r.integrator = integrators[g], r.wall = wall, r.dt_factor = factor;
        r.dt = kPaperDt * factor;
        r.flow.seconds_per_time_unit = 0.004 / factor * (1 + 0.2 * g);
        r.restitution.worst_error = 1e-3 * std::pow(factor, g + 1);
        r.energy.drift_per_time = 1e-5 * std::pow(factor, 2 * g + 1);
        r.jst_deviation = 0.01 * factor + 1e-4 * g;
        r.jst_deviation_error = 0.003;
        study.rows.push_back(r);
      }
  return study;
}
} // namespace

// Three panels side by side: a figure as wide as the page (175 mm). Its tick numbers print at
// 7 pt or more there: digits at least 0.729 × 7 pt tall.
TEST(AccuracyPlot, NumbersPrintAtLeastSevenPointsAcrossThePage) {
  if (!analysis::plots_available()) GTEST_SKIP() << analysis::kPlotsMissing;
  namespace fs = std::filesystem;
  const fs::path png =
      fs::temp_directory_path() / ("perigran-accuracy-plot-" + std::to_string(::getpid()) + ".png");
  write_plot(png, made_up_study());
  const render::Image im = render::read_png(png);
  fs::remove(png);
  // The panels' frames: rows crossed by three black runs of 100 px or more (a frame's top or
  // bottom, or a grid line, in each panel). The lowest is the panels' bottom edge.
  auto black = [&](int x, int y) {
    const auto c = im.at(x, y);
    return std::max({c.r, c.g, c.b}) < 170;
  };
  auto runs = [&](int y) {
    std::vector<std::pair<int, int>> out;
    for (int x = 0; x < im.width;) {
      const int left = x;
      while (x < im.width && black(x, y))
        ++x;
      if (x - left >= 100) out.emplace_back(left, x);
      if (x == left) ++x;
    }
    return out;
  };
  int bottom = -1;
  for (int y = 0; y < im.height; ++y)
    if (runs(y).size() == 3) bottom = y;
  ASSERT_GE(bottom, 0) << "no panel frames found";
  int panels = 0;
  for (const auto& [left, right] : runs(bottom)) {
    ++panels;
    const int digits =
        perigran::testing::ink_band_height(im, left, right, bottom + 3, bottom + 120);
    EXPECT_GE(perigran::testing::printed_points(digits, im.width, perigran::testing::kFullWidthMm),
              7.0)
        << "panel " << panels << ": numbers " << digits << " px tall, image " << im.width
        << " px wide";
  }
  EXPECT_EQ(panels, 3);
}
