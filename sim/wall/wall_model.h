// The wall a simulation runs against: one of the models of Wall, chosen once from effects.wall and
// visited where the step loop is instantiated (no virtual call per contact). What a model is, is
// the concept WallModelType below, checked for every alternative of Wall.
// Adding a model: its header, an alternative of Wall, and its name in WallModel and
// kWallModelNames (sim/scene/scene.h), in the same order.
#pragma once
#include <concepts>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <utility>
#include <variant>

#include "sim/scene/scene.h"
#include "sim/wall/smooth_wall.h"
#include "sim/wall/wall_frame.h"
#include "sim/wall/wall_lattice.h"

namespace perigran {

namespace detail {
// What for_each_contact hands each touching wall element to.
struct ContactVisitProbe {
  void operator()(std::int64_t key, const double* dx, double r2, double sigma,
                  const double* v_wall) const;
};
} // namespace detail

// A wall model. Its members:
// - a constructor from the Scene (the wall at t = 0);
// - update(t): sets the wall to time t, from t alone (calling it twice with one t changes nothing);
// - for_each_contact(x, y, z, d_i, visit): visit(key, dx, r2, σ, v_wall) for every wall element
//   touching a sphere of diameter d_i centred at (x, y, z) (z in [0, L)); dx = r_i − r_w,
//   r2 = |dx|², σ = (d_i + d_w)/2, v_wall the element's velocity;
// - write_contacts(d, position, diameter_of, reserve, scratch): the same contacts of every sphere
//   as rows, in for_each_contact's order, with Highway vectors of the tag d (sim/wall/
//   wall_contacts.h: reserve(most, out) once with a bound on the rows, then the rows; returns how
//   many), its working memory in the caller's W::Scratch (the wall itself stays const and can be
//   shared). The tag is a target's, so the concept cannot name it: the neighbour loop's
//   instantiation checks it;
// - escape_radius(z): beyond it a centre at height z has left the tube; escape_free_radius():
//   below it no centre can have left;
// - frame(WallFrame&): what wall.pvd shows (spheres or a surface);
// - pressed_stiffness(k, δ): the stiffness of a sphere pressed δ into it (the stability bound).
// A model that stands for many springs with one contact (the smooth wall) also has
// weigh(g, x, y): it sets g's spring, dashpot and energy weights (PairGeometry) for a contact the
// loop has measured; the loop and every energy sum call it where it exists (WeightedWallModel).
template <class W>
concept WallModelType = std::constructible_from<W, const Scene&> &&
    requires(W wall, const W& view, double x, WallFrame& frame, detail::ContactVisitProbe visit) {
  wall.update(x);
  view.for_each_contact(x, x, x, x, visit);
  { view.escape_radius(x) } -> std::convertible_to<double>;
  { view.escape_free_radius() } -> std::convertible_to<double>;
  view.frame(frame);
  { view.pressed_stiffness(x, x) } -> std::convertible_to<double>;
};

template <class W, class Geometry>
concept WeightedWallModel = WallModelType<W> && requires(const W& wall, Geometry& g, double x) {
  wall.weigh(g, x, x);
};

using Wall = std::variant<WallLattice, SmoothWall>;

template <class... W> constexpr bool every_model_is_one(const std::variant<W...>*) {
  return (WallModelType<W> && ...);
}
static_assert(every_model_is_one(static_cast<const Wall*>(nullptr)),
              "every alternative of Wall is a WallModelType");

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
