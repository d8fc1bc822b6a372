// The wall a simulation runs against: one of the models below, chosen once from effects.wall and
// visited where the step loop is instantiated (no virtual call per contact). Every model has
// a constructor from the Scene and these members:
// - update(t): sets the wall to time t;
// - for_each_contact(x, y, z, d_i, visit): visit(key, dx, r2, σ, v_wall) per touching element;
// - write_contacts(position, diameter_of, reserve): reserve(most, out) once with a bound on the
//   rows to come (WallContactColumns out: where they go, with room for simd::kPad more), then the
//   same contacts for every sphere as rows (i, key, dx, r2, σ, v_wall), sphere by sphere in
//   increasing i; returns how many (what the neighbour loop calls);
// - escape_radius(z): beyond it a centre at height z has left the tube;
// - escape_free_radius(): below it no centre can have left;
// - frame(WallFrame&): what wall.pvd shows (spheres or a surface);
// - pressed_stiffness(k, δ): the stiffness of a sphere pressed δ into it.
// Adding a model: its header, an alternative here, and its name in WallModel and
// kWallModelNames (sim/scene/scene.h), in the same order.
#pragma once
#include <iterator>
#include <stdexcept>
#include <utility>
#include <variant>

#include "sim/scene/scene.h"
#include "sim/wall/smooth_wall.h"
#include "sim/wall/wall_lattice.h"

namespace perigran {

using Wall = std::variant<WallLattice, SmoothWall>;

static_assert(std::variant_size_v<Wall> == std::size(kWallModelNames),
              "one wall model per name in kWallModelNames, in the same order");

namespace detail {
template <std::size_t I = 0> Wall make_wall_at(const Scene& scene, std::size_t index) {
  if constexpr (I < std::variant_size_v<Wall>) {
    if (index == I) return Wall(std::in_place_index<I>, scene);
    return make_wall_at<I + 1>(scene, index);
  } else {
    throw std::logic_error("effects.wall names no wall model");
  }
}
} // namespace detail

// The model the scene declares, at t = 0.
inline Wall make_wall(const Scene& scene) {
  return detail::make_wall_at(scene, static_cast<std::size_t>(scene.effects.wall));
}

// f(model) with the model's own type, for code written once over every model.
template <class Visitor> decltype(auto) visit_wall(Wall& wall, Visitor&& f) {
  return std::visit(std::forward<Visitor>(f), wall);
}
template <class Visitor> decltype(auto) visit_wall(const Wall& wall, Visitor&& f) {
  return std::visit(std::forward<Visitor>(f), wall);
}

} // namespace perigran
