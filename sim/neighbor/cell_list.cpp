#include "sim/neighbor/cell_list.h"

#include <algorithm>
#include <cmath>

namespace perigran {

SlabCellList::SlabCellList(double length, double cutoff) {
  // At least 3 slabs, so that "next" of a slab is never the slab before it (no double counting).
  cells_ = std::max(3, static_cast<int>(std::floor(length / cutoff)));
  inv_width_ = cells_ / length;
  start_.assign(cells_ + 1, 0);
}

void SlabCellList::build(const Eigen::Matrix3Xd& position) {
  const auto n = static_cast<std::int32_t>(position.cols());
  cell_of_.resize(n);
  order_.resize(n);
  std::fill(start_.begin(), start_.end(), 0);
  for (std::int32_t i = 0; i < n; ++i) {
    int c = static_cast<int>(position(2, i) * inv_width_);
    c = std::clamp(c, 0, cells_ - 1); // z is wrapped into [0, L); clamp guards rounding at L
    cell_of_[i] = c;
    ++start_[c + 1];
  }
  for (int c = 0; c < cells_; ++c)
    start_[c + 1] += start_[c];
  // Stable placement keeps the pair order, hence the summation order, deterministic.
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::int32_t i = 0; i < n; ++i)
    order_[fill_[cell_of_[i]]++] = i;
}

} // namespace perigran
