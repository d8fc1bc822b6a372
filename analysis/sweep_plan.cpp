#include "analysis/sweep_plan.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <toml++/toml.h>

#include "sim/scene/scene.h"

namespace perigran::analysis {

namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SweepError(path + ": cannot open the " + std::string(what));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A TOML scalar as the text of an override value (strings bare, as `--set` takes them).
std::string scalar_text(const toml::node& node, const std::string& where) {
  if (auto s = node.value<std::string>(); s && node.is_string()) return *s;
  if (node.is_integer()) return std::to_string(*node.value<std::int64_t>());
  if (node.is_floating_point()) {
    // Shortest text that reads back as the same double (2.8, not 2.7999999999999998).
    char buffer[64];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, *node.value<double>()).ptr;
    std::string text(buffer, end);
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0"; // keep it a float in TOML
    return text;
  }
  if (node.is_boolean()) return *node.value<bool>() ? "true" : "false";
  throw SweepError(where + ": expected a number, a string or a boolean");
}

} // namespace

namespace {
// The --set overrides as the scene sees them: the last value of each key, keys in order (so that
// the same settings given in another order are the same plan).
std::vector<std::string> settings_of(const std::vector<std::string>& fixed) {
  std::map<std::string, std::string> last;
  for (const auto& o : fixed)
    last[o.substr(0, o.find('='))] = o;
  std::vector<std::string> out;
  for (const auto& [key, o] : last)
    out.push_back(o);
  return out;
}

std::string fingerprint_of(const SweepPlan& plan, const std::vector<std::string>& fixed) {
  std::ostringstream text;
  text << read_text(plan.scene_path, "scene file") << "\n--\n";
  for (const auto& o : fixed)
    text << "set " << o << "\n";
  for (const auto& k : plan.grid_keys)
    text << "key " << k << "\n";
  for (const auto& p : plan.points) {
    text << "point";
    for (const auto& v : p)
      text << " " << v;
    text << "\n";
  }
  text << "runs " << plan.runs << "\nseed " << plan.base_seed << "\n";
  if (plan.exclude_guard_stops) text << "guard_stops exclude\n"; // absent: the plans made before it
  return fnv1a_hex(text.str());
}
} // namespace

std::string plan_fingerprint(const SweepPlan& plan) {
  return fingerprint_of(plan, settings_of(plan.fixed));
}

std::string plan_fingerprint_as_given(const SweepPlan& plan) {
  return fingerprint_of(plan, plan.fixed);
}

namespace {

void fill_fingerprint(SweepPlan& plan) {
  plan.fingerprint = plan_fingerprint(plan);
}

void check_and_seed(SweepPlan& plan, const std::string& source) {
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    try {
      std::vector<std::string> o = plan.overrides(p, 0);
      o.pop_back(); // the seed override, which needs the base seed we are about to read
      const Scene scene = load_scene_file(plan.scene_path, o);
      if (p == 0) plan.base_seed = scene.run.seed;
      // Found now, not after every run has been paid for: the summary is built on J/J̃(t).
      if (scene.output.timeseries_every == 0)
        throw SceneError("output.timeseries_every = 0: an ensemble needs each run's time series "
                         "(J/J~ over time); give a number of steps >= 1");
    } catch (const SceneError& e) {
      std::string where = source;
      if (!plan.grid_keys.empty()) {
        where += ", point " + std::to_string(p) + " (";
        for (std::size_t j = 0; j < plan.grid_keys.size(); ++j)
          where += (j ? ", " : "") + plan.grid_keys[j] + " = " + plan.points[p][j];
        where += ")";
      }
      throw SweepError(where + ": " + e.what());
    }
  }
  fill_fingerprint(plan);
}

} // namespace

