// State of the mobile spheres: one contiguous array per property (structure of arrays), so that
// HDF5, VTK and the renderer take the columns without copies.
#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace perigran {

struct ParticleState {
  Eigen::Matrix3Xd position; // column i: (x, y, z) of sphere i, z wrapped into [0, L)
  Eigen::Matrix3Xd velocity;
  // Total force on each sphere at the last evaluation, divided by its mass when the spheres are
  // polydisperse (so the integrators read it as the acceleration; for the paper's unit masses it
  // is the force itself).
  Eigen::Matrix3Xd force;
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>
      image;                // periodic images crossed: z_unwrapped = z + image L
  Eigen::VectorXd diameter; // d_i (all 1 for the paper's monodisperse spheres)
  Eigen::VectorXd mass;     // m_i = m (d_i / d)³
  // Rotation, only with friction (zero columns otherwise): ω_i and torque / moment of inertia.
  Eigen::Matrix3Xd angular_velocity;
  Eigen::Matrix3Xd torque;
  double time = 0;
  std::int64_t step = 0;

  explicit ParticleState(std::int64_t n = 0)
      : position(Eigen::Matrix3Xd::Zero(3, n)), velocity(Eigen::Matrix3Xd::Zero(3, n)),
        force(Eigen::Matrix3Xd::Zero(3, n)),
        image(Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>::Zero(n)),
        diameter(Eigen::VectorXd::Ones(n)), mass(Eigen::VectorXd::Ones(n)) {}
  std::int64_t size() const { return position.cols(); }
  bool rotates() const { return angular_velocity.cols() == position.cols() && size() > 0; }
};

// The moment of inertia of a solid sphere of mass m and diameter d, I = m d²/10.
inline double moment_of_inertia(double m, double d) {
  return 0.1 * m * d * d;
}

// Wraps every z into [0, L), counting the periodic images crossed in `image`. One image per call
// is enough: between calls a sphere moves far less than L (a step, or one relaxation move).
inline void wrap_periodic(ParticleState& s, double length) {
  for (std::int64_t i = 0; i < s.size(); ++i) {
    double& z = s.position(2, i);
    if (z >= length)
      z -= length, ++s.image[i];
    else if (z < 0)
      z += length, --s.image[i];
  }
}

// What the last force evaluation saw, for the diagnostics.
struct ContactStats {
  std::int64_t contacts = 0;    // overlapping pairs, mobile–mobile and mobile–wall
  double max_overlap = 0;       // largest ξ = σ_ij − |r_ij| over those pairs (units of d)
  double max_overlap_share = 0; // largest ξ / σ_ij (the guard's measure; = max_overlap for d = 1)
};

} // namespace perigran
