#!/usr/bin/env bash
# w_c along a parameter by `perigran phase-line` (one find-wc search a value, precision 0.01,
# 8 runs a width), for both readings of the paper:
#   as_printed     examples/scenes/paper.toml
#   as_simulated   examples/scenes/paper_as_simulated.toml (the dashpot ten times stronger)
# and two lines:
#   strain_rate    the paper's four strain rates 0.365, 0.183, 0.0913, 0.0456 (Fig. 4 (b))
#   density        ρ̄ = 0.148, 0.296, 0.444, 0.592, 0.740 at ε̇ = 0.183 (Fig. 5 (c))
# Runs into OUT/<reading>/<line>/ (resumable: the same command goes on where it stopped); with
# DOCS=1 copies each report.md and plots/ to docs/reproduce/phase_line/<reading>/<line>/.
#   examples/reproduce/phase_line.sh [OUT] [JOBS] [strain_rate|density|both]
#   (defaults: out/phase_line, 2, strain_rate)
# Measured: README's Speed section.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-out/phase_line}
jobs=${2:-2}
which=${3:-strain_rate}
perigran=${PERIGRAN:-$root/build/perigran}
[[ -x $perigran ]] || { echo "phase_line.sh: $perigran not found; build first" >&2; exit 2; }
case $which in
  strain_rate|density) lines=("$which") ;;
  both) lines=(strain_rate density) ;;
  *) echo "phase_line.sh: line '$which': expected strain_rate, density or both" >&2; exit 2 ;;
esac
status=0
for line in "${lines[@]}"; do
  case $line in
    strain_rate) vary=control.strain_rate=0.365,0.183,0.0913,0.0456 ;;
    density) vary=control.density=0.148,0.296,0.444,0.592,0.74 ;;
  esac
  for reading in as_printed as_simulated; do
    scene=$root/examples/scenes/paper.toml
    [[ $reading == as_simulated ]] && scene=$root/examples/scenes/paper_as_simulated.toml
    # Exit 1: some value has no w_c to the precision (its report says why); go on.
    "$perigran" phase-line "$scene" --vary "$vary" --precision 0.01 --jobs "$jobs" \
      --out "$out/$reading/$line"
    rc=$?
    (( rc > 1 )) && status=$rc
    if [[ ${DOCS:-0} == 1 && -f $out/$reading/$line/report.md ]]; then
      dest=$root/docs/reproduce/phase_line/$reading/$line
      mkdir -p "$dest/plots"
      # Paths relative to the repository and to OUT, as the committed reports have them.
    sed -e "s|$root/||g" -e "s|$out/|OUT/|g" "$out/$reading/$line/report.md" > "$dest/report.md"
      cp "$out/$reading/$line"/plots/*.png "$dest/plots/"
    fi
  done
done
exit $status