std::vector<std::string> SweepPlan::overrides(std::size_t point, int run) const {
  // Frames are off unless the sweep asks for them: a sweep's runs are for statistics.
  std::vector<std::string> o = {"output.frame_every=0", "output.frames_per_period=0"};
  o.insert(o.end(), fixed.begin(), fixed.end());
  for (std::size_t j = 0; j < grid_keys.size(); ++j)
    o.push_back(grid_keys[j] + "=" + points.at(point)[j]);
  o.push_back("run.seed=" + std::to_string(base_seed + static_cast<std::uint64_t>(run)));
  return o;
}

bool SweepPlan::frames_requested() const {
  // The last assignment wins, as when the overrides are applied.
  for (const char* key : {"output.frame_every=", "output.frames_per_period="})
    for (auto o = fixed.rbegin(); o != fixed.rend(); ++o)
      if (o->rfind(key, 0) == 0) {
        if (*o != std::string(key) + "0") return true;
        break;
      }
  return false;
}

RunJob SweepPlan::job(const std::string& out_dir, std::size_t unit) const {
  return {scene_path, overrides(point_of(unit), run_of(unit)),
          run_directory(out_dir, point_of(unit), run_of(unit)), exclude_guard_stops};
}

std::string SweepPlan::point_directory(const std::string& out_dir, std::size_t point) {
  char name[32];
  std::snprintf(name, sizeof name, "p%04zu", point);
  return (fs::path(out_dir) / "points" / name).string();
}

std::string SweepPlan::run_directory(const std::string& out_dir, std::size_t point, int run) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%03d", run);
  return (fs::path(point_directory(out_dir, point)) / name).string();
}

std::int64_t parse_integer(const std::string& text, const std::string& what, std::int64_t lo,
                           std::int64_t hi) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < lo ||
      value > hi)
    throw SweepError(what + " = \"" + text + "\", expected a whole number in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return value;
}

