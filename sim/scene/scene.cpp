#include "sim/scene/scene.h"

#include "sim/scene/nearest_name.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <toml++/toml.h>

namespace perigran {

const char* to_string(Integrator i) {
  return kIntegratorNames[static_cast<int>(i)];
}

const char* to_string(InitialCondition c) {
  return kInitialConditionNames[static_cast<int>(c)];
}

const char* to_string(WallDamping w) {
  return kWallDampingNames[static_cast<int>(w)];
}

const char* to_string(StopWhen w) {
  return kStopWhenNames[static_cast<int>(w)];
}

const char* to_string(WallModel w) {
  return kWallModelNames[static_cast<int>(w)];
}

const char* to_string(ContactLawKind law) {
  return kContactLawNames[static_cast<int>(law)];
}

const char* to_string(SizeDistribution d) {
  return kSizeDistributionNames[static_cast<int>(d)];
}

namespace {

std::string describe(const toml::node& node) {
  std::ostringstream out;
  if (auto s = node.as_string())
    out << '"' << s->get() << '"';
  else if (node.as_table())
    out << "a table";
  else if (node.as_array())
    out << "an array";
  else
    node.visit([&](auto&& v) { out << v; });
  return out.str();
}

[[noreturn]] void fail(const std::string& key, const toml::node& node,
                       const std::string& expected) {
  throw SceneError(key + " = " + describe(node) + ": expected " + expected);
}

double as_double(const std::string& key, const toml::node& node) {
  if (auto v = node.value<double>()) return *v; // integers convert too
  fail(key, node, "a number");
}

std::int64_t as_int(const std::string& key, const toml::node& node) {
  if (node.is_integer()) return *node.value<std::int64_t>();
  if (auto d = node.as_floating_point()) {
    const double v = d->get();
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 9.0e15)
      return static_cast<std::int64_t>(v);
  }
  fail(key, node, "an integer");
}

std::string as_string(const std::string& key, const toml::node& node) {
  if (auto s = node.value<std::string>()) return *s;
  fail(key, node, "a string");
}

bool as_bool(const std::string& key, const toml::node& node) {
  if (node.is_boolean()) return *node.value<bool>(); // not 1 or "yes": toml++ converts those
  fail(key, node, "true or false");
}

// One entry per accepted key: how to read it into the Scene and how to print it back.
struct KeyBinding {
  std::string key;
  std::function<void(Scene&, const toml::node&)> read;
  std::function<std::string(const Scene&)> print;
};

// A TOML float that reads back to the same double: the shortest round-trip digits (to_chars),
// always with a '.' or an exponent so that TOML does not read an integer (−0.0 stays "-0.0",
// which would otherwise print as "-0" and load as the integer 0).
std::string fmt(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  std::string text(buffer, end);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

// A number in a message: whole values as integers ("N = 100000", "2a = 3"), others in their
// shortest round-trip form ("dt = 0.0548", not 0.054800000000000001).
std::string show(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15 &&
      !(v == 0 && std::signbit(v))) {
    char buffer[64];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed).ptr;
    return std::string(buffer, end);
  }
  return fmt(v);
}

template <class Get> KeyBinding real(const std::string& key, Get get) {
  return {key, [key, get](Scene& s, const toml::node& n) { get(s) = as_double(key, n); },
          [get](const Scene& s) { return fmt(get(s)); }};
}
template <class Get> KeyBinding boolean(const std::string& key, Get get) {
  return {key, [key, get](Scene& s, const toml::node& n) { get(s) = as_bool(key, n); },
          [get](const Scene& s) { return std::string(get(s) ? "true" : "false"); }};
}
// A key whose value is one of names (in the enum's order); hint: what the refusal expects.
template <class Enum, std::size_t Count, class Get>
KeyBinding choice(const std::string& key, const char* const (&names)[Count], std::string hint,
                  Get get) {
  return {key,
          [key, &names, hint, get](Scene& s, const toml::node& n) {
            const auto v = as_string(key, n);
            const auto* found = std::find(std::begin(names), std::end(names), v);
            if (found == std::end(names)) fail(key, n, hint);
            get(s) = static_cast<Enum>(found - std::begin(names));
          },
          [get](const Scene& s) { return std::string(to_string(get(s))); }};
}
// The same, expecting "\"a\", \"b\" or \"c\"".
template <class Enum, std::size_t Count, class Get>
KeyBinding choice(const std::string& key, const char* const (&names)[Count], Get get) {
  std::string hint;
  for (std::size_t k = 0; k < Count; ++k)
    hint += std::string(k == 0 ? "" : k + 1 == Count ? " or " : ", ") + "\"" + names[k] + "\"";
  return choice<Enum>(key, names, hint, get);
}
template <class Get> KeyBinding integer(const std::string& key, Get get) {
  return {key,
          [key, get](Scene& s, const toml::node& n) {
            get(s) = static_cast<std::remove_reference_t<decltype(get(s))>>(as_int(key, n));
          },
          [get](const Scene& s) { return std::to_string(get(s)); }};
}

