// Which saved frames a render uses: a time window, every K-th frame, and for a montage N
// frames spread evenly (first and last included). GL-free.
#pragma once
#include "render/input_error.h"
#include "sim/number_text.h"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace perigran::render {

struct FrameSelection {
  int every = 1;
  std::optional<double> from, to;
  int montage = 0; // 0: a sequence of single frames
};

inline std::vector<std::size_t> select_frames(const std::vector<double>& times,
                                              const FrameSelection& s) {
  if (s.every < 1) throw InputError("--every must be at least 1");
  if (s.montage < 0) throw InputError("--montage must be positive");
  if (s.from && s.to && *s.from > *s.to) throw InputError("--from is after --to");
  std::vector<std::size_t> window;
  for (std::size_t i = 0; i < times.size(); ++i)
    if ((!s.from || times[i] >= *s.from) && (!s.to || times[i] <= *s.to)) window.push_back(i);
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < window.size(); k += std::size_t(s.every))
    chosen.push_back(window[k]);
  if (chosen.empty()) {
    std::string asked;
    if (s.from) asked += "--from " + shortest(*s.from);
    if (s.from && s.to) asked += " ";
    if (s.to) asked += "--to " + shortest(*s.to);
    if (times.empty()) throw InputError("the run saved no frames");
    throw InputError("no saved frame lies in " + asked + " (the frames span t = " +
                     shortest(times.front()) + " to " + shortest(times.back()) + ")");
  }
  if (s.montage == 0) return chosen;
  if (std::size_t(s.montage) > chosen.size())
    throw InputError("--montage " + std::to_string(s.montage) +
                     " needs that many frames, but only " + std::to_string(chosen.size()) +
                     " are selected");
  std::vector<std::size_t> spread;
  for (int i = 0; i < s.montage; ++i) {
    const double at =
        s.montage == 1 ? 0.0 : double(i) * double(chosen.size() - 1) / double(s.montage - 1);
    spread.push_back(chosen[std::size_t(std::lround(at))]);
  }
  return spread;
}

} // namespace perigran::render
