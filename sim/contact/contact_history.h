// The friction springs: state of the simulation, one TangentialSpring per touching pair, keyed by
// the pair (mobile i < j: i·S + j; sphere i and wall element w: i·S + S − 1 − w, with the stride
// S = N + N_wall + 1, so keys never collide). A spring is created when its pair first touches and
// dropped after the first force evaluation in which the pair no longer touches.
#pragma once
#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace perigran {

struct TangentialSpring {
  double zeta[3] = {0, 0, 0};
  std::int64_t touched = -1; // evaluation in which the pair last touched
};

class ContactHistory {
public:
  explicit ContactHistory(std::int64_t key_stride = 0) : stride_(key_stride) {}

  std::int64_t mobile_key(std::int64_t i, std::int64_t j) const { return i * stride_ + j; }
  std::int64_t wall_key(std::int64_t i, std::int64_t wall_element) const {
    return i * stride_ + stride_ - 1 - wall_element;
  }

  void begin_evaluation() { ++evaluation_; }
  // The pair's spring, created at zero on first touch, marked as touched in this evaluation.
  TangentialSpring& touch(std::int64_t key) {
    TangentialSpring& spring = springs_[key];
    spring.touched = evaluation_;
    return spring;
  }
  // Forget the springs of pairs not seen in this evaluation.
  void end_evaluation() {
    for (auto it = springs_.begin(); it != springs_.end();)
      it = it->second.touched == evaluation_ ? std::next(it) : springs_.erase(it);
  }

  std::size_t size() const { return springs_.size(); }
  std::int64_t evaluation() const { return evaluation_; }
  // The springs in key order (checkpoints), and their restoration.
  std::vector<std::pair<std::int64_t, TangentialSpring>> sorted() const {
    std::vector<std::pair<std::int64_t, TangentialSpring>> out(springs_.begin(), springs_.end());
    std::sort(out.begin(), out.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    return out;
  }
  void restore(const std::vector<std::pair<std::int64_t, TangentialSpring>>& springs,
               std::int64_t evaluation) {
    springs_.clear();
    for (const auto& [key, spring] : springs)
      springs_[key] = spring;
    evaluation_ = evaluation;
  }

private:
  std::int64_t stride_;
  std::int64_t evaluation_ = 0;
  std::unordered_map<std::int64_t, TangentialSpring> springs_;
};

} // namespace perigran
