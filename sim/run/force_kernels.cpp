// The neighbour loop of every law × sizes × wall model (ForceKernelSlots), compiled once for
// every vector target of the build: Highway re-includes this file for each (foreach_target.h).
#include "sim/run/force_kernels.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/simd/targets.h"
#include "sim/simd/vector_target.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sim/run/force_kernels.cpp"
#include <hwy/foreach_target.h> // IWYU pragma: keep

// The passes the loop calls first (their one definition a target), then the loop.
#include "sim/contact/pair_search-inl.h"
#include "sim/wall/smooth_wall-inl.h"
#include "sim/wall/wall_lattice-inl.h"

#include "sim/contact/contact_forces-inl.h"

HWY_BEFORE_NAMESPACE();
namespace perigran::HWY_NAMESPACE {

template <class... Slot> ForceKernelSlots this_targets_kernels(std::tuple<Slot...>*) {
  return {Slot{
      &compute_contact_forces<typename Slot::Law, typename Slot::Sizes, typename Slot::Model>}...};
}

const ForceKernelSet* GetForceKernels() {
  static const ForceKernelSet set{hwy::TargetName(HWY_TARGET),
                                  hwy::HWY_NAMESPACE::Lanes(simd::Doubles()),
                                  this_targets_kernels(static_cast<ForceKernelSlots*>(nullptr))};
  return &set;
}

} // namespace perigran::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace perigran {

HWY_EXPORT(GetForceKernels);

namespace {

// The bits of this build's targets that the CPU runs, widest first (the lowest bit is the widest).
std::vector<std::int64_t> available_target_bits() {
  std::vector<std::int64_t> bits;
  for (std::int64_t left = hwy::SupportedTargets() & HWY_TARGETS; left != 0; left &= left - 1)
    bits.push_back(left & -left);
  return bits;
}

// Narrows Highway's choice to the target PERIGRAN_VECTOR_TARGET names, once a process, saying so
// on stderr; refuses a name that is not one of available_vector_targets().
void apply_target_override() {
  static const bool applied = [] {
    const char* wanted = std::getenv("PERIGRAN_VECTOR_TARGET");
    if (wanted == nullptr || *wanted == '\0') return false;
    for (const std::int64_t bit : available_target_bits())
      if (std::strcmp(hwy::TargetName(bit), wanted) == 0) {
        hwy::SetSupportedTargetsForTest(bit);
        std::fprintf(stderr, "perigran: PERIGRAN_VECTOR_TARGET=%s: the vector passes run on %s\n",
                     wanted, wanted);
        return true;
      }
    std::string names;
    for (const std::string& name : simd::available_vector_targets())
      names += (names.empty() ? "" : ", ") + name;
    throw std::invalid_argument(std::string("PERIGRAN_VECTOR_TARGET = ") + wanted +
                                ": not a vector target of this build that this CPU runs (expected "
                                "one of " +
                                names + ")");
  }();
  (void)applied;
}

} // namespace

const ForceKernelSet& force_kernels() {
  apply_target_override();
  return *HWY_DYNAMIC_DISPATCH(GetForceKernels)();
}

template <class Law, class Sizes, class Model> ForceKernel<Law, Sizes, Model> force_kernel() {
  return std::get<KernelSlot<Law, Sizes, Model>>(force_kernels().kernels).kernel;
}

// The getters other files call (contact_forces.h declares them), one per slot: C++ has no
// explicit instantiation over a pack, so the list is written out, and held to the slots.
#define PERIGRAN_FORCE_KERNEL_GETTER(L, S)                                                         \
  template ForceKernel<L, S, WallLattice> force_kernel<L, S, WallLattice>();                       \
  template ForceKernel<L, S, SmoothWall> force_kernel<L, S, SmoothWall>();
#define PERIGRAN_FORCE_KERNEL_GETTERS(L)                                                           \
  PERIGRAN_FORCE_KERNEL_GETTER(L, UniformSizes) PERIGRAN_FORCE_KERNEL_GETTER(L, PerSphereSizes)
#define PERIGRAN_KERNEL_LAWS(X) X(SpringDashpot) X(Hertz) X(FrictionLaw)
PERIGRAN_KERNEL_LAWS(PERIGRAN_FORCE_KERNEL_GETTERS)
#define PERIGRAN_ONE(L) +1
static_assert(0 PERIGRAN_KERNEL_LAWS(PERIGRAN_ONE) == KernelLaws::size,
              "a line of PERIGRAN_KERNEL_LAWS for every law of KernelLaws");
static_assert(std::variant_size_v<Wall> == 2, "a line of PERIGRAN_FORCE_KERNEL_GETTER per model");
#undef PERIGRAN_ONE
#undef PERIGRAN_KERNEL_LAWS
#undef PERIGRAN_FORCE_KERNEL_GETTERS
#undef PERIGRAN_FORCE_KERNEL_GETTER

namespace simd {
std::vector<std::string> available_vector_targets() {
  std::vector<std::string> names;
  for (const std::int64_t bit : available_target_bits())
    names.emplace_back(hwy::TargetName(bit));
  return names;
}

std::string vector_target() {
  const ForceKernelSet& set = force_kernels();
  return std::string(set.target) + ", " + std::to_string(set.lanes) +
         (set.lanes == 1 ? " double a vector" : " doubles a vector");
}
} // namespace simd

} // namespace perigran
#endif // HWY_ONCE
