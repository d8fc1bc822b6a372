#!/usr/bin/env bash
# What moves w_c? One sweep (sensitivity.toml) per change the paper leaves open or a code could
# plausibly have made, each analysed by `perigran analyze`; summarize.py collects w_c (τ divergence)
# ± error, the runs and the cost of each into OUT/sensitivity.md (docs/sensitivity.md is its copy).
#   examples/sensitivity/run.sh [OUT] [JOBS]     (defaults: out/sensitivity, nproc)
# Resumable: run it again and only missing runs are done. About 30 minutes on two cores, and
# 20 more for explicit Euler at dt/8 (SKIP="explicit Euler" leaves it out, marked in the table).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-out/sensitivity}
jobs=${2:-$(nproc 2>/dev/null || echo 2)}
perigran=${PERIGRAN:-$root/build/perigran}
[[ -x $perigran ]] || { echo "run.sh: $perigran not found; build first (scripts/build)" >&2; exit 2; }
mkdir -p "$out"
# name|overrides (space-separated section.key=value)[|sweep file, default sensitivity.toml]. Explicit Euler is super-elastic: at dt/4 a
# sphere left the tube at t ≈ 46 (restitution 1.018), at dt/8 the spheres stay in (1.003).
variants=(
  "paper|"
  "dt/4|run.dt=0.0137 run.steps=640000 output.timeseries_every=80"
  "eta x 0.1|contact.eta=5.48e-4"
  "eta x 10|contact.eta=5.48e-2"
  "eta x 10, widths 1.9 to 2.4|contact.eta=5.48e-2|sensitivity_low.toml"
  "wall velocity not damped|contact.wall_damping=sphere"
  "lattice constant 0.2|tube.lattice_constant=0.2"
  "lattice constant 0.4|tube.lattice_constant=0.4"
  "lattice radius a + d/2|tube.lattice_radius=2.0"
  "tube length 100|tube.length=100.0"
  "placement without relaxation|setup.relax_iterations=0"
  "wall spheres of diameter 0.5|tube.wall_diameter=0.5"
  "wall spheres of diameter 0.75|tube.wall_diameter=0.75"
  "explicit Euler, dt/8|run.integrator=explicit_euler run.dt=0.00685 run.steps=1280000 output.timeseries_every=160"
)
: >"$out/variants.txt"
for entry in "${variants[@]}"; do
  IFS='|' read -r name sets sweep_file <<<"$entry"
  sweep_file=${sweep_file:-sensitivity.toml}
  slug=$(echo "$name" | tr -c 'a-zA-Z0-9.\n' '_')
  if [[ -n ${SKIP:-} && $name == *${SKIP}* ]]; then # SKIP=pattern: leave a costly change out, said in the table
    printf '%s|%s|%s|%s|%s\n' "$name" "$sets" "$slug" "skipped" "-" >>"$out/variants.txt"
    echo "   skipped (SKIP=$SKIP)" >&2
    continue
  fi
  args=()
  for s in $sets; do args+=(--set "$s"); done
  echo "== $name ($sets)" >&2
  start=$(date +%s)
  status=0
  "$perigran" sweep "$here/$sweep_file" --out "$out/$slug" --jobs "$jobs" "${args[@]}" >"$out/$slug.log" 2>&1 || status=$?
  seconds=$(( $(date +%s) - start ))
  # The first pass's time is the cost; a later pass over finished runs only re-summarizes.
  [[ -f $out/$slug.seconds ]] || echo "$seconds" >"$out/$slug.seconds"
  seconds=$(cat "$out/$slug.seconds")
  if ((status == 0)); then "$perigran" analyze "$out/$slug" >>"$out/$slug.log" 2>&1 || status=$?; fi
  printf '%s|%s|%s|%s|%s\n' "$name" "$sets" "$slug" "$status" "$seconds" >>"$out/variants.txt"
  echo "   status $status, $seconds s" >&2
done
/usr/bin/python3 "$here/summarize.py" "$out"
