#!/usr/bin/python3
"""The finite-size study's numbers and figures (docs/finite-size.md).

  finite_size/analyze.py OUT STUDY

STUDY holds the sweeps of finite_size.sh: STUDY/L50/sweep.h5 (the coarse widths) and
STUDY/L50_fine/sweep.h5 (the widths across the step), and the same for L = 100, 200, 400.

For each tube length L: the fraction of runs jammed by the horizon (those with a jammed stop,
/points/*/t_stop finite) at every width, a fit of an error function to it by maximum likelihood
(f(w) = erfc((w - w_c)/(sqrt 2 sigma))/2: w_c where half the runs jam, the 10 %-90 % width
2.563 sigma), errors from 400 bootstrap resamples of the runs within each width (seeded). Writes
OUT/finite_size.md (the table) and OUT/fraction_jammed.png, OUT/width_vs_L.png.
"""
import math
import sys
from pathlib import Path

import h5py
import numpy as np
from scipy.special import erfc

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TEN_NINETY = 2 * 1.2815515655446004  # the 10 %-90 % range of a normal distribution, in sigma


def read(path):
    f = h5py.File(path, "r")
    rows = []
    for name in sorted(f["points"]):
        p = f["points"][name]
        rows.append((float(p.attrs["w"]), np.isfinite(p["t_stop"][:])))  # jammed: a jammed stop
    return rows


def fraction_jammed(w, w_c, sigma):
    return 0.5 * math.erfc((w - w_c) / (math.sqrt(2.0) * sigma))


def fit(rows):
    """Maximum likelihood (binomial) over a grid in (w_c, sigma), then two finer grids around the
    best point."""
    ws = np.array([w for w, _ in rows])
    k = np.array([j.sum() for _, j in rows], dtype=float)
    n = np.array([len(j) for _, j in rows], dtype=float)

    def best_of(w_cs, sigmas):
        W, S = np.meshgrid(w_cs, sigmas, indexing="ij")
        f = 0.5 * erfc((ws[None, None, :] - W[..., None]) / (np.sqrt(2.0) * S[..., None]))
        f = np.clip(f, 1e-12, 1 - 1e-12)
        ll = np.sum(k * np.log(f) + (n - k) * np.log(1 - f), axis=-1)
        i, j = np.unravel_index(np.argmax(ll), ll.shape)
        return w_cs[i], sigmas[j]

    w_c, sigma = best_of(np.linspace(ws.min(), ws.max(), 121), np.geomspace(1e-4, 0.2, 81))
    for step in (0.002, 0.0004):
        w_c, sigma = best_of(np.linspace(w_c - 5 * step, w_c + 5 * step, 21),
                             np.geomspace(max(1e-5, sigma / 3), sigma * 3, 41))
    return w_c, sigma


def bootstrap(rows, resamples=400, seed=20261224):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(resamples):
        drawn = [(w, j[rng.integers(0, len(j), len(j))]) for w, j in rows]
        out.append(fit(drawn))
    out = np.array(out)
    return out[:, 0].std(ddof=1), (TEN_NINETY * out[:, 1]).std(ddof=1)


