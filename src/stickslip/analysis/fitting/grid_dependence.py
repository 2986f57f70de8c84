"""How much each fitted constant depends on the T' grid: the same curve refitted on sub-grids of its T'.

A law that holds gives the same constants on any grid, up to noise; a law
that misses the data (the Navier law does, by chi^2/dof ~ 1e5) gives
constants that depend on which T' were simulated. The sub-grids are every
s-th T' of the curve from each offset, s = 2, 3, 4 (:func:`sub_grids`); each
is fitted on the replica-pooled data (point estimates, no bootstrap), and the
range of the estimates is the grid dependence (:func:`grid_dependence`).

Everything is dimensionless (the paper's reduced units).
"""

from __future__ import annotations

import math

import numpy as np

from .bootstrap import fit_all

#: Strides of the sub-grids: every 2nd, 3rd and 4th T'.
STRIDES = (2, 3, 4)

#: Fewest T' of a sub-grid: one more than the most parameters a law fits, and then some.
MIN_SUB_GRID = 4


def sub_grids(n_T: int, strides=STRIDES, min_points: int = MIN_SUB_GRID) -> list[np.ndarray]:
    """Index arrays of every sub-grid: every s-th point of ``n_T`` from each offset, at least ``min_points`` long."""
    out = []
    for stride in strides:
        for offset in range(stride):
            index = np.arange(offset, n_T, stride)
            if index.size >= min_points:
                out.append(index)
    return out


def grid_dependence(T, velocity_mean, velocity_square_mean, *, T_yield_fixed, T_range=None) -> dict:
    """Every convention's constants refitted on every sub-grid of a curve's T', and their range.

    Parameters
    ----------
    T : array_like, shape (nT,)
        The curve's T'.
    velocity_mean, velocity_square_mean : array_like, shape (nT, R)
        Per-replica <V'>_r and <V'^2>_r.
    T_yield_fixed : float or None
        As :func:`stickslip.analysis.fitting.bootstrap.fit_all`.
    T_range : (float or None, float or None), optional
        Inclusive T' bounds of every fit.

    Returns
    -------
    dict
        ``grids``: the T' of each sub-grid (lists); ``range``: constant ->
        convention -> {``min``, ``max``} of the estimates over the sub-grids
        whose fit succeeded, and ``n`` (how many; NaN bounds when none).
    """
    T = np.asarray(T, dtype=float)
    vm = np.asarray(velocity_mean, dtype=float)
    vsq = np.asarray(velocity_square_mean, dtype=float)
    grids = sub_grids(T.size)
    values: dict = {}
    for index in grids:
        result = fit_all(T[index], vm[index], vsq[index], T_yield_fixed=T_yield_fixed, T_range=T_range, n_boot=0)
        for name, entry in result["constants"].items():
            for convention, sub in entry["conventions"].items():
                values.setdefault(name, {}).setdefault(convention, []).append(sub["estimate"])
    span = {}
    for name, by_convention in values.items():
        span[name] = {}
        for convention, estimates in by_convention.items():
            ok = np.asarray(estimates, dtype=float)
            ok = ok[np.isfinite(ok)]
            span[name][convention] = {
                "min": float(ok.min()) if ok.size else math.nan,
                "max": float(ok.max()) if ok.size else math.nan,
                "n": int(ok.size),
            }
    return {"grids": [T[index].tolist() for index in grids], "range": span}
