#include "sim/wall/wall_lattice.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/simd/padding.h"

namespace perigran {

WallLattice::WallLattice(const Scene& scene)
    : layers_(scene.derived.layers), per_layer_(scene.derived.per_layer),
      length_(scene.tube.length), wavelength_(scene.tube.wavelength), speed_(scene.derived.c),
      amplitude_(scene.derived.b), mean_radius_(scene.tube.a + scene.tube.wall_diameter / 2),
      layer_spacing_(scene.tube.length / scene.derived.layers),
      angle_step_(2 * M_PI / scene.derived.per_layer), inv_angle_step_(1.0 / angle_step_),
      wall_diameter_(scene.tube.wall_diameter),
      arc_spacing_(2 * M_PI * (scene.tube.a + scene.particles.diameter / 2) /
                   scene.derived.per_layer) {
  phase_cos_.resize(layers_);
  phase_sin_.resize(layers_);
  radius_.resize(layers_);
  radial_velocity_.resize(layers_);
  // lift_[o] for the layers o l_z (less the slack) from a slab's nearer edge that the widest
  // sphere can reach; no more of them than there are layers.
  const double reach = 0.5 * (scene.derived.max_diameter + wall_diameter_) + kReachSlack;
  for (int o = 0; o < layers_; ++o) {
    const double gap = std::max(0.0, o * layer_spacing_ - kReachSlack);
    if (gap >= reach) break;
    lift_.push_back(std::sqrt(reach * reach - gap * gap));
  }
  reach_.resize(layers_);
  for (int k = 0; k < layers_; ++k) {
    const double phase = 2 * M_PI * layer_z(k) / wavelength_;
    phase_cos_[k] = std::cos(phase);
    phase_sin_[k] = std::sin(phase);
  }
  for (int parity = 0; parity < 2; ++parity) {
    cos_[parity].resize(per_layer_);
    sin_[parity].resize(per_layer_);
    for (int j = 0; j < per_layer_; ++j) {
      const double theta = (j + 0.5 * parity) * angle_step_;
      cos_[parity][j] = std::cos(theta);
      sin_[parity][j] = std::sin(theta);
    }
    for (auto [table, padded] : {std::pair{&cos_[parity], &padded_cos_[parity]},
                                 std::pair{&sin_[parity], &padded_sin_[parity]}})
      for (int copy = 0; copy < 3; ++copy)
        padded->insert(padded->end(), table->begin(), table->end());
    for (auto* padded : {&padded_cos_[parity], &padded_sin_[parity]})
      padded->resize(padded->size() + simd::kPad, 0.0);
  }
  update(0.0);
}

void WallLattice::update(double t) {
  time_ = t;
  // sin(A + B_k) = sin A cos B_k + cos A sin B_k, A = 2π c t / λ (reduced mod λ for precision).
  const double omega = 2 * M_PI / wavelength_;
  const double A = omega * std::fmod(speed_ * t, wavelength_);
  const double sA = std::sin(A), cA = std::cos(A);
  const double velocity_amplitude = amplitude_ * omega * speed_;
  // Through local pointers, so that the compiler may run the loop in vectors (lane by lane the
  // same operations).
  const double* __restrict phase_cos = phase_cos_.data();
  const double* __restrict phase_sin = phase_sin_.data();
  double* __restrict radius = radius_.data();
  double* __restrict radial_velocity = radial_velocity_.data();
  const double mean_radius = mean_radius_, amplitude = amplitude_;
#pragma omp simd
  for (int k = 0; k < layers_; ++k) {
    const double s = sA * phase_cos[k] + cA * phase_sin[k];
    const double c = cA * phase_cos[k] - sA * phase_sin[k];
    radius[k] = mean_radius + amplitude * s;
    radial_velocity[k] = velocity_amplitude * c;
  }
  // reach_ (wall_lattice.h), from the radii padded periodically by w = lift_.size() layers on
  // each side: R_{s−o} is padded[s + w − o], R_{s+1+o} is padded[s + w + 1 + o].
  const int w = static_cast<int>(lift_.size());
  std::vector<double>& p = padded_radius_;
  p.resize(layers_ + 2 * w + 1 + simd::kPad);
  if (w + 1 <= layers_) { // three copies: the last w layers, all of them, the first w + 1
    std::copy(radius_.end() - w, radius_.end(), p.begin());
    std::copy(radius_.begin(), radius_.end(), p.begin() + w);
    std::copy(radius_.begin(), radius_.begin() + w + 1, p.begin() + w + layers_);
  } else { // a tube of fewer layers than the reach spans: layer by layer
    for (int t = 0; t < layers_ + 2 * w + 1; ++t) {
      int k = t - w;
      while (k < 0)
        k += layers_;
      while (k >= layers_)
        k -= layers_;
      p[t] = radius_[k];
    }
  }
  std::fill(reach_.begin(), reach_.end(), std::numeric_limits<double>::infinity());
  for (int o = 0; o < w; ++o)
    for (int s = 0; s < layers_; ++s)
      reach_[s] = std::min(reach_[s], std::min(p[s + w - o], p[s + w + 1 + o]) - lift_[o]);
}

double WallLattice::radius_formula(double t, double z) const {
  return mean_radius_ + amplitude_ * std::sin(2 * M_PI * (speed_ * t + z) /
                                              wavelength_); // Scene::wall_centre_radius
}

Eigen::Vector3d WallLattice::position(std::int64_t index) const {
  const int k = static_cast<int>(index / per_layer_), j = static_cast<int>(index % per_layer_);
  return {radius_[k] * cos_[k & 1][j], radius_[k] * sin_[k & 1][j], layer_z(k)};
}

Eigen::Vector3d WallLattice::velocity(std::int64_t index) const {
  const int k = static_cast<int>(index / per_layer_), j = static_cast<int>(index % per_layer_);
  return {radial_velocity_[k] * cos_[k & 1][j], radial_velocity_[k] * sin_[k & 1][j], 0.0};
}

void WallLattice::frame(WallFrame& out) const {
  out.points.resize(3, size());
  out.velocities.resize(3, size());
  out.sphere_diameter = wall_diameter_;
  out.triangles.clear();
  // Straight into the columns' storage (x, y, z of sphere i at 3 i), not through Eigen's comma
  // initialiser a column at a time.
  float* __restrict P = out.points.data();
  float* __restrict U = out.velocities.data();
  for (int k = 0; k < layers_; ++k) {
    const double* __restrict c = cos_[k & 1].data();
    const double* __restrict s = sin_[k & 1].data();
    const double R = radius_[k], Rdot = radial_velocity_[k];
    const auto z = static_cast<float>(layer_z(k));
    for (int j = 0; j < per_layer_; ++j, P += 3, U += 3) {
      P[0] = static_cast<float>(R * c[j]), P[1] = static_cast<float>(R * s[j]), P[2] = z;
      U[0] = static_cast<float>(Rdot * c[j]), U[1] = static_cast<float>(Rdot * s[j]), U[2] = 0.0f;
    }
  }
}

double WallLattice::pressed_stiffness(double k, double depth) const {
  return k * M_PI * (2 * depth - depth * depth) / (arc_spacing_ * layer_spacing_);
}

} // namespace perigran
