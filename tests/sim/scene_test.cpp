#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sim/scene/scene.h"
#include "test_scenes.h"

using namespace perigran;
using perigran::testing::paper_scene;

namespace {

std::string error_of(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    load_scene_string(toml, overrides, "test.toml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(Scene, PaperSceneDerivesThePapersNumbers) {
  const Scene s = paper_scene();
  EXPECT_EQ(s.derived.N, 200);       // round(6 · 1.5² · 50 · 0.296) = round(199.8)
  EXPECT_EQ(s.derived.N_wall, 9984); // the paper's N_w
  EXPECT_EQ(s.derived.per_layer, 52);
  EXPECT_EQ(s.derived.layers, 192);
  EXPECT_DOUBLE_EQ(s.derived.b, 0.5);  // b = a − w/2
  EXPECT_DOUBLE_EQ(s.derived.c, 1.83); // c = ε̇ λ
  EXPECT_DOUBLE_EQ(s.derived.J_tilde, 200 * 1.83 / 50);
  EXPECT_DOUBLE_EQ(s.derived.phi, 0.5 / 1.5);
  EXPECT_NEAR(s.derived.restitution, 0.988, 5e-4);
  EXPECT_EQ(s.run.integrator, Integrator::SemiImplicitEuler);
  EXPECT_NEAR(s.derived.period, 5.48, 0.02); // T = 1/ε̇, the paper's "T = 5.48"
}

TEST(Scene, AppendixLatticeRadiusGivesTheFormulasCount) {
  // 2π(a + d/2)/l = 41.9 → 41 per layer: 41 × 192 = 7872, not the quoted 9984.
  const Scene s = load_scene_string("[tube]\nlattice_radius = 2.0\n");
  EXPECT_EQ(s.derived.per_layer, 41);
  EXPECT_EQ(s.derived.N_wall, 7872);
}

TEST(Scene, NGivenDirectlyOverridesDensity) {
  const Scene s = load_scene_string("[control]\nN = 600\n");
  EXPECT_EQ(s.derived.N, 600);
  EXPECT_NEAR(s.derived.rho_bar, 600 / (6 * 1.5 * 1.5 * 50.0), 1e-15);
}

TEST(Scene, OverridesKeepTheirTypes) {
  const Scene s = paper_scene({"control.w=2.2", "run.steps=123", "run.initial=comoving",
                               "run.integrator=velocity_verlet", "output.wall_frames=false"});
  EXPECT_DOUBLE_EQ(s.control.w, 2.2);
  EXPECT_NEAR(s.derived.b, 0.4, 1e-15);
  EXPECT_EQ(s.run.steps, 123);
  EXPECT_EQ(s.run.initial, InitialCondition::Comoving);
  EXPECT_EQ(s.run.integrator, Integrator::VelocityVerlet);
  EXPECT_FALSE(s.output.wall_frames);
}

TEST(Scene, BadInputNamesKeyValueAndRange) {
  EXPECT_NE(error_of("[control]\nw = 0.0\n").find("control.w = 0: expected 0 < w < 2a = 3"),
            std::string::npos)
      << error_of("[control]\nw = 0.0\n");
  EXPECT_NE(error_of("[control]\nw = 3.0\n").find("control.w = 3"), std::string::npos);
  EXPECT_NE(error_of("[control]\nN = -5\n").find("control.N = -5"), std::string::npos);
  EXPECT_NE(error_of("[control]\nN = 100000\n").find("control.N = 100000: expected 1 <= N <= 675"),
            std::string::npos)
      << error_of("[control]\nN = 100000\n");
  EXPECT_NE(error_of("[control]\nwidth = 2.0\n").find("unknown key 'control.width'"),
            std::string::npos);
  EXPECT_NE(error_of("[camera]\nx = 1\n").find("unknown key 'camera.x'"), std::string::npos);
  EXPECT_NE(error_of("[run]\ninitial = \"moving\"\n")
                .find("run.initial = \"moving\": expected \"rest\" or \"comoving\""),
            std::string::npos);
  EXPECT_NE(error_of("[run]\nsteps = \"many\"\n").find("run.steps = \"many\": expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of("[run\n").find("not valid TOML"), std::string::npos);
  EXPECT_NE(error_of("", {"nokey"}).find("expected section.key=value"), std::string::npos);
  EXPECT_NE(error_of("", {"run.bogus=1"}).find("unknown key"), std::string::npos);
}

TEST(Scene, TimeStepBeyondTheStabilityBoundIsRejected) {
  const Scene s = paper_scene();
  EXPECT_GT(s.derived.dt_stable, s.run.dt); // the paper's step is well inside
  const std::string message = error_of("[run]\ndt = 1.0\n");
  EXPECT_NE(message.find("run.dt = 1: expected 0 < dt < "), std::string::npos) << message;
  EXPECT_NE(message.find("stiffest contact"), std::string::npos);
  // The bound is below the free pair's 2/ω = √2, since the wall is stiffer.
  EXPECT_LT(s.derived.dt_stable, std::sqrt(2.0));
}

TEST(Scene, ResolvedListsEveryKeyInStableOrder) {
  const auto r = paper_scene().resolved();
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r.front().first, "tube.a");
  bool has_w = false;
  for (const auto& [k, v] : r)
    if (k == "control.w") has_w = (v == "2.0"); // a TOML float, written as one
  EXPECT_TRUE(has_w);
}

TEST(Scene, NonAsciiOnlyInComments) {
  // Allowed in comments (toml++ is handed spaces in their place)...
  EXPECT_NO_THROW(load_scene_string("# Ωmega comment\n[run]\ninitial = \"rest\" # é\n"));
  // ...and a clear error anywhere else, strings included (never undefined behaviour inside
  // Debian's toml++ 3.3.0, which the fuzzers reached through strings, escapes and stray quotes).
  EXPECT_NE(error_of("[run]\nsteps\u00a0= 5\n")
                .find("test.toml:2: a non-ASCII character outside a comment"),
            std::string::npos)
      << error_of("[run]\nsteps\u00a0= 5\n");
  EXPECT_NE(error_of("[r\u0400un]\n").find("non-ASCII"), std::string::npos);
  EXPECT_NE(error_of("[run]\ninitial = \"rest\\\" \u00e9\"\n")
                .find("test.toml:2: a non-ASCII character in a string"),
            std::string::npos)
      << error_of("[run]\ninitial = \"rest\\\" \u00e9\"\n");
  EXPECT_NE(error_of("[run]\ninitial = 2\"x\u00e9\"\n").find("non-ASCII"),
            std::string::npos); // a stray quote
}

TEST(Scene, ASceneMustBeANonEmptyRegularFile) {
  // A directory, /dev/null or an empty file read as "" and ran the built-in defaults.
  const std::string empty = ::testing::TempDir() + "perigran-empty-scene.toml";
  { std::ofstream(empty).flush(); }
  // Only comments and blank lines set nothing either.
  const std::string comments = ::testing::TempDir() + "perigran-comments-scene.toml";
  { std::ofstream(comments) << "# w = 2.0 was meant\n\n   # [control]\n"; }
  for (const auto& [path, what] : std::vector<std::pair<std::string, std::string>>{
           {::testing::TempDir(), "is a directory"},
           {"/dev/null", "not a regular file"},
           {empty, "is empty"},
           {comments, "sets no keys (only comments or blank lines)"},
           {"/nonexistent/scene.toml", "no such scene file"}}) {
    try {
      load_scene_file(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

TEST(Scene, TheTubeHoldsAWholeNumberOfWavelengths) {
  // With L/λ not an integer the wave r(t; z) jumps at the periodic seam.
  const std::string message = error_of("", {"tube.length=7"});
  EXPECT_NE(message.find("tube.length = 7"), std::string::npos) << message;
  EXPECT_NE(message.find("tube.wavelength = 10"), std::string::npos) << message;
  EXPECT_NE(error_of("", {"tube.length=55", "tube.wavelength=10"}).find("L/λ = 5.5"),
            std::string::npos);
  EXPECT_NO_THROW(
      load_scene_string("", {"tube.length=30", "tube.wavelength=7.5"}, "ok")); // 4 waves
}

namespace {
// Splits a table cell at ", " and " / " outside brackets: "1.5, 50, 10", "0.296 / –", "[0, 0, 0]".
std::vector<std::string> cell_items(const std::string& cell) {
  std::vector<std::string> items;
  std::string current;
  int depth = 0;
  for (std::size_t i = 0; i < cell.size(); ++i) {
    const char c = cell[i];
    depth += c == '[' ? 1 : c == ']' ? -1 : 0;
    const bool comma = depth == 0 && c == ',' && i + 1 < cell.size() && cell[i + 1] == ' ';
    const bool slash = depth == 0 && c == '/' && i > 0 && cell[i - 1] == ' ' &&
                       i + 1 < cell.size() && cell[i + 1] == ' ';
    if (comma || slash) {
      items.push_back(current);
      current.clear();
      ++i;
      continue;
    }
    current += c;
  }
  items.push_back(current);
  for (auto& item : items) {
    std::string t;
    for (char c : item)
      if (c != '`') t += c;
    while (!t.empty() && t.front() == ' ')
      t.erase(t.begin());
    while (!t.empty() && t.back() == ' ')
      t.pop_back();
    item = t;
  }
  return items;
}

bool same_value(const std::string& readme, const std::string& code) {
  auto numbers = [](std::string text, std::vector<double>& out) {
    for (char& c : text)
      if (c == '[' || c == ']' || c == ',') c = ' ';
    std::istringstream in(text);
    std::string word;
    while (in >> word) {
      try {
        std::size_t used = 0;
        out.push_back(std::stod(word, &used));
        if (used != word.size()) return false;
      } catch (const std::exception&) {
        return false;
      }
    }
    return !out.empty();
  };
  std::vector<double> a, b;
  if (numbers(readme, a) && numbers(code, b)) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::abs(a[i] - b[i]) > 1e-12 * std::max(1.0, std::abs(b[i]))) return false;
    return true;
  }
  return readme == code;
}
} // namespace

TEST(Scene, TheKeyTableOfTheDocsMatchesTheBuiltInDefaults) {
  std::ifstream in(std::string(PERIGRAN_SOURCE_DIR) + "/docs/scene-keys.md");
  ASSERT_TRUE(in) << "docs/scene-keys.md";
  const Scene defaults = load_scene_string("", {}, "defaults");
  const auto resolved = defaults.resolved();
  std::map<std::string, std::string> code(resolved.begin(), resolved.end());
  std::string line;
  bool in_table = false;
  int checked = 0;
  std::set<std::string> listed;
  while (std::getline(in, line)) {
    if (line.rfind("| key | default | meaning |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.empty() || line[0] != '|') break;
    if (line.rfind("|---", 0) == 0) continue;
    const auto second = line.find('|', 1), third = line.find('|', second + 1);
    const auto keys = cell_items(line.substr(1, second - 1));
    const auto values = cell_items(line.substr(second + 1, third - second - 1));
    ASSERT_EQ(keys.size(), values.size()) << line;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      listed.insert(keys[i]);
      ASSERT_TRUE(code.count(keys[i]))
          << "docs/scene-keys.md lists " << keys[i] << ", which is not a scene key";
      if (values[i] == "–") continue; // no default (e.g. control.N: derived from the density)
      EXPECT_TRUE(same_value(values[i], code[keys[i]]))
          << keys[i] << ": docs/scene-keys.md says " << values[i] << ", the code's default is "
          << code[keys[i]];
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
  for (const auto& [key, value] : resolved) // the page says the table lists every key
    EXPECT_TRUE(listed.count(key))
        << key << " is a scene key missing from docs/scene-keys.md's table";
}

// The paper as simulated (docs/paper-notes.md §12) is the paper's scene with one change.
TEST(Scene, PaperAsSimulatedDiffersFromThePaperOnlyInTheDashpot) {
  const std::string dir = std::string(PERIGRAN_SOURCE_DIR) + "/examples/scenes/";
  const auto printed = load_scene_file(dir + "paper.toml").resolved();
  const auto simulated = load_scene_file(dir + "paper_as_simulated.toml").resolved();
  ASSERT_EQ(printed.size(), simulated.size());
  std::vector<std::string> differing;
  for (std::size_t i = 0; i < printed.size(); ++i)
    if (printed[i] != simulated[i]) differing.push_back(printed[i].first);
  EXPECT_EQ(differing, std::vector<std::string>{"contact.eta"});
  EXPECT_DOUBLE_EQ(load_scene_file(dir + "paper_as_simulated.toml").contact.eta,
                   10 * load_scene_file(dir + "paper.toml").contact.eta);
}

// Spaces around the key and the value of a --set are the shell's: "control.w = 2.2" is control.w.
TEST(Scene, ASetWithSpacesAroundTheEqualsSignReadsTheKey) {
  const Scene spaced = load_scene_string("", {"control.w = 2.2", " run.initial =  comoving "});
  EXPECT_EQ(spaced.control.w, 2.2);
  EXPECT_EQ(spaced.resolved(),
            load_scene_string("", {"control.w=2.2", "run.initial=comoving"}).resolved());
}