const std::vector<KeyBinding>& bindings() {
  static const std::vector<KeyBinding> all = [] {
    std::vector<KeyBinding> b;
    b.push_back(real(
        "tube.a", [](auto& s) -> auto& { return s.tube.a; }));
    b.push_back(real(
        "tube.length", [](auto& s) -> auto& { return s.tube.length; }));
    b.push_back(real(
        "tube.wavelength", [](auto& s) -> auto& { return s.tube.wavelength; }));
    b.push_back(real(
        "tube.lattice_constant", [](auto& s) -> auto& { return s.tube.lattice_constant; }));
    b.push_back(real(
        "tube.lattice_radius", [](auto& s) -> auto& { return s.tube.lattice_radius; }));
    b.push_back(real(
        "tube.wall_diameter", [](auto& s) -> auto& { return s.tube.wall_diameter; }));
    b.push_back(real(
        "particles.diameter", [](auto& s) -> auto& { return s.particles.diameter; }));
    b.push_back(real(
        "particles.mass", [](auto& s) -> auto& { return s.particles.mass; }));
    b.push_back(choice<SizeDistribution>(
        "particles.distribution", kSizeDistributionNames,
        [](auto& s) -> auto& { return s.particles.distribution; }));
    b.push_back(real(
        "particles.diameter_min", [](auto& s) -> auto& { return s.particles.diameter_min; }));
    b.push_back(real(
        "particles.diameter_max", [](auto& s) -> auto& { return s.particles.diameter_max; }));
    b.push_back(choice<ContactLawKind>(
        "contact.law", kContactLawNames, kContactLawHint,
        [](auto& s) -> auto& { return s.contact.law; }));
    b.push_back(real(
        "contact.k", [](auto& s) -> auto& { return s.contact.k; }));
    b.push_back(real(
        "contact.eta", [](auto& s) -> auto& { return s.contact.eta; }));
    b.push_back(choice<WallDamping>(
        "contact.wall_damping", kWallDampingNames,
        [](auto& s) -> auto& { return s.contact.wall_damping; }));
    b.push_back(real(
        "contact.mu", [](auto& s) -> auto& { return s.contact.mu; }));
    b.push_back(real(
        "contact.k_t", [](auto& s) -> auto& { return s.contact.k_t; }));
    b.push_back(real(
        "contact.eta_t", [](auto& s) -> auto& { return s.contact.eta_t; }));
    b.push_back(choice<WallModel>(
        "effects.wall", kWallModelNames, kWallModelHint,
        [](auto& s) -> auto& { return s.effects.wall; }));
    b.push_back({"effects.gravity",
                 [](Scene& s, const toml::node& n) {
                   const auto* a = n.as_array();
                   if (!a || a->size() != 3)
                     fail("effects.gravity", n, "an array of 3 numbers [gx, gy, gz]");
                   for (std::size_t k = 0; k < 3; ++k) {
                     const auto v = (*a)[k].value<double>();
                     if (!v || !std::isfinite(*v))
                       fail("effects.gravity", n, "an array of 3 finite numbers");
                     s.effects.gravity[k] = *v;
                   }
                 },
                 [](const Scene& s) {
                   // Appended in place: GCC 12 misreads "[" + a temporary as an overlapping
                   // copy (-Wrestrict, its bug 105329).
                   std::string out = "[";
                   for (int k = 0; k < 3; ++k)
                     out += fmt(s.effects.gravity[k]) + (k < 2 ? ", " : "]");
                   return out;
                 }});
    b.push_back(boolean(
        "effects.friction", [](auto& s) -> auto& { return s.effects.friction; }));
    b.push_back(real(
        "guards.max_overlap", [](auto& s) -> auto& { return s.guards.max_overlap; }));
    b.push_back(boolean(
        "guards.stop_on_escape", [](auto& s) -> auto& { return s.guards.stop_on_escape; }));
    b.push_back(integer(
        "guards.escape_check_every", [](auto& s) -> auto& { return s.guards.escape_check_every; }));
    b.push_back(real(
        "control.w", [](auto& s) -> auto& { return s.control.w; }));
    b.push_back(real(
        "control.strain_rate", [](auto& s) -> auto& { return s.control.strain_rate; }));
    b.push_back(real(
        "control.density", [](auto& s) -> auto& { return s.control.density; }));
    b.push_back(integer(
        "control.N", [](auto& s) -> auto& { return s.control.N; }));
    b.push_back(integer(
        "run.steps", [](auto& s) -> auto& { return s.run.steps; }));
    b.push_back(real(
        "run.dt", [](auto& s) -> auto& { return s.run.dt; }));
    b.push_back({"run.seed",
                 [](Scene& s, const toml::node& n) {
                   const auto v = as_int("run.seed", n);
                   if (v < 0) fail("run.seed", n, "an integer >= 0");
                   s.run.seed = static_cast<std::uint64_t>(v);
                 },
                 [](const Scene& s) { return std::to_string(s.run.seed); }});
    b.push_back(choice<InitialCondition>(
        "run.initial", kInitialConditionNames, [](auto& s) -> auto& { return s.run.initial; }));
    b.push_back(choice<Integrator>(
        "run.integrator", kIntegratorNames, [](auto& s) -> auto& { return s.run.integrator; }));
    b.push_back(choice<StopWhen>(
        "run.stop_when", kStopWhenNames, [](auto& s) -> auto& { return s.run.stop_when; }));
    b.push_back(real(
        "run.stop_hold_periods", [](auto& s) -> auto& { return s.run.stop_hold_periods; }));
    b.push_back(real(
        "run.jammed_level", [](auto& s) -> auto& { return s.run.jammed_level; }));
    b.push_back(integer(
        "setup.relax_iterations", [](auto& s) -> auto& { return s.setup.relax_iterations; }));
    b.push_back(real(
        "setup.relax_tolerance", [](auto& s) -> auto& { return s.setup.relax_tolerance; }));
    b.push_back(integer(
        "output.timeseries_every", [](auto& s) -> auto& { return s.output.timeseries_every; }));
    b.push_back(integer(
        "output.frame_every", [](auto& s) -> auto& { return s.output.frame_every; }));
    b.push_back(integer(
        "output.frames_per_period", [](auto& s) -> auto& { return s.output.frames_per_period; }));
    b.push_back(real(
        "output.frames_from", [](auto& s) -> auto& { return s.output.frames_from; }));
    b.push_back(integer(
        "output.fields_every", [](auto& s) -> auto& { return s.output.fields_every; }));
    b.push_back(integer(
        "output.field_bins", [](auto& s) -> auto& { return s.output.field_bins; }));
    b.push_back(boolean(
        "output.compress_fields", [](auto& s) -> auto& { return s.output.compress_fields; }));
    b.push_back(boolean(
        "output.wall_frames", [](auto& s) -> auto& { return s.output.wall_frames; }));
    b.push_back(boolean(
        "output.reuse_wall_frames", [](auto& s) -> auto& { return s.output.reuse_wall_frames; }));
    b.push_back(boolean(
        "output.wall_power", [](auto& s) -> auto& { return s.output.wall_power; }));
    b.push_back(boolean(
        "output.frame_thread", [](auto& s) -> auto& { return s.output.frame_thread; }));
    b.push_back(real(
        "output.flush_seconds", [](auto& s) -> auto& { return s.output.flush_seconds; }));
    b.push_back(integer(
        "output.checkpoint_every", [](auto& s) -> auto& { return s.output.checkpoint_every; }));
    b.push_back(real(
        "output.section_z", [](auto& s) -> auto& { return s.output.section_z; }));
    return b;
  }();
  return all;
}