SweepPlan load_sweep_file(const std::string& path, const std::vector<std::string>& extra) {
  toml::table root;
  std::string text;
  try {
    text = check_toml_text(read_text(path, "sweep file"), path);
  } catch (const SceneError& e) {
    throw SweepError(e.what());
  }
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << path << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": not valid TOML: " << e.description();
    throw SweepError(msg.str());
  }
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (k != "scene" && k != "grid" && k != "ensemble" && k != "set")
      throw SweepError(path + ": unknown key " + k +
                       " (expected scene, [grid] or [[grid]], [ensemble], [set])");
  }
  SweepPlan plan;
  const auto scene = root["scene"].value<std::string>();
  if (!scene)
    throw SweepError(path + ": scene: expected the path of the base scene file, as a string");
  fs::path scene_path = *scene;
  if (scene_path.is_relative())
    scene_path = fs::absolute(fs::path(path)).parent_path() / scene_path;
  plan.scene_path = scene_path.lexically_normal().string();
  if (!fs::exists(plan.scene_path))
    throw SweepError(path + ": scene = \"" + *scene + "\": no such file (" + plan.scene_path + ")");

  if (const auto* set = root["set"].as_table())
    for (const auto& [key, node] : *set)
      plan.fixed.push_back(std::string(key.str()) + "=" +
                           scalar_text(node, path + ": [set] " + std::string(key.str())));
  plan.fixed.insert(plan.fixed.end(), extra.begin(), extra.end());

  if (const auto* ensemble = root["ensemble"].as_table()) {
    for (const auto& [key, node] : *ensemble)
      if (key.str() != "runs" && key.str() != "guard_stops")
        throw SweepError(path + ": [ensemble] " + std::string(key.str()) +
                         ": unknown key (expected runs or guard_stops)");
    if (const auto* node = ensemble->get("guard_stops")) {
      const auto value = node->value<std::string>();
      if (!value || (*value != "fail" && *value != "exclude"))
        throw SweepError(path + ": [ensemble] guard_stops = " + scalar_text(*node, path) +
                         ": expected \"fail\" or \"exclude\"");
      plan.exclude_guard_stops = *value == "exclude";
    }
    const auto runs = (*ensemble)["runs"].value<std::int64_t>();
    if (!runs || *runs < 1 || *runs > 100000)
      throw SweepError(path + ": [ensemble] runs = " +
                       ((*ensemble)["runs"] ? scalar_text(*(*ensemble)["runs"].node(), path)
                                            : std::string("(missing)")) +
                       ": expected an integer from 1 to 100000");
    plan.runs = static_cast<int>(*runs);
  }

  // One block of the grid: the Cartesian product of its keys' values, the last key varying
  // fastest, keys in the order written (toml++ keeps no order, so they are sorted by position).
  auto expand = [&](const toml::table& grid, const std::string& where_block,
                    std::vector<std::string>& keys) {
    std::vector<std::pair<toml::source_position, std::string>> order;
    for (const auto& [key, node] : grid)
      order.emplace_back(key.source().begin, std::string(key.str()));
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
      return a.first.line != b.first.line ? a.first.line < b.first.line
                                          : a.first.column < b.first.column;
    });
    std::vector<std::vector<std::string>> points = {{}};
    for (const auto& [position, key] : order) {
      const toml::node& node = *grid[key].node();
      std::vector<std::string> values;
      const std::string where = path + ": " + where_block + " \"" + key + "\"";
      if (const auto* table = node.as_table()) {
        // `control.w = [...]` unquoted: TOML reads a table "control" holding "w".
        std::string inner = table->empty() ? "key" : std::string(table->begin()->first.str());
        throw SweepError(path + ": " + where_block + " " + key + "." + inner +
                         ": a key with a dot must be quoted there (\"" + key + "." + inner +
                         "\" = [...]), or TOML reads it as a table \"" + key + "\"");
      }
      if (const auto* list = node.as_array()) {
        for (const auto& v : *list) {
          values.push_back(scalar_text(v, where));
          // The same value twice would run the same point twice.
          if (std::find(values.begin(), values.end() - 1, values.back()) != values.end() - 1)
            throw SweepError(where + ": " + values.back() +
                             " is listed twice (each value makes a point; give it once)");
        }
        if (values.empty()) throw SweepError(where + " = []: expected at least one value");
      } else {
        values.push_back(scalar_text(node, where));
      }
      keys.push_back(key);
      std::vector<std::vector<std::string>> next;
      for (const auto& p : points)
        for (const auto& v : values) {
          auto q = p;
          q.push_back(v);
          next.push_back(q);
        }
      points = std::move(next);
    }
    return points;
  };
  if (const auto* grid = root["grid"].as_table()) {
    plan.points = expand(*grid, "[grid]", plan.grid_keys);
  } else if (const auto* blocks = root["grid"].as_array()) {
    // [[grid]] blocks: the sweep is the union of their products (e.g. other widths and run
    // lengths per strain rate); every block names the same keys in the same order.
    plan.points.clear();
    for (std::size_t b = 0; b < blocks->size(); ++b) {
      const auto* block = (*blocks)[b].as_table();
      const std::string where = "[[grid]] block " + std::to_string(b + 1);
      if (!block) throw SweepError(path + ": " + where + ": expected a table");
      std::vector<std::string> keys;
      const auto points = expand(*block, where, keys);
      if (b == 0)
        plan.grid_keys = keys;
      else if (keys != plan.grid_keys) {
        std::string expected, got;
        for (const auto& k : plan.grid_keys)
          expected += (expected.empty() ? "" : ", ") + k;
        for (const auto& k : keys)
          got += (got.empty() ? "" : ", ") + k;
        throw SweepError(path + ": " + where + " has the keys " + got + ", but block 1 has " +
                         expected +
                         " (every [[grid]] block names the same keys in the same order)");
      }
      plan.points.insert(plan.points.end(), points.begin(), points.end());
    }
    if (plan.points.empty())
      throw SweepError(path + ": grid = []: expected at least one [[grid]] block");
  } else {
    plan.points = {{}};
  }
  // The grid's values are applied after [set] and --set, so a fixed value for a grid key would be
  // silently replaced at every point.
  for (std::size_t i = 0; i < plan.fixed.size(); ++i) {
    const std::string key = plan.fixed[i].substr(0, plan.fixed[i].find('='));
    if (std::find(plan.grid_keys.begin(), plan.grid_keys.end(), key) != plan.grid_keys.end())
      throw SweepError(path + ": " + (i < plan.fixed.size() - extra.size() ? "[set] " : "--set ") +
                       plan.fixed[i] + ": " + key +
                       " is a grid key of this sweep, whose values would replace it at every "
                       "point; change the grid instead");
  }
  check_and_seed(plan, path);
  return plan;
}

