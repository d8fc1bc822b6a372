// The contacts one force evaluation found, one row each, in the order the neighbour loop met them
// (a structure of arrays). The loop works in three passes: it gathers the touching pairs into
// rows, asks the law for every row in one pass the compiler vectorises (a law is a pure function
// of the row), and adds the forces to the spheres in the order of the rows. Each sum then takes
// the same terms in the same order as a loop that asks the law as it meets each pair, so the
// forces are the same to the last bit; only the sqrt, division and products of the law run
// several rows at a time.
#pragma once
#include <cstdint>
#include <vector>

namespace perigran {

struct ContactRows {
  // Sphere i, and the other sphere j (rows of mobile pairs) or the wall element (wall rows).
  std::vector<std::int32_t> i;
  std::vector<std::int64_t> other;
  // What the gathering pass measured: dx = r_i − r_j (minimum image), r² = |dx|², σ_ij, and
  // dv = v_i − v_j (for a wall element v_j is its velocity times the law's wall_velocity_share).
  std::vector<double> dx, dy, dz, r2, sigma, dvx, dvy, dvz;
  // What the law returned: the force on i, and the overlap ξ = σ − r (the statistics).
  std::vector<double> fx, fy, fz, xi;

  std::size_t size() const { return size_; }
  void clear() { size_ = 0; }
  // Room for n rows after the current ones, for a pass that writes the columns itself (through
  // data()) and keeps each row by advancing a count; then extend() takes the rows it kept.
  void reserve_more(std::size_t n) {
    while (size_ + n > i.size())
      grow();
  }
  void extend(std::size_t kept) { size_ += kept; }

  // Appends a row (the arrays grow by doubling, so a run allocates only in its first steps).
  [[gnu::always_inline]] void push(std::int32_t sphere, std::int64_t with, const double d[3],
                                   double distance2, double contact_distance, const double v[3]) {
    if (size_ == i.size()) grow();
    const std::size_t m = size_++;
    i[m] = sphere, other[m] = with;
    dx[m] = d[0], dy[m] = d[1], dz[m] = d[2];
    r2[m] = distance2, sigma[m] = contact_distance;
    dvx[m] = v[0], dvy[m] = v[1], dvz[m] = v[2];
  }

private:
  [[gnu::noinline, gnu::cold]] void grow() {
    const std::size_t capacity = i.empty() ? 1024 : 2 * i.size();
    i.resize(capacity), other.resize(capacity);
    for (std::vector<double>* column :
         {&dx, &dy, &dz, &r2, &sigma, &dvx, &dvy, &dvz, &fx, &fy, &fz, &xi})
      column->resize(capacity);
  }
  std::size_t size_ = 0;
};

} // namespace perigran
