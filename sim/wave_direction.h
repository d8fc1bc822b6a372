// The one sign convention every output shares: the paper's wall
// r(t; z) = (a + d/2) + b sin(2π(ct + z)/λ) travels toward −z, and fluxes, fields, kymographs,
// rendered colours and ParaView views all report the velocity along the wave, u = −v_z.
// Every folder may include this file, as it may sim/version.h.
#pragma once

namespace perigran {

// Unit vector of the wave's travel along z (−1: toward −z).
inline constexpr double kWaveDirection = -1.0;

// The velocity along the wave of a velocity whose z component is vz.
inline constexpr double along_wave(double vz) {
  return kWaveDirection * vz;
}

} // namespace perigran
