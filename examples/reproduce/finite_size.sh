#!/usr/bin/env bash
# The finite-size study of docs/finite-size.md: the as-simulated reading at strain rate 0.183 and
# rho = 0.296 in tubes of L = 50, 100, 200 and 400, the fraction of runs jammed by t = 8768 at ten
# widths, then w_c(L) and the transition's 10 %-90 % width (finite_size/analyze.py).
#   examples/reproduce/finite_size.sh OUT [JOBS]     (about 20 minutes on two cores)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
perigran=${PERIGRAN:-$here/../../build/perigran}
out=${1:?usage: finite_size.sh OUT [JOBS]}
jobs=${2:-2}
mkdir -p "$out"
for L in 50 100 200 400; do
  for part in L$L L${L}_fine; do
    /usr/bin/time -f "$part: %e s wall, %U s user" \
      "$perigran" sweep "$here/finite_size/$part.toml" --out "$out/$part" --jobs "$jobs"
  done
done
/usr/bin/python3 "$here/finite_size/analyze.py" "$out/figures" "$out"
