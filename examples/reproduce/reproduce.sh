#!/usr/bin/env bash
# A reduced version of the paper's study: three sweeps (hysteresis.toml, strain_rate.toml,
# density.toml), each analysed into OUT/<name>/report.md and OUT/<name>/plots/. Resumable: run it
# again after an interruption and only the missing runs are done.
#   examples/reproduce/reproduce.sh [OUT] [JOBS]     (defaults: out/reproduce, nproc)
# About 20–30 minutes on two cores (≈ 50 million steps at ≈ 25,000 steps/s per core).
# QUICK=1 shortens every run to 20000 steps (a smoke test of a few minutes; τ above t ≈ 800 and
# slow transitions are then missed, so w_c comes out lower).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-out/reproduce}
jobs=${2:-$(nproc 2>/dev/null || echo 2)}
perigran=${PERIGRAN:-$root/build/perigran}
extra=()
if [[ ${QUICK:-0} == 1 ]]; then
  extra=(--set run.steps=20000)
  out=$out-quick
fi
[[ -x $perigran ]] || { echo "reproduce.sh: $perigran not found; build first (scripts/build)" >&2; exit 2; }
mkdir -p "$out"
for study in hysteresis strain_rate density; do
  echo "== $study" >&2
  start=$(date +%s)
  "$perigran" sweep "$here/$study.toml" --out "$out/$study" --jobs "$jobs" "${extra[@]}" 2>"$out/$study.log" ||
    { tail -5 "$out/$study.log" >&2; exit 1; }
  "$perigran" analyze "$out/$study"
  echo "   ($(( $(date +%s) - start )) s; report: $out/$study/report.md)" >&2
done
