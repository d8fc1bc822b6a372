// Every neighbour loop a run may call, compiled for one vector target: the laws, sphere sizes and
// wall models a scene can declare (Simulation::prepare picks one; the relaxation of the initial
// placement uses SpringDashpot). sim/contact/force_kernels.cpp compiles the set once for every
// target of the build (sim/simd/targets.h) and hands out the one for the widest target the CPU
// runs.
#pragma once
#include <cstddef>
#include <tuple>

#include "sim/contact/contact_forces.h"
#include "sim/contact/friction.h"
#include "sim/contact/spring_dashpot.h"
#include "sim/wall/smooth_wall.h"
#include "sim/wall/wall_lattice.h"

namespace perigran {

using FrictionalSpringDashpot = Friction<SpringDashpot>;

// X(law, sizes, wall model) for every loop that is compiled.
#define PERIGRAN_FORCE_KERNELS(X)                                                                  \
  X(SpringDashpot, UniformSizes, WallLattice)                                                      \
  X(SpringDashpot, UniformSizes, SmoothWall)                                                       \
  X(SpringDashpot, PerSphereSizes, WallLattice)                                                    \
  X(SpringDashpot, PerSphereSizes, SmoothWall)                                                     \
  X(FrictionalSpringDashpot, UniformSizes, WallLattice)                                            \
  X(FrictionalSpringDashpot, UniformSizes, SmoothWall)                                             \
  X(FrictionalSpringDashpot, PerSphereSizes, WallLattice)                                          \
  X(FrictionalSpringDashpot, PerSphereSizes, SmoothWall)

#define PERIGRAN_FORCE_KERNEL_TYPE(L, S, W) ForceKernel<L, S, W>,
struct ForceKernelSet {
  const char* target; // Highway's name of the target, e.g. "AVX3_DL"
  std::size_t lanes;  // doubles a vector
  std::tuple<PERIGRAN_FORCE_KERNELS(PERIGRAN_FORCE_KERNEL_TYPE) std::nullptr_t> kernels;
};
#undef PERIGRAN_FORCE_KERNEL_TYPE

// The set for the widest target of the build that this CPU runs (Highway's runtime dispatch; in a
// native build, the build's one target). hwy::SetSupportedTargetsForTest narrows the choice.
const ForceKernelSet& force_kernels();

} // namespace perigran
