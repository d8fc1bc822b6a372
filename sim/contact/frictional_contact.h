// Normal spring–dashpot plus tangential friction (Cundall & Strack 1979), used only when a scene
// declares effects.friction. Per contact a tangential spring ζ is carried from step to step:
//
//   v_c = v_ij − (a_i ω_i + a_j ω_j) × n          velocity of i's contact point relative to j's
//   v_t = v_c − (v_c·n) n                          its tangential part
//   ζ ← ζ − (ζ·n) n + v_t dt                       kept in the current tangent plane, then stretched
//   F_t = −k_t ζ − η_t v_t,  and if |F_t| > μ |F_n|:  F_t ← μ|F_n| F_t/|F_t|,  ζ ← −(F_t + η_t v_t)/k_t
//
// with a_i = d_i/2 the lever arm. Torque on i: τ_i = (−a_i n) × F_t; on j: τ_j = (−a_j n) × F_t.
// Springs of pairs that stopped touching are dropped after each evaluation.
#pragma once
#include <cmath>
#include <cstdint>
#include <algorithm>
#include <unordered_map>
#include <vector>

#include "sim/contact/spring_dashpot.h"

namespace perigran {

struct TangentialSpring {
  double zeta[3] = {0, 0, 0};
  std::int64_t touched = -1; // evaluation in which the pair last touched
};

class FrictionalSpringDashpot {
public:
  FrictionalSpringDashpot(double k, double eta, double k_t, double eta_t, double mu, double dt,
                          std::int64_t key_stride)
      : k_(k), eta_(eta), k_t_(k_t), eta_t_(eta_t), mu_(mu), dt_(dt), stride_(key_stride) {}

  void bind(ParticleState& s) {
    velocity_ = s.velocity.data();
    omega_ = s.angular_velocity.data();
    torque_ = s.torque.data();
    diameter_ = s.diameter.data();
    s.torque.setZero();
    ++evaluation_;
  }
  // Forget the springs of pairs not seen in this evaluation.
  void end_evaluation() {
    for (auto it = springs_.begin(); it != springs_.end();)
      it = it->second.touched == evaluation_ ? std::next(it) : springs_.erase(it);
  }

  double mobile(std::int64_t i, std::int64_t j, const double dx[3], double r2, double sigma,
                double f[3]) const {
    const double* vi = velocity_ + 3 * i;
    const double* vj = velocity_ + 3 * j;
    const double dv[3] = {vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]};
    return contact(i, j, i * stride_ + j, dx, dv, r2, sigma, 0.5 * diameter_[j], f);
  }
  double wall(std::int64_t i, std::int64_t wall_key, const double dx[3], double r2, double sigma,
              const double v_wall[3], double f[3]) const {
    const double* vi = velocity_ + 3 * i;
    const double dv[3] = {vi[0] - v_wall[0], vi[1] - v_wall[1], vi[2] - v_wall[2]};
    // Wall elements do not rotate: lever arm 0 on their side.
    return contact(i, -1, i * stride_ + stride_ - 1 - wall_key, dx, dv, r2, sigma, 0.0, f);
  }

  std::size_t springs() const { return springs_.size(); }
  // For checkpoints: the springs in key order, and their restoration.
  std::vector<std::pair<std::int64_t, TangentialSpring>> export_springs() const {
    std::vector<std::pair<std::int64_t, TangentialSpring>> out(springs_.begin(), springs_.end());
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    return out;
  }
  std::int64_t evaluation() const { return evaluation_; }
  void import_springs(const std::vector<std::pair<std::int64_t, TangentialSpring>>& springs,
                      std::int64_t evaluation) {
    springs_.clear();
    for (const auto& [key, spring] : springs) springs_[key] = spring;
    evaluation_ = evaluation;
  }

private:
  double contact(std::int64_t i, std::int64_t j, std::int64_t key, const double dx[3], const double dv[3],
                 double r2, double sigma, double arm_j, double f[3]) const {
    const double r = std::sqrt(r2), inv_r = 1.0 / r;
    const double n[3] = {dx[0] * inv_r, dx[1] * inv_r, dx[2] * inv_r};
    const double xi = sigma - r;
    const double arm_i = 0.5 * diameter_[i];
    // Rolling part: (a_i ω_i + a_j ω_j) × n.
    double w[3] = {arm_i * omega_[3 * i], arm_i * omega_[3 * i + 1], arm_i * omega_[3 * i + 2]};
    if (j >= 0)
      for (int c = 0; c < 3; ++c) w[c] += arm_j * omega_[3 * j + c];
    const double vc[3] = {dv[0] - (w[1] * n[2] - w[2] * n[1]), dv[1] - (w[2] * n[0] - w[0] * n[2]),
                          dv[2] - (w[0] * n[1] - w[1] * n[0])};
    const double vn = vc[0] * n[0] + vc[1] * n[1] + vc[2] * n[2];
    const double vt[3] = {vc[0] - vn * n[0], vc[1] - vn * n[1], vc[2] - vn * n[2]};
    const double fn = normal_force(k_, eta_, dx, inv_r, xi, (dv[0] * n[0] + dv[1] * n[1] + dv[2] * n[2]), f);

    TangentialSpring& spring = springs_[key];
    spring.touched = evaluation_;
    double* z = spring.zeta;
    const double zn = z[0] * n[0] + z[1] * n[1] + z[2] * n[2];
    for (int c = 0; c < 3; ++c) z[c] += -zn * n[c] + vt[c] * dt_;
    double ft[3] = {-k_t_ * z[0] - eta_t_ * vt[0], -k_t_ * z[1] - eta_t_ * vt[1], -k_t_ * z[2] - eta_t_ * vt[2]};
    const double ft_norm = std::sqrt(ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]);
    const double limit = mu_ * std::fabs(fn);
    if (ft_norm > limit) { // sliding: the spring holds exactly the Coulomb force
      const double scale = ft_norm > 0 ? limit / ft_norm : 0.0;
      for (int c = 0; c < 3; ++c) {
        ft[c] *= scale;
        z[c] = -(ft[c] + eta_t_ * vt[c]) / k_t_;
      }
    }
    for (int c = 0; c < 3; ++c) f[c] += ft[c];
    // τ = (−a n) × F_t for i, and the same with a_j for j (its contact point is at +a_j n, force −F_t).
    const double nxf[3] = {n[1] * ft[2] - n[2] * ft[1], n[2] * ft[0] - n[0] * ft[2], n[0] * ft[1] - n[1] * ft[0]};
    for (int c = 0; c < 3; ++c) torque_[3 * i + c] -= arm_i * nxf[c];
    if (j >= 0)
      for (int c = 0; c < 3; ++c) torque_[3 * j + c] -= arm_j * nxf[c];
    return xi;
  }

  double k_, eta_, k_t_, eta_t_, mu_, dt_;
  std::int64_t stride_;
  const double* velocity_ = nullptr;
  const double* omega_ = nullptr;
  double* torque_ = nullptr;
  const double* diameter_ = nullptr;
  std::int64_t evaluation_ = 0;
  mutable std::unordered_map<std::int64_t, TangentialSpring> springs_;
};

} // namespace perigran
