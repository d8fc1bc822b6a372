#!/usr/bin/env bash
# The paper's study at a size that resolves its transition, for two readings of the paper:
#   printed        examples/scenes/paper.toml, the model as printed (these *.toml, 16 runs/point)
#   as_simulated   examples/scenes/paper_as_simulated.toml, the dashpot ten times stronger
#                  (as_simulated/*.toml, 8 runs/point; docs/paper-notes.md §12)
# Each study is analysed into OUT/<reading>/<study>/report.md and plots/:
#   strain_rate   w_c(ε̇) by the τ divergence (Figs. 3, 4 (b), 7)
#   density       w_c against ρ̄ (Fig. 5 (c))
#   hysteresis    J_st/J̃ from rest and from comoving starts (Fig. 4 (c))
#   flux          J_st/J̃ against w at four densities, beside the Stokes curve (Figs. 4 (a), 5 (a))
# Runs stop once jammed where the study allows it. Resumable: run it again after an interruption
# and only missing runs are done.
#   examples/reproduce/reproduce.sh [OUT] [JOBS] [printed|as_simulated|both]
#   (defaults: out/reproduce, nproc, both)
# Measured on the 2-core machine: 488 s for the printed reading, 411 s for as_simulated (2026-12-24,
# AMD EPYC with AVX-512; about 40 and 30 minutes on 2026-12-16, with the build of 487ccf7)
# (README, docs/analysis.md, docs/paper-notes.md).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-out/reproduce}
jobs=${2:-$(nproc 2>/dev/null || echo 2)}
which=${3:-both}
perigran=${PERIGRAN:-$root/build/perigran}
[[ -x $perigran ]] || { echo "reproduce.sh: $perigran not found; build first (scripts/build)" >&2; exit 2; }
case $which in
  printed) readings=(printed) ;;
  as_simulated) readings=(as_simulated) ;;
  both) readings=(printed as_simulated) ;;
  *) echo "reproduce.sh: reading '$which': expected printed, as_simulated or both" >&2; exit 2 ;;
esac
for reading in "${readings[@]}"; do
  defs=$here
  [[ $reading == as_simulated ]] && defs=$here/as_simulated
  mkdir -p "$out/$reading"
  for study in strain_rate density hysteresis flux; do
    echo "== $reading/$study" >&2
    start=$(date +%s)
    "$perigran" sweep "$defs/$study.toml" --out "$out/$reading/$study" --jobs "$jobs" \
      2>"$out/$reading/$study.log" || { tail -5 "$out/$reading/$study.log" >&2; exit 1; }
    # The collapses on the paper's strain rates (Fig. 3; 0.274 is ours). The printed reading has
    # no 0.365: its wall does not hold the spheres there (docs/reproduce/as_simulated/wall_holds.txt).
    collapse=()
    if [[ $study == strain_rate ]]; then
      collapse=(--collapse-rates 0.365,0.183,0.0913,0.0456)
      [[ $reading == printed ]] && collapse=(--collapse-rates 0.183,0.0913,0.0456)
    fi
    "$perigran" analyze "$out/$reading/$study" "${collapse[@]}"
    echo "   ($(( $(date +%s) - start )) s; report: $out/$reading/$study/report.md)" >&2
  done
done
