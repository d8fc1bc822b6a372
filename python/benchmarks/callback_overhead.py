"""What a Python callback costs the step loop: perigran.run on the paper's scene without a
callback and with one every 100 steps that reads the state's views (J from the velocities, as a
notebook would), alternated, the median of each printed with the overhead.

    PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/callback_overhead.py [STEPS] [REPEATS]
"""
import os
import shutil
import statistics
import sys
import tempfile
import time

import perigran

here = os.path.dirname(os.path.abspath(__file__))
paper = os.path.join(here, "..", "..", "examples", "scenes", "paper.toml")
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 40000
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
# Outputs as the paper's scene writes them; no frames, so the loop itself dominates.
scene = perigran.Scene.load(paper, set={"output.frame_every": 0})
L = scene["tube.length"]


def read_state(step, state):
    return -state.velocities[:, 2].sum() / L > -1e300  # touches every sphere's v_z


def timed(callback):
    folder = tempfile.mkdtemp(prefix="perigran-callback-")
    try:
        start = time.perf_counter()
        perigran.run(scene, os.path.join(folder, "r"), steps=steps, every=100, callback=callback)
        return steps / (time.perf_counter() - start)
    finally:
        shutil.rmtree(folder)


without, with_callback = [], []
for _ in range(repeats):
    without.append(timed(None))
    with_callback.append(timed(read_state))
a, b = statistics.median(without), statistics.median(with_callback)
print(f"paper.toml, {steps} steps, median of {repeats} alternated runs (outputs as the scene sets)")
print(f"  no callback          : {a:10.0f} steps/s")
print(f"  callback every 100   : {b:10.0f} steps/s")
print(f"  overhead             : {100 * (a - b) / a:+.2f} %")
