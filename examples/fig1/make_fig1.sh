#!/bin/sh
# Reproduces Fig. 1 (a), (b), (c) of the paper (w = 2.0, strain rate 0.183, density 0.296)
# from runs of examples/scenes/paper.toml, off-screen.
#   examples/fig1/make_fig1.sh [OUT]        (from the repository root; OUT defaults to fig1_out)
# Environment: PERIGRAN (default build/perigran), LONG_STEPS (default 300000: t = 16440),
# LP_NUM_THREADS (default 1).
#   (a) oblique perspective snapshot of the stationary state, zoomed on part of the tube
#   (b) six side views over one wave period lambda/c = 5.46 early in the run: the wave moves up
#   (c) side view of the stationary state at the end of the long run
set -eu
PERIGRAN=${PERIGRAN:-build/perigran}
OUT=${1:-fig1_out}
LONG_STEPS=${LONG_STEPS:-300000}
DT=0.0548
export LP_NUM_THREADS=${LP_NUM_THREADS:-1}
mkdir -p "$OUT"

# Early run, frames every 10 steps (0.548 time units), for the sequence of (b).
"$PERIGRAN" run examples/scenes/paper.toml --out "$OUT/run_early" --force \
  --set run.steps=1100 --set output.frame_every=10
# Long run, sparse frames, for the stationary state of (a) and (c).
"$PERIGRAN" run examples/scenes/paper.toml --out "$OUT/run_long" --force \
  --set run.steps="$LONG_STEPS" --set output.frame_every=$((LONG_STEPS / 20))

LAST=$(awk "BEGIN { print ($LONG_STEPS - 1) * $DT }")

"$PERIGRAN" render "$OUT/run_long" --out "$OUT/fig1a.png" --montage 1 --from "$LAST" \
  --view oblique --perspective --zoom 2.5 --target 0,0,25 --size 600x800
"$PERIGRAN" render "$OUT/run_early" --out "$OUT/fig1b.png" --montage 6 --from 54.8 --to 60.3 \
  --size 150x800
"$PERIGRAN" render "$OUT/run_long" --out "$OUT/fig1c.png" --montage 1 --from "$LAST" --size 150x800
echo "wrote $OUT/fig1a.png $OUT/fig1b.png $OUT/fig1c.png"
