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
  if (!(std::isfinite(s.run.dt) && s.run.dt > 0 && s.run.dt < D.dt_stable))
    violated("0 < dt < dt_stable");
  if (!(std::isfinite(D.dt_stable) && D.dt_stable > 0)) violated("finite dt_stable");
  if (!(D.restitution > 0 && D.restitution <= 1)) violated("0 < e <= 1");
  if (!(D.per_layer >= 6 && D.layers >= 2)) violated("a wall lattice");
  if (!(D.N_wall == static_cast<std::int64_t>(D.per_layer) * D.layers))
    violated("N_wall = per_layer * layers");
  if (!(std::isfinite(D.J_tilde) && D.J_tilde >= 0)) violated("finite J~");
  if (!(D.rho_bar > 0 && D.rho_bar <= 1)) violated("0 < rho_bar <= 1");
  if (!(std::isfinite(D.b) && D.b < s.tube.a)) violated("b < a");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::string text = input;
  std::vector<std::string> overrides;
  const auto split = input.find("\n%%\n");
  if (split != std::string::npos) {
    text = input.substr(0, split);
    std::size_t start = split + 4;
    while (start <= input.size()) {
      const auto end = input.find('\n', start);
      const std::string line =
          input.substr(start, end == std::string::npos ? std::string::npos : end - start);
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
