#include "sim/wall/wall_lattice.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace perigran {

WallLattice::WallLattice(const Scene& scene)
    : layers_(scene.derived.layers), per_layer_(scene.derived.per_layer),
      length_(scene.tube.length), wavelength_(scene.tube.wavelength), speed_(scene.derived.c),
      amplitude_(scene.derived.b), mean_radius_(scene.tube.a + scene.tube.wall_diameter / 2),
      layer_spacing_(scene.tube.length / scene.derived.layers),
      angle_step_(2 * M_PI / scene.derived.per_layer), wall_diameter_(scene.tube.wall_diameter),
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
  for (int k = 0; k < layers_; ++k) {
    const double s = sA * phase_cos_[k] + cA * phase_sin_[k];
    const double c = cA * phase_cos_[k] - sA * phase_sin_[k];
    radius_[k] = mean_radius_ + amplitude_ * s;
    radial_velocity_[k] = velocity_amplitude * c;
  }
  // reach_ (wall_lattice.h), from the radii padded periodically by w = lift_.size() layers on
  // each side: R_{s−o} is padded[s + w − o], R_{s+1+o} is padded[s + w + 1 + o].
  const int w = static_cast<int>(lift_.size());
  std::vector<double>& p = padded_radius_;
  p.resize(layers_ + 2 * w + 1);
  for (int t = 0; t < layers_ + 2 * w + 1; ++t) {
    int k = t - w;
    while (k < 0)
      k += layers_;
    while (k >= layers_)
      k -= layers_;
    p[t] = radius_[k];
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
  std::int64_t i = 0;
  for (int k = 0; k < layers_; ++k) {
    const auto& c = cos_[k & 1];
    const auto& s = sin_[k & 1];
    const double R = radius_[k], Rdot = radial_velocity_[k], z = layer_z(k);
    for (int j = 0; j < per_layer_; ++j, ++i) {
      out.points.col(i) << static_cast<float>(R * c[j]), static_cast<float>(R * s[j]),
          static_cast<float>(z);
      out.velocities.col(i) << static_cast<float>(Rdot * c[j]), static_cast<float>(Rdot * s[j]),
          0.0f;
    }
  }
}

double WallLattice::pressed_stiffness(double k, double depth) const {
  return k * M_PI * (2 * depth - depth * depth) / (arc_spacing_ * layer_spacing_);
}

} // namespace perigran
