// The tube wall: N_w = N'_w × N_l spheres of diameter d on the appendix's nearly hexagonal
// (θ, z) lattice. Layer k sits at z_k = k L / N_l; sphere j of layer k at θ = (j + (k mod 2)/2)·2π/N'_w.
// Each sphere's radial position follows Eq. (sinusoidal motion),
//   r(t; z) = (a + d/2) + b sin(2π (c t + z) / λ),
// and θ, z never change. The radius depends on the layer only, so update(t) costs one sincos plus
// N_l multiply-adds (an angle-addition table), not N_w trigonometric evaluations.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "scene/scene.h"

namespace perigran {

class WallLattice {
public:
  explicit WallLattice(const Scene& scene);

  // Sets the layer radii and radial velocities for time t.
  void update(double t);

  // Eq. (sinusoidal motion) evaluated directly, for checks.
  double radius_formula(double t, double z) const;

  int layers() const { return layers_; }
  int per_layer() const { return per_layer_; }
  std::int64_t size() const { return static_cast<std::int64_t>(layers_) * per_layer_; }
  double layer_spacing() const { return layer_spacing_; }
  double angle_step() const { return angle_step_; }
  double mean_radius() const { return mean_radius_; }
  double amplitude() const { return amplitude_; }
  double time() const { return time_; }

  double layer_z(int layer) const { return layer * layer_spacing_; }
  double layer_radius(int layer) const { return radius_[layer]; }
  double layer_radial_velocity(int layer) const { return radial_velocity_[layer]; }
  // Azimuth offset of a layer: alternate layers are shifted by half a step.
  double layer_angle_offset(int layer) const { return (layer & 1) ? 0.5 * angle_step_ : 0.0; }
  // cos θ and sin θ of sphere j in a layer of the given parity (tables, no trigonometry per step).
  double cos_theta(int parity, int j) const { return cos_[parity][j]; }
  double sin_theta(int parity, int j) const { return sin_[parity][j]; }

  // Sphere index = layer * per_layer + j.
  Eigen::Vector3d position(std::int64_t index) const;
  Eigen::Vector3d velocity(std::int64_t index) const;
  // All positions / velocities at the current time, as 3 × N_w columns (for frames).
  void fill_positions(Eigen::Matrix3Xd& out) const;
  void fill_velocities(Eigen::Matrix3Xd& out) const;
  // Both at once in single precision (wall frames), layer by layer.
  void fill(Eigen::Matrix3Xf& position, Eigen::Matrix3Xf& velocity) const;

private:
  int layers_, per_layer_;
  double length_, wavelength_, speed_, amplitude_, mean_radius_;
  double layer_spacing_, angle_step_;
  double time_ = 0;
  std::vector<double> phase_cos_, phase_sin_; // cos, sin of 2π z_k / λ
  std::vector<double> radius_, radial_velocity_;
  std::vector<double> cos_[2], sin_[2];
};

} // namespace perigran
