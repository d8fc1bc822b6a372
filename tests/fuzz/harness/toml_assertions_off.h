// Force-included into the fuzz build of sim/scene/scene.cpp (toml++ header-only there).
// toml++ 3.3.0 asserts a precondition in parse_key() that malformed table headers such as
// "[@a]" or "[[[1]]]" violate (fixed upstream in marzer/tomlplusplus PR #301); the parser itself
// then reports "expected bare key starting character", which is what Debian's release library,
// the one perigran links, does. With the assertion on, every fuzz run would stop at that known
// upstream issue, so toml++'s internal assertions are off here (our own code keeps its checks;
// the corpus entry broken_table_header.toml holds the case).
#pragma once
#define TOML_ASSERT(expr) static_cast<void>(0)