const KeyBinding* find_binding(const std::string& key) {
  for (const auto& b : bindings())
    if (b.key == key) return &b;
  return nullptr;
}

std::string known_sections() {
  return "tube, particles, contact, effects, guards, control, run, setup, output";
}

// "; did you mean 'control.strain_rate'?" for a key a few edits from a known one, else "".
std::string did_you_mean(const std::string& key) {
  std::vector<std::string> keys;
  for (const auto& b : bindings())
    keys.push_back(b.key);
  const std::string nearest = nearest_name(key, keys, 3);
  return nearest.empty() ? "" : "; did you mean '" + nearest + "'?";
}

// Walks the parsed document; every leaf must be a known "section.key".
void read_table(Scene& scene, const toml::table& root, const std::string& origin) {
  for (const auto& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    const auto* section_table = section_node.as_table();
    if (!section_table)
      throw SceneError(origin + ": top-level key '" + section +
                       "' is not a section; expected one of the sections " + known_sections());
    for (const auto& [key, node] : *section_table) {
      const std::string full = section + "." + std::string(key.str());
      const auto* binding = find_binding(full);
      if (!binding)
        throw SceneError(origin + ": unknown key '" + full + "'" + did_you_mean(full) +
                         " (sections: " + known_sections() +
                         "; docs/scene-keys.md, or perigran run SCENE --print-scene, lists every "
                         "key)");
      binding->read(scene, node);
    }
  }
  const auto* control = root["control"].as_table();
  scene.density_and_N_in_file = control && control->contains("density") && control->contains("N");
}

