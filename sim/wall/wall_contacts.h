// Where a wall model writes its contacts (wall_model.h, write_contacts): one row a touching wall
// element, in columns its caller owns (the neighbour loop's ContactRows), from row 0 of these
// pointers on. A model may store whole vectors of rows past the last one it keeps: the caller
// gives room for simd::kPad rows past the bound it was told.
#pragma once
#include <cstdint>

namespace perigran {

struct WallContactColumns {
  std::int32_t* sphere = nullptr; // i
  std::int64_t* key = nullptr;    // the wall element (its index in the lattice; 0: the surface)
  double *dx = nullptr, *dy = nullptr, *dz = nullptr; // r_i − r_w
  double* r2 = nullptr;                               // |dx|²
  double* sigma = nullptr;                            // (d_i + d_w)/2
  double *vx = nullptr, *vy = nullptr, *vz = nullptr; // the wall element's velocity
};

} // namespace perigran