def main():
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    study = Path(sys.argv[2])
    results = []
    for L in (50, 100, 200, 400):
        rows = []
        for part in (f"L{L}", f"L{L}_fine"):
            if (study / part / "sweep.h5").exists():
                rows += read(study / part / "sweep.h5")
        if not rows:
            continue
        rows.sort(key=lambda r: r[0])
        w_c, sigma = fit(rows)
        w_c_err, width_err = bootstrap(rows)
        results.append((float(L), rows, w_c, w_c_err, TEN_NINETY * sigma, width_err))

    fig, ax = plt.subplots(figsize=(3.35, 2.6), dpi=300)  # one 85 mm column
    for (L, rows, w_c, _, width, _), marker in zip(results, "osD^v"):
        ws = np.array([w for w, _ in rows])
        fr = np.array([j.mean() for _, j in rows])
        line = ax.plot(ws, fr, marker, ms=3, label=f"L = {L:g}")[0]
        grid = np.linspace(ws.min(), ws.max(), 300)
        ax.plot(grid, [fraction_jammed(w, w_c, width / TEN_NINETY) for w in grid], "-",
                lw=0.8, color=line.get_color())
    # The step, close up: every width below it (down to 2.18) jammed in every run, every width
    # above it (up to 2.3) in none, as the table lists.
    ax.set_xlim(2.2365, 2.2615)
    ax.set_xlabel("w (runs at 2.18 … 2.24 all jam, at 2.26 … 2.3 none)")
    ax.set_ylabel("fraction jammed by t = 8768")
    ax.set_ylim(-0.05, 1.05)
    ax.legend(fontsize=7, frameon=False, loc="upper right")
    ax.tick_params(labelsize=7)
    ax.xaxis.label.set_size(8)
    ax.yaxis.label.set_size(8)
    fig.tight_layout()
    fig.savefig(out / "fraction_jammed.png")

    # A fitted width below half the spacing of the widths run at the step (the fit narrows to a
    # step) is not measured: it is an upper bound, that spacing.
    spacing = min(np.diff(sorted({w for w, _ in results[0][1]})))
    resolved = [r[4] >= spacing / 2 for r in results]

    fig, axes = plt.subplots(1, 2, figsize=(3.35, 2.0), dpi=300)
    Ls = np.array([r[0] for r in results])
    axes[0].errorbar(Ls, [r[2] for r in results], yerr=[r[3] for r in results], fmt="o", ms=3,
                     capsize=2)
    axes[0].set_xscale("log")
    axes[0].set_xlabel("L")
    axes[0].set_ylabel("w_c (half jammed)")
    for r, ok in zip(results, resolved):
        if ok:
            axes[1].errorbar([r[0]], [r[4]], yerr=[r[5]], fmt="o", ms=3, capsize=2, color="C0")
        else:  # an upper bound: the spacing, with an arrow down
            axes[1].annotate("", xy=(r[0], spacing * 0.35), xytext=(r[0], spacing),
                             arrowprops=dict(arrowstyle="->", color="C0", lw=1))
            axes[1].plot([r[0]], [spacing], "_", ms=6, color="C0")
    axes[1].set_xscale("log")
    axes[1].set_xlabel("L")
    axes[1].set_ylabel("10-90 % width")
    axes[0].set_xticks(Ls, [f"{L:g}" for L in Ls])
    axes[1].set_xticks(Ls, [f"{L:g}" for L in Ls])
    axes[0].minorticks_off()
    axes[1].minorticks_off()
    axes[1].set_ylim(0, 3 * spacing)
    for a in axes:
        a.tick_params(labelsize=7)
        a.xaxis.label.set_size(8)
        a.yaxis.label.set_size(8)
    fig.tight_layout()
    fig.savefig(out / "width_vs_L.png")

    # The width against L as a power law, width ~ L^-theta (weighted least squares in logs).
    theta = theta_err = float("nan")
    fitted = [r for r, ok in zip(results, resolved) if ok]
    if len(fitted) >= 2:
        y = np.log([r[4] for r in fitted])
        sy = np.array([r[5] / r[4] for r in fitted])
        A = np.vstack([np.ones(len(fitted)), np.log([r[0] for r in fitted])]).T
        W = np.diag(1 / np.maximum(sy, 1e-6) ** 2)
        cov = np.linalg.inv(A.T @ W @ A)
        coef = cov @ A.T @ W @ y
        theta, theta_err = -coef[1], math.sqrt(cov[1, 1])

    lines = ["| L | N | runs a width | w_c (half jammed) | 10-90 % width |", "|---|---|---|---|---|"]
    for (L, rows, w_c, w_c_err, width, width_err), ok in zip(results, resolved):
        N = round(6 * 1.5**2 * L * 0.2962962962962963)
        shown = (f"{width:.4f} ± {width_err:.4f}" if ok else
                 f"< {spacing:.3f} (the fit narrows to a step: below the widths' spacing)")
        lines.append(f"| {L:g} | {N} | {len(rows[0][1])} | {w_c:.4f} ± {w_c_err:.4f} | {shown} |")
    lines.append("")
    lines.append(f"width ~ L^-theta over the resolved widths: theta = {theta:.2f} ± {theta_err:.2f} "
                 "(weighted fit in logs)")
    for L, rows, *_ in results:
        lines.append(f"L = {L:g}: " + ", ".join(f"{w:g}: {int(j.sum())}/{len(j)}" for w, j in rows))
    (out / "finite_size.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
