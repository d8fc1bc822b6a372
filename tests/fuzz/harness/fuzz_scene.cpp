// libFuzzer harness for the scene parser. The contract (sim/scene/scene.h): any text either
// loads into a valid Scene or throws SceneError. Anything else (another exception, a crash, a
// sanitizer report, a Scene that breaks an invariant) is a bug.
//
// Input: TOML text, optionally followed by a line "%%" and one "section.key=value" override per
// line, so that the --set path (apply_override) is fuzzed as well.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/scene/scene.h"

namespace {

[[noreturn]] void violated(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "fuzz_scene: invariant violated: %s %s\n", what, detail.c_str());
  std::abort();
}

// What validate_and_derive promises of every Scene it lets through.
void check_invariants(const perigran::Scene& s) {
  const auto& D = s.derived;
  if (!(D.N >= 1)) violated("N >= 1");
  if (!(std::isfinite(s.run.dt) && s.run.dt > 0 && s.run.dt < D.dt_stable)) violated("0 < dt < dt_stable");
  if (!(std::isfinite(D.dt_stable) && D.dt_stable > 0)) violated("finite dt_stable");
  if (!(D.restitution > 0 && D.restitution <= 1)) violated("0 < e <= 1");
  if (!(D.per_layer >= 6 && D.layers >= 2)) violated("a wall lattice");
  if (!(D.N_wall == static_cast<std::int64_t>(D.per_layer) * D.layers)) violated("N_wall = per_layer * layers");
  if (!(std::isfinite(D.J_tilde) && D.J_tilde >= 0)) violated("finite J~");
  if (!(D.rho_bar > 0 && D.rho_bar <= 1)) violated("0 < rho_bar <= 1");
  if (!(std::isfinite(D.b) && D.b < s.tube.a)) violated("b < a");
}

// toml++ 3.3.0 (Debian 12's) reaches TOML_UNREACHABLE (__builtin_unreachable: undefined
// behaviour) in impl::is_non_ascii_horizontal_whitespace() when asked about a code point c in
// [U+00A0, U+FEFF] whose block index (c − 0xA0)/0x3FA is 0, 11 or 63 and which is none of
// U+00A0, U+3000, U+FEFF: its bitmask lets these blocks through to a switch without their case
// (upstream issues #190 and #295, fixed by PR #305). Such code points outside strings and
// comments reach it; Debian's release library happens to report a parse error for them, but no
// build can be relied on. The fuzzer skips those inputs so that it can look for anything else;
// docs/accuracy.md and the report to the scene loader's owner say what a guard would be.
bool has_code_point_of_toml_bug_190(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    int length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 1;
    if (i + length > text.size()) length = 1;
    char32_t c = lead;
    if (length > 1) {
      c = lead & (0x7F >> length);
      for (int k = 1; k < length; ++k) c = (c << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3F);
    }
    i += length;
    if (c < 0xA0 || c > 0xFEFF || c == 0xA0 || c == 0x3000 || c == 0xFEFF) continue;
    const auto block = (static_cast<std::uint64_t>(c) - 0xA0) / 0x3FA;
    if (block == 0 || block == 11 || block == 63) return true;
  }
  return false;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  if (has_code_point_of_toml_bug_190(input)) return -1; // known upstream bug: not kept in the corpus
  std::string text = input;
  std::vector<std::string> overrides;
  const auto split = input.find("\n%%\n");
  if (split != std::string::npos) {
    text = input.substr(0, split);
    std::size_t start = split + 4;
    while (start <= input.size()) {
      const auto end = input.find('\n', start);
      const std::string line = input.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!line.empty()) overrides.push_back(line);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  perigran::Scene scene;
  try {
    scene = perigran::load_scene_string(text, overrides, "fuzz");
  } catch (const perigran::SceneError&) {
    return 0; // a clear error: what bad input must give
  }
  check_invariants(scene);
  // The resolved scene written back as TOML (what --resume reloads) must load to the same scene.
  perigran::Scene again;
  try {
    again = perigran::load_scene_string(scene.to_toml(), {}, "fuzz round trip");
  } catch (const perigran::SceneError& e) {
    violated("to_toml() does not load back:", e.what());
  }
  if (again.resolved() != scene.resolved()) violated("to_toml() loads back to a different scene");
  return 0;
}
