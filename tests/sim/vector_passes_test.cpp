// The vector passes of the neighbour search against their scalar references, bit for bit: each
// wall model's batched search (write_contacts) against for_each_contact sphere by sphere, and the
// pair search (PairSearch::gather) against a scalar loop over the cell list's candidates. Each
// test runs for every target of the build that this CPU runs (hwy/tests/hwy_gtest.h).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "sim/contact/contact_rows.h"
#include "sim/neighbor/cell_list.h"
#include "sim/run/simulation.h"
#include "sim/setup/random.h"
#include "sim/simd/padding.h"
#include "sim/simd/targets.h"
#include "sim/wall/smooth_wall.h"
#include "sim/wall/wall_lattice.h"
#include "test_scenes.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tests/sim/vector_passes_test.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

#include "sim/contact/pair_search-inl.h"
#include "sim/simd/lanes.h"
#include "sim/wall/smooth_wall-inl.h"
#include "sim/wall/wall_lattice-inl.h"

HWY_BEFORE_NAMESPACE();
// Outside namespace perigran: hwy_gtest.h's macros name ::testing unqualified.
namespace perigran_tests::HWY_NAMESPACE {
using namespace perigran;
namespace simd = perigran::HWY_NAMESPACE::simd;

namespace {

// One visit of the wall's search, everything it hands over, bit for bit.
struct WallVisit {
  std::int64_t sphere, key;
  double dx[3], r2, sigma, v_wall[3];
  bool operator==(const WallVisit& o) const {
    return sphere == o.sphere && key == o.key && std::memcmp(dx, o.dx, sizeof dx) == 0 &&
           std::memcmp(&r2, &o.r2, sizeof r2) == 0 && sigma == o.sigma &&
           std::memcmp(v_wall, o.v_wall, sizeof v_wall) == 0;
  }
};

// write_contacts (the neighbour loop's batched search, rows in columns) against for_each_contact
// sphere by sphere (the reference): the same contacts in the same order, the same bytes; and no
// row written past the bound plus the padding the caller gives.
template <class WallModel>
void expect_same_visits(const WallModel& wall, const ParticleState& s, const std::string& what) {
  std::vector<WallVisit> batched, reference;
  std::size_t bound = 0;
  int reserves = 0;
  // Columns as the neighbour loop gives them: after some rows already there (7), with room for
  // the bound and simd::kPad more, and a canary past that.
  constexpr std::size_t kBefore = 7;
  constexpr double kCanary = -12345.5;
  const std::size_t room = 4 * static_cast<std::size_t>(s.size()) * 64 + kBefore;
  std::vector<std::int32_t> sphere(room, -1);
  std::vector<std::int64_t> key(room, -1);
  std::vector<double> dx(room, kCanary), dy(room, kCanary), dz(room, kCanary), r2(room, kCanary),
      sigma(room, kCanary), vx(room, kCanary), vy(room, kCanary), vz(room, kCanary);
  typename std::decay_t<decltype(wall)>::Scratch scratch;
  const std::int32_t rows = wall.write_contacts(
      simd::Doubles(), s.position, [&](std::int32_t i) { return s.diameter[i]; },
      [&](std::size_t most, auto& out) {
        bound = most, ++reserves;
        ASSERT_LE(kBefore + most + simd::kPad, room) << what;
        out.sphere = sphere.data() + kBefore, out.key = key.data() + kBefore;
        out.dx = dx.data() + kBefore, out.dy = dy.data() + kBefore, out.dz = dz.data() + kBefore;
        out.r2 = r2.data() + kBefore, out.sigma = sigma.data() + kBefore;
        out.vx = vx.data() + kBefore, out.vy = vy.data() + kBefore, out.vz = vz.data() + kBefore;
      },
      scratch);
  for (std::size_t m = kBefore; m < kBefore + static_cast<std::size_t>(rows); ++m)
    batched.push_back(
        {sphere[m], key[m], {dx[m], dy[m], dz[m]}, r2[m], sigma[m], {vx[m], vy[m], vz[m]}});
  for (std::size_t m = 0; m < room; ++m) {
    if (m >= kBefore && m < kBefore + bound + simd::kPad) continue;
    ASSERT_EQ(sphere[m], -1) << what << ": row " << m << " written outside the room given";
    ASSERT_EQ(dx[m], kCanary) << what << ": row " << m << " written outside the room given";
    ASSERT_EQ(vz[m], kCanary) << what << ": row " << m << " written outside the room given";
  }
  for (std::int64_t i = 0; i < s.size(); ++i)
    wall.for_each_contact(
        s.position(0, i), s.position(1, i), s.position(2, i), s.diameter[i],
        [&](std::int64_t key, const double dx[3], double r2, double sigma, const double v[3]) {
          reference.push_back({i, key, {dx[0], dx[1], dx[2]}, r2, sigma, {v[0], v[1], v[2]}});
        });
  EXPECT_GT(reference.size(), 10u) << what;
  EXPECT_EQ(reserves, 1) << what;
  EXPECT_GE(bound, batched.size()) << what; // the bound the rows are reserved for holds
  EXPECT_EQ(static_cast<std::size_t>(rows), batched.size()) << what;
  ASSERT_EQ(batched.size(), reference.size()) << what;
  for (std::size_t k = 0; k < reference.size(); ++k)
    ASSERT_TRUE(batched[k] == reference[k])
        << what << ": visit " << k << " of sphere " << reference[k].sphere << " differs";
}

} // namespace

// A wall model's batched search against its per-sphere reference (expect_same_visits), on
// made-up states (centres from the axis to `beyond` past the wall, on both sides of the periodic
// seam, one on the axis, of two sizes: the reach is computed for the widest,
// particles.diameter_max) and on real states of the paper's scene with that wall (the start-up,
// pressed into the wall, and later).
template <class WallModel, class WallRadius>
void check_batched_search(const std::string& wall_name, WallRadius&& wall_radius, double beyond) {
  for (double w : {2.0, 1.2, 2.8}) {
    const Scene scene = perigran::testing::paper_scene(
        {"control.w=" + std::to_string(w), "control.N=300", "effects.wall=" + wall_name,
         "particles.distribution=uniform", "particles.diameter_min=1.0",
         "particles.diameter_max=1.4"});
    WallModel wall(scene);
    wall.update(3.21);
    SplitMix64 rng(7);
    ParticleState s(scene.derived.N);
    for (std::int64_t i = 0; i < s.size(); ++i) {
      const double u = rng.uniform();
      const double z = i % 20 == 0 ? 1e-3 * u : (i % 20 == 10 ? 50.0 * (1 - 1e-3 * u) : 50.0 * u);
      const double r = (wall_radius(wall, z) + beyond) * std::sqrt(rng.uniform());
      const double th = 2 * M_PI * rng.uniform();
      s.position.col(i) << r * std::cos(th), r * std::sin(th), z;
      s.diameter[i] = i % 2 ? 1.4 : 1.0;
    }
    s.position.col(3) << 0.0, 0.0, 7.0; // on the axis
    expect_same_visits(wall, s, wall_name + ", made-up state, w = " + std::to_string(w));
  }
  const Scene scene = perigran::testing::paper_scene({"effects.wall=" + wall_name});
  Simulation sim(scene);
  WallModel wall(scene);
  for (int leg = 0; leg < 3; ++leg) {
    sim.run(1500);
    wall.update(sim.state().time);
    expect_same_visits(wall, sim.state(),
                       wall_name + ", run, step " + std::to_string(sim.state().step));
  }
}

void BatchedWallSearchVisitsWhatTheReferenceVisitsInItsOrder() {
  check_batched_search<WallLattice>(
      "lattice", [](const WallLattice& wall, double z) { return wall.radius_formula(3.21, z); },
      0.6);
}

// The smooth wall's search, several spheres at a time (smooth_wall-inl.h): the same contacts in the
// same order, the same bytes.
void BatchedSmoothWallSearchVisitsWhatTheReferenceVisits() {
  check_batched_search<SmoothWall>(
      "smooth", [](const SmoothWall& wall, double z) { return wall.surface(z); }, 0.8);
}

// The vector pair search keeps exactly the rows a scalar loop over the cell list's candidates
// writes, in its order and to the last bit (dx to its minimum image, r² summed as (dx² + dy²) +
// dz²): with one diameter and with several, at densities where a slab holds more candidates than
// a vector has lanes, and with spheres on both sides of the periodic seam.
void KeepsTheScalarLoopsRowsBitForBit() {
  const double L = 20.0;
  for (const bool polydisperse : {false, true})
    for (const int n : {3, 40, 400}) {
      SplitMix64 rng(7 + n);
      Eigen::Matrix3Xd X(3, n);
      std::vector<double> diameter(n);
      for (int i = 0; i < n; ++i) {
        const double z = i % 5 == 0 ? L * (1 - 1e-3 * rng.uniform()) : L * rng.uniform();
        X.col(i) << 1.4 * (rng.uniform() - 0.5), 1.4 * (rng.uniform() - 0.5), z;
        diameter[i] = polydisperse ? 0.8 + 0.4 * rng.uniform() : 1.0;
      }
      const double d_max = polydisperse ? 1.2 : 1.0;
      SlabCellList cells(L, d_max);
      cells.build(X);
      ContactRows expected;
      cells.for_each_candidate_pair([&](std::int32_t i, std::int32_t j) {
        const double dx[3] = {X(0, i) - X(0, j), X(1, i) - X(1, j), X(2, i) - X(2, j)};
        double d[3] = {dx[0], dx[1],
                       dx[2] > L / 2 ? dx[2] - L : (dx[2] < -L / 2 ? dx[2] + L : dx[2])};
        const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double sigma = 0.5 * (diameter[i] + diameter[j]);
        const double v[3] = {0, 0, 0};
        if (r2 < sigma * sigma) expected.push(i, j, d, r2, 0.0, v);
      });
      ContactRows rows;
      rows.push(-1, -1, std::array<double, 3>{9, 9, 9}.data(), 81.0, 0.0,
                std::array<double, 3>{0, 0, 0}.data()); // a row already there stays first
      PairSearch search;
      const std::size_t kept = search.gather(
          simd::Doubles(), cells, X, polydisperse ? diameter.data() : nullptr, 1.0, L, rows);
      SCOPED_TRACE("n = " + std::to_string(n) + (polydisperse ? ", several diameters" : ""));
      ASSERT_EQ(kept, expected.size());
      ASSERT_EQ(rows.size(), kept + 1);
      EXPECT_EQ(rows.i[0], -1);
      if (n == 400) {
        EXPECT_GT(kept, 100u); // the dense case exercises full vectors
      }
      for (std::size_t m = 0; m < kept; ++m) {
        EXPECT_EQ(rows.i[m + 1], expected.i[m]);
        EXPECT_EQ(rows.other[m + 1], expected.other[m]);
        for (auto column : {&ContactRows::dx, &ContactRows::dy, &ContactRows::dz, &ContactRows::r2})
          EXPECT_EQ(std::memcmp(&(rows.*column)[m + 1], &(expected.*column)[m], sizeof(double)), 0);
      }
    }
}

} // namespace perigran_tests::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <hwy/tests/hwy_gtest.h>

namespace perigran_tests {
HWY_BEFORE_TEST(NeighbourSearch);
HWY_EXPORT_AND_TEST_P(NeighbourSearch, BatchedWallSearchVisitsWhatTheReferenceVisitsInItsOrder);
HWY_EXPORT_AND_TEST_P(NeighbourSearch, BatchedSmoothWallSearchVisitsWhatTheReferenceVisits);
HWY_BEFORE_TEST(PairSearch);
HWY_EXPORT_AND_TEST_P(PairSearch, KeepsTheScalarLoopsRowsBitForBit);
} // namespace perigran_tests
#endif // HWY_ONCE
