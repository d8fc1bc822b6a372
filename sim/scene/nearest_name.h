// The name nearest to a mistyped one, for "did you mean" in messages (commands, scene keys).
#pragma once
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace perigran {

// Levenshtein's edit distance: insertions, deletions and substitutions of one character.
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The candidate nearest to `word` if it is at most `most` edits away, else "".
inline std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates,
                                std::size_t most = 2) {
  std::string nearest;
  std::size_t best = most + 1;
  for (const auto& c : candidates)
    if (const std::size_t d = edit_distance(word, c); d < best) best = d, nearest = c;
  return nearest;
}

} // namespace perigran
