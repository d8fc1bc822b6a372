// Tangential friction over any normal law (Cundall & Strack 1979), used only when a scene declares
// effects.friction. Per contact a tangential spring ζ is carried from step to step; it is state of
// the simulation (ContactHistory), handed to the law for each contact:
//
//   ζ ← ζ − (ζ·n) n + v_t dt                       kept in the current tangent plane, then
//   stretched F_t = −k_t ζ − η_t v_t,  and if |F_t| > μ |F_n|:  F_t ← μ|F_n| F_t/|F_t|,  ζ ← −(F_t
//   + η_t v_t)/k_t
//
// with v_t the tangential velocity of i's contact point relative to j's (PairGeometry) and F_n the
// normal law's force along n. Torque on i: τ_i = (−a_i n) × F_t; on j: τ_j = (−a_j n) × F_t.
// Stored energy: the normal law's plus k_t |ζ|²/2.
#pragma once
#include <cmath>

#include "sim/contact/contact_history.h"
#include "sim/contact/pair_geometry.h"

namespace perigran {

template <class Normal> struct Friction {
  Normal normal;
  double k_t = 0, eta_t = 0, mu = 0, dt = 0;

  static constexpr bool kTangential = true;
  static constexpr bool kHistory = true;
  double wall_share() const { return normal.wall_velocity_share; }

  ContactResult evaluate(const PairGeometry& g, TangentialSpring& spring) const {
    ContactResult out = normal.evaluate(g);
    const double* n = g.n;
    double* z = spring.zeta;
    const double zn = z[0] * n[0] + z[1] * n[1] + z[2] * n[2];
    for (int c = 0; c < 3; ++c)
      z[c] += -zn * n[c] + g.v_t[c] * dt;
    double ft[3] = {-k_t * z[0] - eta_t * g.v_t[0], -k_t * z[1] - eta_t * g.v_t[1],
                    -k_t * z[2] - eta_t * g.v_t[2]};
    const double ft_norm = std::sqrt(ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]);
    const double limit = mu * std::fabs(out.normal_force);
    if (ft_norm > limit) { // sliding: the spring holds exactly the Coulomb force
      const double scale = ft_norm > 0 ? limit / ft_norm : 0.0;
      for (int c = 0; c < 3; ++c) {
        ft[c] *= scale;
        z[c] = -(ft[c] + eta_t * g.v_t[c]) / k_t;
      }
    }
    for (int c = 0; c < 3; ++c)
      out.force[c] += ft[c];
    // τ = (−a n) × F_t for i, and the same with a_j for j (its contact point is at +a_j n, force
    // −F_t).
    const double nxf[3] = {n[1] * ft[2] - n[2] * ft[1], n[2] * ft[0] - n[0] * ft[2],
                           n[0] * ft[1] - n[1] * ft[0]};
    for (int c = 0; c < 3; ++c) {
      out.torque_i[c] = -g.arm_i * nxf[c];
      out.torque_j[c] = -g.arm_j * nxf[c];
    }
    return out;
  }
  // The normal law's energy plus k_t |ζ|²/2 of the (already updated) spring.
  double energy(const PairGeometry& g, const TangentialSpring& spring) const {
    const double* z = spring.zeta;
    return normal.energy(g) + 0.5 * k_t * (z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
  }
};

} // namespace perigran
