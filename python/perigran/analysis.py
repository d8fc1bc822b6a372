"""The diagnostics `perigran analyze` computes, on arrays: the same C++ code, so a notebook and
the command give the same numbers (docs/analysis.md defines each)."""
import numpy as np

from . import _core


def transition_time(t, J_over_Jtilde, period, jammed_level=0.8):
    """τ by the paper's two-line fit (flux_statistics.h): a dict with status ("found",
    "startup", "none", "unsettled"), tau, tau_bound, the gentle and steep lines, and the reason
    when not found. t and J_over_Jtilde: one run's series on a uniform grid; period: T = λ/c."""
    return _core.transition_time(np.asarray(t, float).tolist(),
                                 np.asarray(J_over_Jtilde, float).tolist(), float(period),
                                 float(jammed_level))


def stationary_flux(t, J_over_Jtilde, stationary_fraction=0.25):
    """J_st/J̃: the mean of J/J̃ over the last `stationary_fraction` of the run."""
    return _core.stationary_mean(np.asarray(t, float).tolist(),
                                 np.asarray(J_over_Jtilde, float).tolist(),
                                 float(stationary_fraction))


def chi_J(t, runs, peak_window):
    """⟨J⟩/J̃ and χ_J(t) = (⟨J²⟩ − ⟨J⟩²)/J̃² over runs (an array runs × len(t)), and the peak of χ_J
    after a moving average over `peak_window` samples (one wave period)."""
    result = _core.chi_J(np.asarray(t, float).tolist(), np.asarray(runs, float).tolist(),
                         int(peak_window))
    return result


def critical_width(w, taus, bootstrap=200, seed=1):
    """w_c from the divergence of ⟨τ⟩ ≈ A (w_c − w)^−α (free α, and α = 1), with bootstrap errors:
    w[i] a width, taus[i] the τ of every run at that width (critical_width.h)."""
    return _core.critical_width([float(x) for x in w], [[float(x) for x in row] for row in taus],
                                int(bootstrap), int(seed))
