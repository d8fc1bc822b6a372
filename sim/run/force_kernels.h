// Every neighbour loop a run may call, compiled for one vector target: each law a scene can
// declare (every NormalLaw, and FrictionLaw: sim/contact/contact_laws.h) × sphere sizes × wall
// model (every alternative of Wall: sim/wall/wall_model.h). Simulation::prepare picks one; the
// relaxation of the initial placement uses SpringDashpot. sim/run/force_kernels.cpp compiles the
// set once for every target of the build (sim/simd/targets.h) and hands out the one for the
// widest target the CPU runs. A new law or wall model is compiled here without an edit; its
// force_kernel<…>() getters are instantiated by the list in force_kernels.cpp, which a
// static_assert holds to the slots.
#pragma once
#include <cstddef>
#include <tuple>
#include <utility>
#include <variant>

#include "sim/contact/contact_forces.h"
#include "sim/contact/contact_laws.h"
#include "sim/wall/wall_model.h"

namespace perigran {

// One loop of the set, with the types it is compiled for.
template <class L, class S, class W> struct KernelSlot {
  using Law = L;
  using Sizes = S;
  using Model = W;
  ForceKernel<L, S, W> kernel = nullptr;
};

namespace detail {
template <class... T> struct TypeList { static constexpr std::size_t size = sizeof...(T); };
template <class Variant> struct alternatives;
template <class... T> struct alternatives<std::variant<T...>> { using type = TypeList<T...>; };
template <class L, class S, class Walls> struct slots_of;
template <class L, class S, class... W> struct slots_of<L, S, TypeList<W...>> {
  using type = std::tuple<KernelSlot<L, S, W>...>;
};
template <class Laws, class Walls> struct all_slots;
template <class... L, class Walls> struct all_slots<TypeList<L...>, Walls> {
  using type = decltype(std::tuple_cat(
      std::declval<typename slots_of<L, UniformSizes, Walls>::type>()...,
      std::declval<typename slots_of<L, PerSphereSizes, Walls>::type>()...));
};
template <class Variant, class Extra> struct append;
template <class... T, class Extra> struct append<std::variant<T...>, Extra> {
  using type = TypeList<T..., Extra>;
};
} // namespace detail

// Every law the loop is compiled for, and every (law, sizes, wall model) slot.
using KernelLaws = detail::append<NormalLaw, FrictionLaw>::type;
using ForceKernelSlots = detail::all_slots<KernelLaws, detail::alternatives<Wall>::type>::type;

struct ForceKernelSet {
  const char* target; // Highway's name of the target, e.g. "AVX3_DL"
  std::size_t lanes;  // doubles a vector
  ForceKernelSlots kernels;
};

// The set for the widest target of the build that this CPU runs (Highway's runtime dispatch; in a
// native build, the build's one target). hwy::SetSupportedTargetsForTest narrows the choice.
const ForceKernelSet& force_kernels();

} // namespace perigran
