#!/usr/bin/env python3
"""J/J~(t) of perigran and LAMMPS from the same initial state (examples/lammps/compare.sh).

Reads OUT/w*/lammps/flux.txt (t, J/J~) and OUT/w*/perigran/run.h5 (/timeseries), smooths both over
one wave period T = 1/strain rate, plots them into OUT/flux_lammps_vs_perigran.png and writes
OUT/summary.txt: per width, the mean of J/J~ over the last quarter for each code and their
difference, with the standard error of each mean from blocks of 10 periods.
"""
import glob
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def smooth(t, y, n):
    """Moving average over n samples, only where the window is full (no edge artefacts)."""
    n = max(1, int(n) | 1)
    half = n // 2
    return t[half:len(t) - half], np.convolve(y, np.ones(n) / n, mode="valid")


def late_mean(t, y, period):
    late = t >= 0.75 * t[-1]
    tl, yl = t[late], y[late]
    blocks = max(2, int((tl[-1] - tl[0]) // (10 * period)))
    means = [b.mean() for b in np.array_split(yl, blocks)]
    return yl.mean(), np.std(means, ddof=1) / np.sqrt(len(means))


def main(out):
    fig, ax = plt.subplots(figsize=(9, 5.5))
    lines = []
    for k, d in enumerate(sorted(glob.glob(os.path.join(out, "w*")))):
        w = os.path.basename(d)[1:]
        lam = np.loadtxt(os.path.join(d, "lammps", "flux.txt"), comments="#")
        with h5py.File(os.path.join(d, "perigran", "run.h5"), "r") as f:
            t = f["timeseries/t"][:]
            y = f["timeseries/J_over_Jtilde"][:]
            period = float(f["scene"].attrs["period"])
        dt = t[1] - t[0]
        colour = f"C{k}"
        ax.plot(*smooth(t, y, period / dt), color=colour, label=f"perigran, w = {w}")
        ax.plot(*smooth(lam[:, 0], lam[:, 1], period / (lam[1, 0] - lam[0, 0])), color=colour, ls="--",
                label=f"LAMMPS, w = {w}")
        mp, sp = late_mean(t, y, period)
        ml, sl = late_mean(lam[:, 0], lam[:, 1], period)
        lines.append(f"w = {w}: late J/J~ perigran {mp:.4f} +- {sp:.4f}, LAMMPS {ml:.4f} +- {sl:.4f}, "
                     f"difference {mp - ml:+.4f} +- {np.hypot(sp, sl):.4f} (t > {0.75 * t[-1]:.0f})")
    ax.set_xlabel("t  [(m/k)^1/2]")
    ax.set_ylabel("J / J~  (smoothed over one period)")
    ax.set_title("perigran and LAMMPS from the same initial state (paper's scene, velocity Verlet)")
    ax.legend()
    ax.grid(alpha=0.3)
    png = os.path.join(out, "flux_lammps_vs_perigran.png")
    fig.savefig(png, dpi=110, bbox_inches="tight")
    with open(os.path.join(out, "summary.txt"), "w") as s:
        s.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(png)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/lammps")
