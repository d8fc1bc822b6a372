// The LAMMPS export of a scene (perigran export-lammps): DIR/data.lammps and DIR/in.lammps, the
// same model from the same initial state, for an independent run with LAMMPS
// (`cd DIR && lmp -in in.lammps`, which writes DIR/flux.txt: t and J/J̃ along the wave direction,
// every output.timeseries_every steps).
//   - data.lammps: the mobile spheres as perigran placed them (type 1; positions and velocities
//     after placement and relaxation), and the wall spheres at t = 0 (type 2).
//   - in.lammps: pair_style granular, normal model hooke with k and η and `damping velocity`, so
//     that the dashpot force is −η v_n whatever the masses (LAMMPS's default damping,
//     mass_velocity, multiplies η by the effective mass m_i m_j/(m_i + m_j): 1/2 for two unit
//     spheres, which would halve perigran's η; gran/hooke's γ_n is likewise per unit effective
//     mass). No tangential force (frictionless: linear_nohistory with μ = 0). Wall spheres move
//     radially by `fix move variable` with r(t; z) = (a + d/2) + b sin(2π (c t + z)/λ) and its
//     time derivative as their velocity (the wall's velocity enters the damping, as in perigran);
//     their θ and z never change. Periodic along z, fixed walls in x and y, the same dt, velocity
//     Verlet (fix nve/sphere), wall–wall pairs excluded.
// Only the paper's model is exported: the smooth wall, friction, gravity and polydisperse sizes
// are refused (exit 2).
#pragma once
#include <filesystem>
#include <string>

#include "sim/scene/scene.h"

namespace perigran {

// What of the scene the export cannot carry ("" when it is the paper's model), as
// " effects.wall = \"smooth\" effects.friction = true …".
std::string lammps_unsupported(const Scene& scene);

// What LAMMPS will do its own way (its integrator, run.stop_when), for a note on stderr.
std::string lammps_differences(const Scene& scene);

// Places and relaxes the spheres as a run would, then writes dir/data.lammps and dir/in.lammps.
// Throws std::runtime_error naming the file on a failure.
void write_lammps_export(const Scene& scene, const std::filesystem::path& dir);

} // namespace perigran
