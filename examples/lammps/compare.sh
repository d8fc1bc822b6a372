#!/usr/bin/env bash
# perigran against LAMMPS from the same initial state: the paper's scene at w = 2.6 and w = 2.9,
# 20,000 steps (t ≈ 1100), both with velocity Verlet (LAMMPS's integrator). For each width,
# `perigran export-lammps` writes the placed spheres and the wall to OUT/w*/lammps/, LAMMPS runs
# them (Debian's lammps package: about 100–150 steps/s here, a few minutes per width), perigran
# runs the same scene and seed into OUT/w*/perigran/, and plot_flux.py draws J/J̃(t) of both into
# OUT/flux_lammps_vs_perigran.png, with the difference of their late-time means in OUT/summary.txt.
#   examples/lammps/compare.sh [OUT]        (default: out/lammps)
# Not part of ctest (minutes of LAMMPS). Needs lmp (Debian: lammps) and python3-matplotlib.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-out/lammps}
perigran=${PERIGRAN:-$root/build/perigran}
steps=${STEPS:-20000}
[[ -x $perigran ]] || { echo "compare.sh: $perigran not found; build first (scripts/build)" >&2; exit 2; }
need=()
command -v lmp >/dev/null 2>&1 || need+=(lammps)
/usr/bin/python3 -c "import matplotlib, numpy, h5py" 2>/dev/null || need+=(python3-matplotlib python3-numpy python3-h5py)
if ((${#need[@]})); then
  echo "compare.sh: installing ${need[*]}" >&2
  sudo=""; [[ $(id -u) -ne 0 ]] && sudo=sudo
  $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
mkdir -p "$out"
common=(--set run.steps="$steps" --set run.integrator=velocity_verlet --set output.timeseries_every=10)
for w in 2.6 2.9; do
  dir=$out/w$w
  echo "== w = $w" >&2
  "$perigran" export-lammps "$root/examples/scenes/paper.toml" --out "$dir/lammps" --force --set control.w="$w" "${common[@]}"
  start=$(date +%s)
  (cd "$dir/lammps" && lmp -in in.lammps -log lammps.log -screen none)
  echo "   LAMMPS: $(( $(date +%s) - start )) s" >&2
  start=$(date +%s)
  "$perigran" run "$root/examples/scenes/paper.toml" --out "$dir/perigran" --force --set control.w="$w" "${common[@]}" \
    --set output.frame_every=0
  echo "   perigran: $(( $(date +%s) - start )) s" >&2
done
/usr/bin/python3 "$here/plot_flux.py" "$out"