void apply_override(Scene& scene, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("--set " + assignment + ": expected section.key=value");
  // Spaces around the key and the value are the shell's, not the scene's:
  // --set "control.w = 2.2" is control.w=2.2.
  auto trimmed = [](std::string text) {
    const auto first = text.find_first_not_of(" \t"), last = text.find_last_not_of(" \t");
    return first == std::string::npos ? std::string() : text.substr(first, last - first + 1);
  };
  const std::string key = trimmed(assignment.substr(0, eq));
  const std::string value = trimmed(assignment.substr(eq + 1));
  if (key.empty()) throw SceneError("--set " + assignment + ": expected section.key=value");
  const auto* binding = find_binding(key);
  if (!binding)
    throw SceneError("--set " + key + ": unknown key" + did_you_mean(key) +
                     " (sections: " + known_sections() + ")");
  // The value is read as TOML so that numbers and booleans keep their type; a bare word is a
  // string (so --set run.initial=comoving works without quotes).
  toml::table parsed;
  const std::string ascii = check_toml_text("v = " + value, "--set " + key);
  try {
    parsed = toml::parse(ascii);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  binding->read(scene, *parsed.get("v"));
  // The last word on the number of spheres wins: a density set here replaces the file's N.
  if (key == "control.density") scene.control.N = -1;
  if (key == "control.density" || key == "control.N") scene.density_and_N_in_file = false;
  // Likewise for the two frame schedules: one set here replaces the file's other one.
  // (`--set output.frame_every=0` still means no frames at all; `--set
  // output.frames_per_period=0` only turns that schedule off, and keeps a frame_every.)
  if (key == "output.frame_every") scene.output.frames_per_period = 0, scene.output.frames_from = 0;
  if (key == "output.frames_per_period") {
    if (scene.output.frames_per_period != 0)
      scene.output.frame_every = 0;
    else
      scene.output.frames_from = 0;
  }
}

Scene load(const toml::table& root, const std::vector<std::string>& overrides,
           const std::string& source) {
  Scene scene;
  scene.source = source;
  read_table(scene, root, source);
  for (const auto& o : overrides)
    apply_override(scene, o);
  validate_and_derive(scene);
  return scene;
}

void require(bool ok, const std::string& key, double value, const std::string& expected) {
  if (!ok) throw SceneError(key + " = " + show(value) + ": expected " + expected);
}

} // namespace

// toml++ 3.3.0 (Debian 12's) has two upstream defects reachable from non-ASCII input (an
// assertion in parse_key, and __builtin_unreachable for some code points in
// is_non_ascii_horizontal_whitespace; toml++ issues #190, #295), found by tests/fuzz in scenes and
// sweep files, inside and outside strings, after escapes and stray quotes. So toml++ is only ever
// handed ASCII: non-ASCII characters are kept in comments (replaced by spaces in the text parsed;
// a comment is what follows a # outside a string) and refused everywhere else.
namespace {
bool opens_string(const std::string& text, std::size_t at) {
  std::size_t k = at;
  while (k > 0 && (text[k - 1] == ' ' || text[k - 1] == '\t'))
    --k;
  if (k == 0 || text[k - 1] == '\n' || text[k - 1] == '\r') return true;
  const char before = text[k - 1];
  return before == '=' || before == '[' || before == ',' || before == '{' || before == '.';
}
} // namespace

std::string check_toml_text(const std::string& text, const std::string& source) {
  std::string ascii = text;
  std::size_t line = 1;
  auto refuse = [&](const char* where) {
    throw SceneError(source + ":" + std::to_string(line) + ": a non-ASCII character " + where +
                     " (perigran reads non-ASCII text in comments only)");
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#') {
      for (; i + 1 < text.size() && text[i + 1] != '\n'; ++i)
        if (static_cast<unsigned char>(text[i + 1]) >= 0x80) ascii[i + 1] = ' ';
    } else if ((c == '"' || c == '\'') && opens_string(text, i)) {
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = multi ? std::string(3, c) : std::string(1, c);
      i += close.size();
      for (; i < text.size(); ++i) {
        if (text[i] == '\n') ++line;
        if (static_cast<unsigned char>(text[i]) >= 0x80) refuse("in a string");
        if (c == '"' && text[i] == '\\') {
          ++i; // an escaped character never closes the string
          if (i < text.size() && static_cast<unsigned char>(text[i]) >= 0x80) refuse("in a string");
          continue;
        }
        if (text.compare(i, close.size(), close) == 0) break;
        if (!multi && text[i] == '\n') break; // unterminated: toml++ reports it
      }
      i += close.size() - 1;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      refuse("outside a comment");
    }
  }
  return ascii;
}

