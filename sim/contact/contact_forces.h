// The neighbour loop, written once as a template over the contact law, the sphere sizes and the
// wall model (no virtual call and no feature flag per pair: the Simulation picks one
// instantiation when the scene is loaded). Mobile–mobile pairs come from the slab cell list;
// wall contacts from the wall model's own search (the lattice is indexed directly). For each
// touching pair the loop computes the PairGeometry once, asks the law (a pure evaluator, handed
// its spring from the ContactHistory when it keeps one) and accumulates forces and torques.
#pragma once
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "sim/contact/contact_history.h"
#include "sim/contact/neighbor_scratch.h"
#include "sim/contact/pair_geometry.h"
#include "sim/neighbor/cell_list.h"
#include "sim/simd/padding.h"
#include "sim/state/particle_state.h"

namespace perigran {

// Every sphere has diameter d (the paper): σ_ij = d, folded into constants by the compiler.
struct UniformSizes {
  double d = 1.0;
  double d2 = d * d; // σ², computed once (a register the hot loop need not rebuild per pair)
  explicit UniformSizes(double diameter = 1.0) : d(diameter), d2(diameter * diameter) {}
  void bind(const ParticleState&) {}
  double pair(std::int64_t, std::int64_t) const { return d; }
  double pair_squared(std::int64_t, std::int64_t) const { return d2; }
  double of(std::int64_t) const { return d; }
  const double* diameters() const { return nullptr; } // PairSearch: every sphere has diameter d
};

// Polydisperse: σ_ij = (d_i + d_j)/2.
struct PerSphereSizes {
  const double* diameter = nullptr;
  void bind(const ParticleState& s) { diameter = s.diameter.data(); }
  double pair(std::int64_t i, std::int64_t j) const { return 0.5 * (diameter[i] + diameter[j]); }
  double pair_squared(std::int64_t i, std::int64_t j) const { return pair(i, j) * pair(i, j); }
  double of(std::int64_t i) const { return diameter[i]; }
  const double* diameters() const { return diameter; }
};

// The geometry of a touching pair (r2 < σ²); dv is v_i − v_j. For tangential laws also the
// contact-point velocity, with ω from the state (null when the spheres do not rotate).
template <class Law>
inline void pair_geometry(PairGeometry& g, const double dx[3], double r2, double sigma,
                          const double dv[3], double arm_i, double arm_j, const double* omega_i,
                          const double* omega_j) {
  g.r = std::sqrt(r2);
  g.inv_r = 1.0 / g.r;
  g.xi = sigma - g.r;
  g.sigma = sigma;
  for (int c = 0; c < 3; ++c)
    g.dx[c] = dx[c];
  g.v_n = (dv[0] * dx[0] + dv[1] * dx[1] + dv[2] * dx[2]) * g.inv_r;
  if constexpr (Law::kTangential) {
    for (int c = 0; c < 3; ++c)
      g.dv[c] = dv[c];
    const double* n = g.n;
    for (int c = 0; c < 3; ++c)
      g.n[c] = dx[c] * g.inv_r;
    g.arm_i = arm_i, g.arm_j = arm_j;
    // Rolling part: (a_i ω_i + a_j ω_j) × n.
    double w[3] = {0, 0, 0};
    if (omega_i)
      for (int c = 0; c < 3; ++c)
        w[c] = arm_i * omega_i[c];
    if (omega_j)
      for (int c = 0; c < 3; ++c)
        w[c] += arm_j * omega_j[c];
    const double vc[3] = {dv[0] - (w[1] * n[2] - w[2] * n[1]), dv[1] - (w[2] * n[0] - w[0] * n[2]),
                          dv[2] - (w[0] * n[1] - w[1] * n[0])};
    const double vcn = vc[0] * n[0] + vc[1] * n[1] + vc[2] * n[2];
    for (int c = 0; c < 3; ++c)
      g.v_t[c] = vc[c] - vcn * n[c];
  }
}

// Evaluates the law for one contact, with its spring when the law keeps one (key() names it).
template <class Law, class Key>
inline ContactResult evaluate_contact(const Law& law, const PairGeometry& g,
                                      ContactHistory* history, Key&& key) {
  if constexpr (Law::kHistory)
    return law.evaluate(g, history->touch(key()));
  else
    return (void)history, law.evaluate(g);
}

template <class Law> inline double wall_velocity_share(const Law& law) {
  if constexpr (Law::kHistory)
    return law.wall_share();
  else
    return law.wall_velocity_share;
}

// The neighbour loop for one law × sizes × wall model, compiled for one vector target
// (contact_forces-inl.h has the loop).
template <class Law, class Sizes, class Wall>
using ForceKernel = void (*)(ParticleState&, const Wall&, NeighborScratch&, const Law&, Sizes,
                             double length, ContactStats&, ContactHistory*);

// The loop for the widest vector target this CPU runs (sim/run/force_kernels.cpp compiles it
// for every target of the build, and for the laws, sizes and wall models of ForceKernelSet).
template <class Law, class Sizes, class Wall> ForceKernel<Law, Sizes, Wall> force_kernel();

// Forces (and, for tangential laws, torques) on every sphere from every contact; `history` holds
// the springs of laws that keep them (may be null otherwise). Three passes over the rows of
// ContactRows: gather the touching pairs (mobile pairs in cell-list order, then each sphere's
// wall contacts in the wall model's order), evaluate the law on every row, add the forces in
// row order: first the pairs' (+ on i, − on j), then each sphere's wall forces summed alone and
// added to it. The sums are those of a single loop that evaluates as it gathers, on every target.
template <class Law, class Sizes, class Wall>
void compute_contact_forces(ParticleState& state, const Wall& wall, NeighborScratch& scratch,
                            const Law& law, Sizes sizes, double length, ContactStats& stats,
                            ContactHistory* history = nullptr) {
  force_kernel<Law, Sizes, Wall>()(state, wall, scratch, law, sizes, length, stats, history);
}

} // namespace perigran
