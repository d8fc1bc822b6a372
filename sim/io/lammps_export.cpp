#include "sim/io/lammps_export.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "sim/run/simulation.h"
#include "sim/wall/wall_lattice.h"

namespace perigran {

std::string lammps_unsupported(const Scene& scene) {
  std::string unsupported;
  if (scene.effects.wall != WallModel::Lattice)
    unsupported += std::string(" effects.wall = \"") + to_string(scene.effects.wall) + "\"";
  if (scene.contact.law != ContactLawKind::Linear)
    unsupported += std::string(" contact.law = \"") + to_string(scene.contact.law) + "\"";
  if (scene.effects.friction) unsupported += " effects.friction = true";
  if (scene.effects.has_gravity()) unsupported += " effects.gravity != 0";
  if (scene.particles.distribution != SizeDistribution::Monodisperse)
    unsupported += " particles.distribution";
  if (scene.particles.diameter != 1.0 || scene.particles.mass != 1.0)
    unsupported += " particles.diameter/mass other than 1";
  if (scene.contact.wall_damping != WallDamping::Relative)
    unsupported += " contact.wall_damping = \"sphere\"";
  if (!(scene.control.strain_rate > 0)) unsupported += " control.strain_rate = 0 (J~ = 0)";
  return unsupported;
}

std::string lammps_differences(const Scene& scene) {
  return std::string("LAMMPS integrates with velocity Verlet (fix nve/sphere) whatever "
                     "run.integrator says (here ") +
         to_string(scene.run.integrator) + ")" +
         (scene.run.stop_when != StopWhen::Never
              ? "; run.stop_when is not exported (the LAMMPS run goes to run.steps)"
              : "");
}

void write_lammps_export(const Scene& scene, const std::filesystem::path& dir) {
  const Simulation sim(scene); // places and relaxes the spheres as a run would
  const ParticleState& s = sim.state();
  WallLattice wall(scene);
  wall.update(0.0);
  const double L = scene.tube.length;
  const double reach = wall.mean_radius() + wall.amplitude() + 2.0;
  const std::int64_t N = s.size(), Nw = wall.size();
  // Unit spheres of mass 1: LAMMPS takes a density, ρ = m / (π d³/6).
  const double density = 6.0 / M_PI;
  {
    std::ofstream data(dir / "data.lammps");
    if (!data) throw std::runtime_error((dir / "data.lammps").string() + ": cannot be written");
    data << std::setprecision(17);
    data << "perigran " << scene.source << ": " << N << " mobile spheres (type 1), " << Nw
         << " wall spheres at t = 0 (type 2)\n\n"
         << N + Nw << " atoms\n2 atom types\n\n"
         << -reach << " " << reach << " xlo xhi\n"
         << -reach << " " << reach << " ylo yhi\n"
         << 0.0 << " " << L << " zlo zhi\n\nAtoms # sphere\n\n";
    for (std::int64_t i = 0; i < N; ++i) {
      double z = std::fmod(s.position(2, i), L);
      if (z < 0) z += L;
      data << i + 1 << " 1 1 " << density << " " << s.position(0, i) << " " << s.position(1, i)
           << " " << z << "\n";
    }
    for (std::int64_t k = 0; k < Nw; ++k) {
      const Eigen::Vector3d p = wall.position(k);
      data << N + k + 1 << " 2 " << wall.wall_diameter() << " " << density << " " << p.x() << " "
           << p.y() << " " << p.z() << "\n";
    }
    data << "\nVelocities\n\n";
    for (std::int64_t i = 0; i < N; ++i)
      data << i + 1 << " " << s.velocity(0, i) << " " << s.velocity(1, i) << " " << s.velocity(2, i)
           << " 0 0 0\n";
    for (std::int64_t k = 0; k < Nw; ++k) {
      const Eigen::Vector3d v = wall.velocity(k);
      data << N + k + 1 << " " << v.x() << " " << v.y() << " " << v.z() << " 0 0 0\n";
    }
  }
  const double c = scene.derived.c, b = scene.derived.b, lambda = scene.tube.wavelength;
  const std::int64_t every = scene.output.timeseries_every > 0 ? scene.output.timeseries_every : 10;
  std::ofstream in(dir / "in.lammps");
  if (!in) throw std::runtime_error((dir / "in.lammps").string() + ": cannot be written");
  in << std::setprecision(17);
  in << "# LAMMPS input written by perigran export-lammps from " << scene.source << "\n"
     << "# w = " << scene.control.w << ", strain rate = " << scene.control.strain_rate
     << ", N = " << N << ", N_wall = " << Nw << ", dt = " << scene.run.dt << ", " << scene.run.steps
     << " steps\n"
     << "# Run: lmp -in in.lammps   (writes flux.txt: t and J/J~ along -z, the wave direction)\n"
     << "units lj\natom_style sphere\ndimension 3\nboundary f f p\nnewton off\ncomm_modify vel "
        "yes\n"
     << "read_data data.lammps\n"
     << "group mobile type 1\ngroup wall type 2\n"
     << "variable k equal " << scene.contact.k << "\n"
     << "variable eta equal " << scene.contact.eta << "\n"
     << "# F = k xi n - eta v_n n: 'damping velocity' keeps eta a force per velocity (not per "
        "unit mass)\n"
     << "pair_style granular\n"
     << "pair_coeff * * hooke ${k} ${eta} tangential linear_nohistory 0.0 0.0 damping velocity\n"
     << "neighbor 0.4 bin\nneigh_modify delay 0 every 1 check yes exclude type 2 2\n"
     << "timestep " << scene.run.dt << "\n"
     << "# The wall: r(t; z) = R0 + b sin(2 pi (c t + z) / lambda), theta and z fixed.\n"
     << "variable R0 equal " << wall.mean_radius() << "\n"
     << "variable b equal " << b << "\n"
     << "variable c equal " << c << "\n"
     << "variable lambda equal " << lambda << "\n"
     << "variable t equal step*dt\n"
     << "fix origin wall store/state 0 x y z\n"
     << "variable theta atom atan2(f_origin[2],f_origin[1])\n"
     << "variable phase atom 2.0*PI*(v_c*v_t+f_origin[3])/v_lambda\n"
     << "variable r atom v_R0+v_b*sin(v_phase)\n"
     << "variable rdot atom v_b*2.0*PI*v_c/v_lambda*cos(v_phase)\n"
     << "variable dx atom v_r*cos(v_theta)-f_origin[1]\n"
     << "variable dy atom v_r*sin(v_theta)-f_origin[2]\n"
     << "variable vx atom v_rdot*cos(v_theta)\n"
     << "variable vy atom v_rdot*sin(v_theta)\n"
     << "# z explicitly 0: a NULL displacement and velocity would let fix move integrate z by "
        "the forces\n"
     << "variable zero atom 0.0\n"
     << "fix wallmove wall move variable v_dx v_dy v_zero v_vx v_vy v_zero\n"
     << "fix integrate mobile nve/sphere\n"
     << "# J/J~ = (sum of m (-v_z) / L) / (N c / L) = -sum(v_z) / (N c) for unit masses\n"
     << "compute vz mobile reduce sum vz\n"
     << "variable J equal -c_vz/(" << N << "*v_c)\n"
     << "fix flux all print " << every
     << " \"${t} ${J}\" file flux.txt screen no title \"# t J/J~\"\n"
     << "thermo " << std::max<std::int64_t>(every, 1000) << "\nthermo_style custom step v_t v_J\n"
     << "run " << scene.run.steps << "\n";
}

} // namespace perigran
