#!/usr/bin/env bash
# The paper's study at a size that resolves its transition: three sweeps, each analysed into
# OUT/<name>/report.md and OUT/<name>/plots/:
#   strain_rate.toml  w_c(ε̇) by the τ divergence at ε̇ = 0.0456, 0.0913, 0.183, 0.274 (Figs. 3, 4 (b), 7)
#   density.toml      w_c at ρ̄ = 0.148, 0.296, 0.444, 0.592 (Fig. 5)
#   hysteresis.toml   J_st/J̃ from rest and from comoving starts (Fig. 4 (c))
# 16 runs per point, widths every 0.05 (0.025 at ε̇ = 0.274) across each transition, runs that
# stop once jammed. Resumable: run it again after an interruption and only missing runs are done.
#   examples/reproduce/reproduce.sh [OUT] [JOBS]     (defaults: out/reproduce, nproc)
# Measured on the 2-core machine: about 40 minutes in all (README, docs/analysis.md).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-out/reproduce}
jobs=${2:-$(nproc 2>/dev/null || echo 2)}
perigran=${PERIGRAN:-$root/build/perigran}
[[ -x $perigran ]] || { echo "reproduce.sh: $perigran not found; build first (scripts/build)" >&2; exit 2; }
mkdir -p "$out"
for study in strain_rate density hysteresis; do
  echo "== $study" >&2
  start=$(date +%s)
  "$perigran" sweep "$here/$study.toml" --out "$out/$study" --jobs "$jobs" 2>"$out/$study.log" ||
    { tail -5 "$out/$study.log" >&2; exit 1; }
  "$perigran" analyze "$out/$study"
  echo "   ($(( $(date +%s) - start )) s; report: $out/$study/report.md)" >&2
done
