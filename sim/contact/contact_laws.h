// What a contact law is (the concepts the compiler checks), and the normal laws a scene may
// choose (contact.law). A law is a small pure evaluator of one contact's PairGeometry; the
// neighbour loop (contact_forces-inl.h) is written once over it.
//
// Adding a normal law: its header (hertz.h is the example), one alternative of NormalLaw below
// and its name in kContactLawNames (sim/scene/scene.h), in the same order. The neighbour loop is
// then compiled for it (sim/run/force_kernels.h) and contact.law takes it up.
#pragma once
#include <concepts>
#include <cstddef>
#include <stdexcept>
#include <variant>

#include "sim/contact/contact_history.h"
#include "sim/contact/friction.h"
#include "sim/contact/hertz.h"
#include "sim/contact/pair_geometry.h"
#include "sim/contact/spring_dashpot.h"

namespace perigran {

// A law that keeps nothing between steps. Its members:
// - kTangential: whether it needs v_t and the spheres' rotation (then it returns torques);
// - kHistory: false (a law with memory is a HistoryContactLaw);
// - kMatchedToSmoothWall: whether SmoothWall::weigh's weights (derived for the linear law) hold
//   for it; a law without them runs against the lattice only;
// - wall_velocity_share: the share of the wall's velocity its dashpot sees (contact.wall_damping);
// - evaluate(g): the force on i from j (and torques), F = normal_force n for a central law;
// - energy(g): the stored elastic energy U(ξ) with F·n = −dU/d|r| when undamped;
// - construction from {k, η, wall_velocity_share}, the scene's contact.k, contact.eta and share.
template <class L>
concept NormalContactLaw = requires(const L law, const PairGeometry& g) {
  requires !L::kHistory;
  { L::kTangential } -> std::convertible_to<bool>;
  { L::kMatchedToSmoothWall } -> std::convertible_to<bool>;
  { law.wall_velocity_share } -> std::convertible_to<double>;
  { law.evaluate(g) } -> std::same_as<ContactResult>;
  { law.energy(g) } -> std::same_as<double>;
  L{1.0, 1.0, 1.0};
};

// A law with a tangential spring per contact, carried in ContactHistory (friction.h):
// evaluate(g, spring) updates the spring and returns force and torques; wall_share() as
// wall_velocity_share; energy(g, spring) the normal law's energy plus the spring's.
template <class L>
concept HistoryContactLaw = requires(const L law, const PairGeometry& g, TangentialSpring& s) {
  requires L::kHistory;
  { L::kTangential } -> std::convertible_to<bool>;
  { law.wall_share() } -> std::convertible_to<double>;
  { law.evaluate(g, s) } -> std::same_as<ContactResult>;
  { law.energy(g, s) } -> std::same_as<double>;
};

template <class L>
concept ContactLaw = NormalContactLaw<L> || HistoryContactLaw<L>;

// The normal laws of contact.law, in the order of kContactLawNames: the paper's linear spring and
// dashpot (the default), and Hertz's.
using NormalLaw = std::variant<SpringDashpot, Hertz>;
namespace detail {
template <std::size_t I = 0>
NormalLaw make_normal_law_at(std::size_t index, double k, double eta, double share) {
  if constexpr (I < std::variant_size_v<NormalLaw>) {
    using Law = std::variant_alternative_t<I, NormalLaw>;
    static_assert(NormalContactLaw<Law>, "every alternative of NormalLaw is a NormalContactLaw");
    if (index == I) return NormalLaw(std::in_place_index<I>, Law{k, eta, share});
    return make_normal_law_at<I + 1>(index, k, eta, share);
  } else {
    throw std::logic_error("contact.law names no law of NormalLaw");
  }
}
} // namespace detail

// The alternative `index` (a ContactLawKind) of NormalLaw, from the scene's contact.k, contact.eta
// and wall share.
template <class Kind>
NormalLaw make_normal_law(Kind index, double k, double eta, double wall_velocity_share) {
  return detail::make_normal_law_at(static_cast<std::size_t>(index), k, eta, wall_velocity_share);
}
// Friction (effects.friction) runs over the paper's law.
using FrictionLaw = Friction<SpringDashpot>;

static_assert(HistoryContactLaw<FrictionLaw>);

} // namespace perigran