SweepPlan ensemble_plan(const std::string& scene_path, int runs,
                        const std::vector<std::string>& extra, bool exclude_guard_stops) {
  if (runs < 1) throw SweepError("--runs " + std::to_string(runs) + ": expected an integer >= 1");
  SweepPlan plan;
  plan.scene_path = fs::absolute(scene_path).lexically_normal().string();
  if (!fs::exists(plan.scene_path)) throw SweepError(scene_path + ": cannot open the scene file");
  plan.fixed = extra;
  plan.points = {{}};
  plan.runs = runs;
  plan.exclude_guard_stops = exclude_guard_stops;
  check_and_seed(plan, scene_path);
  return plan;
}

void write_plan_file(const std::string& path, const SweepPlan& plan) {
  // One item per line; values never contain newlines (they are TOML scalars).
  std::ofstream out(path + ".tmp");
  out << "perigran-sweep-plan 1\n"
      << "fingerprint " << plan.fingerprint << "\n"
      << "scene " << plan.scene_path << "\n"
      << "runs " << plan.runs << "\n"
      << "base_seed " << plan.base_seed << "\n";
  if (plan.exclude_guard_stops) out << "guard_stops exclude\n";
  for (const auto& o : plan.fixed)
    out << "set " << o << "\n";
  for (const auto& k : plan.grid_keys)
    out << "key " << k << "\n";
  for (const auto& p : plan.points) {
    out << "point " << p.size() << "\n";
    for (const auto& v : p)
      out << "value " << v << "\n";
  }
  out.close();
  fs::rename(path + ".tmp", path);
}

SweepPlan read_plan_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SweepError(path + ": cannot open (is this a sweep directory?)");
  SweepPlan plan;
  plan.points.clear();
  std::string line;
  std::getline(in, line);
  if (line != "perigran-sweep-plan 1")
    throw SweepError(path + ": not a perigran sweep plan (first line \"" + line + "\")");
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    const std::string tag = line.substr(0, space),
                      value = space == std::string::npos ? "" : line.substr(space + 1);
    if (tag == "fingerprint")
      plan.fingerprint = value;
    else if (tag == "scene")
      plan.scene_path = value;
    else if (tag == "runs")
      plan.runs = static_cast<int>(parse_integer(value, path + ": runs", 1, 1000000));
    else if (tag == "base_seed")
      plan.base_seed =
          static_cast<std::uint64_t>(parse_integer(value, path + ": base_seed", 0, INT64_MAX));
    else if (tag == "guard_stops" && (value == "exclude" || value == "fail"))
      plan.exclude_guard_stops = value == "exclude";
    else if (tag == "set")
      plan.fixed.push_back(value);
    else if (tag == "key")
      plan.grid_keys.push_back(value);
    else if (tag == "point")
      plan.points.emplace_back();
    else if (tag == "value" && !plan.points.empty())
      plan.points.back().push_back(value);
    else
      throw SweepError(path + ": unexpected line \"" + line + "\"");
  }
  return plan;
}

std::pair<int, int> parse_shard(const std::string& text) {
  int i = -1, n = -1;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 0 || i >= n)
    throw SweepError("--shard " + text + ": expected i/n with 0 <= i < n (e.g. 0/4)");
  return {i, n};
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text)
    h = (h ^ c) * 1099511628211ull;
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

} // namespace perigran::analysis
