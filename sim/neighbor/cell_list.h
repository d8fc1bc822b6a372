// Cell list for mobile–mobile pairs. The tube is long and narrow (free radius about a − d/2), so
// the cells are slabs along the axis of width ≥ d: a sphere can only touch spheres in its own
// slab and the two next to it (periodic in z). Rebuilt every step by a counting sort (O(N)).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace perigran {

class SlabCellList {
public:
  SlabCellList(double length, double cutoff);

  void build(const Eigen::Matrix3Xd& position);

  int cells() const { return cells_; }
  // Particles of cell c are order()[begin(c) .. begin(c + 1)).
  std::int32_t begin(int c) const { return start_[c]; }
  const std::vector<std::int32_t>& order() const { return order_; }

  // How many pairs for_each_candidate_pair visits.
  std::int64_t candidate_count() const {
    std::int64_t count = 0;
    for (int c = 0; c < cells_; ++c) {
      const int next = (c + 1 == cells_) ? 0 : c + 1;
      const std::int64_t here = start_[c + 1] - start_[c];
      count += here * (here - 1) / 2 + here * (start_[next + 1] - start_[next]);
    }
    return count;
  }

  // Calls visit(i, j) once for every unordered pair in the same or adjacent slabs.
  template <class Visit> void for_each_candidate_pair(Visit&& visit) const {
    for (int c = 0; c < cells_; ++c) {
      const int next = (c + 1 == cells_) ? 0 : c + 1;
      const std::int32_t b = start_[c], e = start_[c + 1];
      for (std::int32_t p = b; p < e; ++p) {
        const std::int32_t i = order_[p];
        for (std::int32_t q = p + 1; q < e; ++q)
          visit(i, order_[q]);
        for (std::int32_t q = start_[next]; q < start_[next + 1]; ++q)
          visit(i, order_[q]);
      }
    }
  }

private:
  int cells_;
  double inv_width_;
  std::vector<std::int32_t> start_, order_, cell_of_, fill_;
};

} // namespace perigran