namespace {
toml::table parse_scene_text(const std::string& text, const std::string& source_name) {
  const std::string ascii = check_toml_text(text, source_name);
  try {
    return toml::parse(ascii, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
        << ": not valid TOML: " << e.description();
    throw SceneError(msg.str());
  }
}
} // namespace

Scene load_scene_string(const std::string& text, const std::vector<std::string>& overrides,
                        const std::string& source_name) {
  return load(parse_scene_text(text, source_name), overrides, source_name);
}

Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  // A scene is a readable, non-empty regular file: a directory, /dev/null or an empty file would
  // otherwise read as "" and run the built-in defaults without a word.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw SceneError(path + ": no such scene file");
  if (std::filesystem::is_directory(status))
    throw SceneError(path + ": is a directory, not a scene file");
  if (!std::filesystem::is_regular_file(status))
    throw SceneError(path + ": not a regular file (a scene is a TOML file)");
  if (std::filesystem::file_size(path, ec) == 0 && !ec)
    throw SceneError(
        path + ": the scene file is empty (write the keys to change, e.g. [control] w = 2.0)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open the scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const toml::table root = parse_scene_text(buffer.str(), path);
  // Only comments and blank lines: as good as an empty file, and refused like one.
  if (root.empty())
    throw SceneError(path + ": the scene file sets no keys (only comments or blank lines); write "
                            "the keys to change, e.g. [control] w = 2.0");
  return load(root, overrides, path);
}

namespace {

// Each parameter on its own: finite, in range, in the units the model fixes.
void validate_parameters(Scene& s) {
  auto finite_positive = [&](const char* key, double v) {
    require(std::isfinite(v) && v > 0, key, v, "a finite number > 0");
  };
  finite_positive("tube.a", s.tube.a);
  finite_positive("tube.length", s.tube.length);
  finite_positive("tube.wavelength", s.tube.wavelength);
  { // The wave r(t; z) must be periodic over the tube, or it jumps at the periodic seam z = 0 = L.
    const double waves = s.tube.length / s.tube.wavelength;
    if (std::isfinite(waves) &&
        (waves < 1 - 1e-9 || std::abs(waves - std::round(waves)) > 1e-9 * std::max(1.0, waves)))
      throw SceneError(
          "tube.length = " + show(s.tube.length) +
          " and tube.wavelength = " + show(s.tube.wavelength) + ": L/λ = " + show(waves) +
          ", expected a positive whole number (the wave must be periodic over the tube)");
  }
  finite_positive("tube.lattice_constant", s.tube.lattice_constant);
  finite_positive("tube.lattice_radius", s.tube.lattice_radius);
  require(std::isfinite(s.tube.wall_diameter) && s.tube.wall_diameter >= 0.2 &&
              s.tube.wall_diameter <= 2,
          "tube.wall_diameter", s.tube.wall_diameter, "0.2 <= d_w <= 2");
  if (s.tube.wall_diameter != 1.0 && s.effects.wall != WallModel::Lattice)
    throw SceneError("tube.wall_diameter = " + show(s.tube.wall_diameter) +
                     ": wall spheres exist only with effects.wall = \"lattice\"");
  require(s.particles.diameter == 1.0, "particles.diameter", s.particles.diameter,
          "1 (lengths are in units of d)");
  require(s.particles.mass == 1.0, "particles.mass", s.particles.mass,
          "1 (masses are in units of m)");
  if (s.contact.law == ContactLawKind::Linear)
    require(s.contact.k == 1.0, "contact.k", s.contact.k, "1 (stiffness is the unit of k)");
  else // Hertz's k ξ^{3/2} is as stiff as the linear law's k ξ only at ξ = 1 d: a stiffer k keeps
       // its overlaps those of the paper's law (k = 1 lets spheres through the paper's lattice)
    require(std::isfinite(s.contact.k) && s.contact.k >= 1 && s.contact.k <= 1e4, "contact.k",
            s.contact.k,
            "1 <= k <= 1e4 for contact.law = \"hertz\" (in units of the linear law's k)");
  require(std::isfinite(s.contact.eta) && s.contact.eta >= 0 && s.contact.eta < std::sqrt(2.0),
          "contact.eta", s.contact.eta, "0 <= eta < sqrt(2) (an underdamped contact)");
  require(std::isfinite(s.contact.mu) && s.contact.mu >= 0 && s.contact.mu <= 100, "contact.mu",
          s.contact.mu, "0 <= mu <= 100");
  require(std::isfinite(s.contact.k_t) && s.contact.k_t > 0 && s.contact.k_t <= 10 * s.contact.k,
          "contact.k_t", s.contact.k_t, "0 < k_t <= 10 k");
  require(std::isfinite(s.contact.eta_t) && s.contact.eta_t >= 0 && s.contact.eta_t < 2,
          "contact.eta_t", s.contact.eta_t, "0 <= eta_t < 2");
  if (s.particles.distribution == SizeDistribution::Uniform) {
    require(std::isfinite(s.particles.diameter_min) && s.particles.diameter_min >= 0.2,
            "particles.diameter_min", s.particles.diameter_min,
            ">= 0.2 (smaller spheres would pass through the wall)");
    require(
        std::isfinite(s.particles.diameter_max) &&
            s.particles.diameter_max >= s.particles.diameter_min && s.particles.diameter_max <= 2,
        "particles.diameter_max", s.particles.diameter_max, "diameter_min <= diameter_max <= 2");
  }
  require(std::isfinite(s.guards.max_overlap) && s.guards.max_overlap > 0 &&
              s.guards.max_overlap <= 1,
          "guards.max_overlap", s.guards.max_overlap, "0 < share <= 1 of d");
  require(s.guards.escape_check_every >= 1, "guards.escape_check_every",
          static_cast<double>(s.guards.escape_check_every), ">= 1 step");
}

// The parameters against each other: a tube that holds a sphere, a lattice that holds the spheres
// in and resolves the wave, a bottleneck inside the tube.
void validate_geometry(const Scene& s) {
  const double a = s.tube.a, d = s.particles.diameter;
  require(a > d / 2, "tube.a", a, "a > d/2 = 0.5 (the tube must hold a sphere)");
  require(s.tube.length >= 4 * d, "tube.length", s.tube.length, ">= 4 (several diameters)");
  require(s.tube.lattice_constant <= 0.5 * d, "tube.lattice_constant", s.tube.lattice_constant,
          "<= 0.5 so that spheres cannot pass between wall spheres");
  require(s.tube.lattice_constant * 1e5 >= s.tube.length, "tube.length", s.tube.length,
          "L / tube.lattice_constant = L / " + show(s.tube.lattice_constant) +
              " <= 1e5 lattice layers");
  // The wave must be resolved by the lattice, or r(t; z) is sampled below its own wavelength.
  require(s.tube.wavelength >= 4 * s.tube.lattice_constant, "tube.wavelength", s.tube.wavelength,
          ">= 4 tube.lattice_constant = " + show(4 * s.tube.lattice_constant) +
              " (at least 4 lattice layers per wavelength)");
  require(s.tube.lattice_radius <= 100 * a, "tube.lattice_radius", s.tube.lattice_radius,
          "<= 100 a");
  require(std::isfinite(s.control.w) && s.control.w > 0 && s.control.w < 2 * a, "control.w",
          s.control.w, "0 < w < 2a = " + show(2 * a));
  require(std::isfinite(s.control.strain_rate) && s.control.strain_rate >= 0 &&
              s.control.strain_rate <= 10,
          "control.strain_rate", s.control.strain_rate, "0 <= strain_rate <= 10");
}

// b, c, N, ρ̄, the mean mass, J̃, φ and the period.
void derive_flow(Scene& s) {
  const double inf = std::numeric_limits<double>::infinity();
  const double a = s.tube.a;
  auto& D = s.derived;
  D.b = a - s.control.w / 2;
  D.c = s.control.strain_rate * s.tube.wavelength;
  const double tube_volume_unit = 6 * a * a * s.tube.length; // N at ρ̄ = 1
  // Beyond ρ̄ = 1 the spheres' own volume exceeds the tube's: no relaxation can place them.
  const auto N_max = static_cast<std::int64_t>(std::floor(tube_volume_unit));
  if (s.control.N > 0) {
    D.N = s.control.N;
    // N wins over a density; a density that implies another N was meant for a different run.
    if (s.density_and_N_in_file && std::llround(tube_volume_unit * s.control.density) != D.N)
      throw SceneError("control.density = " + show(s.control.density) +
                       " and control.N = " + std::to_string(D.N) +
                       " disagree (N = " + std::to_string(D.N) + " is density " +
                       show(D.N / tube_volume_unit) + " in this tube): give one of them");
  } else if (s.control.N == -1) {
    require(std::isfinite(s.control.density) && s.control.density > 0 && s.control.density <= 1,
            "control.density", s.control.density, "0 < density <= 1");
    D.N = std::llround(tube_volume_unit * s.control.density);
  } else {
    require(false, "control.N", static_cast<double>(s.control.N),
            "an integer 1 <= N <= " + std::to_string(N_max) +
                " (or leave it out and give density)");
  }
  require(D.N >= 1 && D.N <= N_max, "control.N", static_cast<double>(D.N),
          "1 <= N <= " + std::to_string(N_max) + " (density <= 1)");
  D.rho_bar = static_cast<double>(D.N) / tube_volume_unit;
  if (s.control.N > 0) s.control.density = D.rho_bar; // what runs, never a stale default
  if (s.particles.distribution == SizeDistribution::Uniform) {
    // ⟨d³⟩ for d uniform in [d0, d1] is (d1⁴ − d0⁴) / (4 (d1 − d0)).
    const double d0 = s.particles.diameter_min, d1 = s.particles.diameter_max;
    D.mean_mass = d1 > d0 ? (std::pow(d1, 4) - std::pow(d0, 4)) / (4 * (d1 - d0)) : d0 * d0 * d0;
    D.max_diameter = d1;
  } else {
    D.mean_mass = s.particles.mass;
    D.max_diameter = s.particles.diameter;
  }
  // J̃ = N ⟨m⟩ c / L: the flux of every sphere moving with the wave (N c / L for unit masses).
  D.J_tilde = static_cast<double>(D.N) * D.mean_mass * D.c / s.tube.length;
  D.phi = D.b / a;
  D.period = D.c > 0 ? s.tube.wavelength / D.c : inf;
}

// The wall lattice's numbers, the restitution and the stability bound.
void derive_lattice_and_stability(Scene& s) {
  const double a = s.tube.a, d = s.particles.diameter;
  auto& D = s.derived;
  // Appendix, Eqs. (nw), (nl): N'_w = floor(2π R_lat / l), N_l = 2 floor(L / (√3 l)).
  D.per_layer =
      static_cast<int>(std::floor(2 * M_PI * s.tube.lattice_radius / s.tube.lattice_constant));
  D.layers =
      2 * static_cast<int>(std::floor(s.tube.length / (std::sqrt(3.0) * s.tube.lattice_constant)));
  require(D.per_layer >= 6, "tube.lattice_radius", s.tube.lattice_radius,
          "a circumference holding at least 6 wall spheres");
  D.N_wall = static_cast<std::int64_t>(D.per_layer) * D.layers;

  const double eta = s.contact.eta;
  // The linear law's, the same at every impact speed; Hertz's depends on the speed (none given).
  D.restitution = s.contact.law == ContactLawKind::Linear
                      ? std::exp(-M_PI * eta / std::sqrt(2 - eta * eta))
                      : std::numeric_limits<double>::quiet_NaN();

  // Stability bound. A mobile pair is an oscillator with ω² = 2k/m; a sphere pressed into the
  // wall touches many overlapping wall spheres at once. With wall spheres at areal density
  // 1/A (A = l_θ l_z) a sphere pressed a depth δ into the wall overlaps the spheres within
  // ρ² < 2δ − δ², so its stiffness is about k π(2δ − δ²)/A. We take the stiffest contact to be
  // that at δ = 0.2 d (far beyond normal overlaps) plus six mobile neighbours (2k each), and the
  // bound of the symplectic schemes for a linear oscillator, dt < 2/ω.
  const double layer_spacing = s.tube.length / D.layers;
  const double arc_spacing = 2 * M_PI * (a + d / 2) / D.per_layer;
  const double depth = 0.2;
  // A contact's stiffness at that depth: k for the linear law, dF/dξ = (3/2) k √δ for Hertz's.
  const double k_contact =
      s.contact.law == ContactLawKind::Linear ? s.contact.k : 1.5 * s.contact.k * std::sqrt(depth);
  const double k_wall =
      k_contact * M_PI * (2 * depth - depth * depth) / (arc_spacing * layer_spacing);
  const double k_stiffest = k_wall + 6 * 2 * k_contact;
  // Tangential springs stiffen every contact by k_t/k; the lightest sphere sets ω.
  const double stiffness =
      k_stiffest * (s.effects.friction ? 1 + s.contact.k_t / s.contact.k : 1.0);
  const double lightest = s.particles.distribution == SizeDistribution::Uniform
                              ? s.particles.mass * std::pow(s.particles.diameter_min, 3)
                              : s.particles.mass;
  D.dt_stable = 2.0 / std::sqrt(stiffness / lightest);
}

// The run, setup and output keys, and the combinations of effects that cannot run.
void validate_run_and_output(Scene& s) {
  const auto& D = s.derived;
  require(std::isfinite(s.run.stop_hold_periods) && s.run.stop_hold_periods > 0 &&
              s.run.stop_hold_periods <= 1e6,
          "run.stop_hold_periods", s.run.stop_hold_periods, "0 < periods <= 1e6");
  require(std::isfinite(s.run.jammed_level) && s.run.jammed_level > 0 && s.run.jammed_level <= 2,
          "run.jammed_level", s.run.jammed_level, "0 < J/J~ <= 2");
  if (s.contact.wall_damping != WallDamping::Relative &&
      (s.effects.friction || s.effects.wall != WallModel::Lattice))
    throw SceneError("contact.wall_damping = \"sphere\" is a variant of the paper's frictionless "
                     "lattice wall only; "
                     "it cannot be combined with effects.friction or effects.wall = \"smooth\"");
  if (s.output.wall_power && s.effects.friction)
    throw SceneError("output.wall_power = true with effects.friction = true: friction's tangential "
                     "forces live in the run's contact history, which observers do not see; the "
                     "wall's power is measured for frictionless runs only");
  if (s.contact.law != ContactLawKind::Linear && s.effects.wall != WallModel::Lattice)
    throw SceneError(std::string("contact.law = \"") + to_string(s.contact.law) +
                     "\" with effects.wall = \"" + to_string(s.effects.wall) +
                     "\": the smooth wall stands for the lattice's springs under the linear law "
                     "only; use effects.wall = \"lattice\"");
  if (s.contact.law != ContactLawKind::Linear && s.effects.friction)
    throw SceneError(std::string("contact.law = \"") + to_string(s.contact.law) +
                     "\" with effects.friction = true: friction runs over the paper's linear law "
                     "only (contact.law = \"linear\")");
  if (s.run.stop_when == StopWhen::Jammed && !(s.control.strain_rate > 0))
    throw SceneError("run.stop_when = \"jammed\" with control.strain_rate = 0: J/J~ is undefined "
                     "without a wave");
  if (s.run.stop_when == StopWhen::Jammed && s.run.initial == InitialCondition::Comoving)
    throw SceneError(
        "run.stop_when = \"jammed\" with run.initial = \"comoving\": a comoving start begins "
        "jammed and would stop at once; use stop_when = \"never\" for comoving starts");
  require(s.run.steps >= 0 && s.run.steps <= 1000000000000LL, "run.steps",
          static_cast<double>(s.run.steps), "0 <= steps <= 1e12");
  require(std::isfinite(s.run.dt) && s.run.dt > 0 && s.run.dt < D.dt_stable, "run.dt", s.run.dt,
          "0 < dt < " + show(D.dt_stable) +
              " (2/omega of the stiffest contact: a sphere pressed 0.2 d into the wall)");
  require(s.setup.relax_iterations >= 0 && s.setup.relax_iterations <= 10000000,
          "setup.relax_iterations", s.setup.relax_iterations, "0 ... 1e7");
  require(std::isfinite(s.setup.relax_tolerance) && s.setup.relax_tolerance > 0,
          "setup.relax_tolerance", s.setup.relax_tolerance, "a number > 0");
  require(s.output.timeseries_every >= 0, "output.timeseries_every",
          static_cast<double>(s.output.timeseries_every), ">= 0 (0: no time series)");
  require(s.output.frame_every >= 0, "output.frame_every",
          static_cast<double>(s.output.frame_every), ">= 0 (0: no frames)");
  require(s.output.frames_per_period >= 0, "output.frames_per_period",
          static_cast<double>(s.output.frames_per_period), ">= 0 (0: frames by frame_every)");
  if (s.output.frames_per_period > 0) {
    require(s.output.frame_every == 0, "output.frames_per_period",
            static_cast<double>(s.output.frames_per_period),
            "0 while output.frame_every is set (" + std::to_string(s.output.frame_every) +
                "): they are two schedules for the same frames, set one of them");
    require(std::isfinite(D.period), "output.frames_per_period",
            static_cast<double>(s.output.frames_per_period),
            "0 (or use output.frame_every): the wave does not move (control.strain_rate = 0), so "
            "it has no period");
    require(D.period / (static_cast<double>(s.output.frames_per_period) * s.run.dt) >= 1,
            "output.frames_per_period", static_cast<double>(s.output.frames_per_period),
            "at most " + show(std::floor(D.period / s.run.dt)) +
                " (one frame per step: T / dt = " + show(D.period / s.run.dt) + ")");
  }
  require(std::isfinite(s.output.frames_from) && s.output.frames_from >= 0, "output.frames_from",
          s.output.frames_from, "a time >= 0");
  require(s.output.frames_from == 0 || s.output.frames_per_period > 0, "output.frames_from",
          s.output.frames_from,
          "0 without output.frames_per_period (it is where that schedule starts; "
          "output.frame_every counts from step 0)");
  require(s.output.fields_every >= 0, "output.fields_every",
          static_cast<double>(s.output.fields_every), ">= 0 (0: no /fields)");
  require(s.output.field_bins >= 1 && s.output.field_bins <= 100000, "output.field_bins",
          static_cast<double>(s.output.field_bins), "1 ... 100000");
  require(std::isfinite(s.output.flush_seconds) && s.output.flush_seconds >= 0,
          "output.flush_seconds", s.output.flush_seconds, ">= 0 seconds");
  require(std::isfinite(s.output.section_z), "output.section_z", s.output.section_z, "a finite z");
  require(s.output.checkpoint_every >= 0, "output.checkpoint_every",
          static_cast<double>(s.output.checkpoint_every), ">= 0 (0: only on SIGINT/SIGTERM)");
}

} // namespace

void validate_and_derive(Scene& s) {
  validate_parameters(s);
  validate_geometry(s);
  derive_flow(s);
  derive_lattice_and_stability(s);
  validate_run_and_output(s);
}

std::string Scene::to_toml() const {
  // Each value is written as TOML: numbers, booleans and arrays as printed, strings quoted.
  std::ostringstream out;
  std::string section;
  for (const auto& [key, value] : resolved()) {
    const auto dot = key.find('.');
    const std::string sec = key.substr(0, dot), name = key.substr(dot + 1);
    if (sec != section) {
      out << (section.empty() ? "" : "\n") << "[" << sec << "]\n";
      section = sec;
    }
    bool literal = true;
    try {
      [[maybe_unused]] const toml::table probe = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      literal = false;
    }
    out << name << " = " << (literal ? value : "\"" + value + "\"") << "\n";
  }
  return out.str();
}

std::string Scene::annotated_toml() const {
  const auto& D = derived;
  std::ostringstream out;
  out << "# The resolved scene (" << (source.empty() ? std::string("built-in defaults") : source)
      << "): every key, as run.\n"
      << "# Derived: N = " << D.N << " spheres, N_wall = " << D.N_wall << " (" << D.per_layer
      << " per layer x " << D.layers << " layers), b = " << show(D.b) << ", c = " << show(D.c)
      << ", J~ = N c / L = " << show(D.J_tilde) << ",\n#   rho_bar = " << show(D.rho_bar)
      << ", phi = b/a = " << show(D.phi) << ", period T = lambda/c = " << show(D.period)
      << ", restitution e = " << show(D.restitution) << ", dt_stable = " << show(D.dt_stable)
      << "\n\n";
  return out.str() + to_toml();
}

std::vector<std::pair<std::string, std::string>> Scene::resolved() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& b : bindings())
    out.emplace_back(b.key, b.print(*this));
  return out;
}

} // namespace perigran
