"""The fit of the law that honours both exact limits (:mod:`stickslip.analysis.checks.limits`)."""

from __future__ import annotations

import math

import numpy as np

from ...model import laws
from .least_squares import failed_fit, fit_record, linear_scale, run_levenberg_marquardt, velocity_points


def _limits_law_start(T, V, w, mu, K1, n, form):
    # Linear and sqrt forms: V_model = a + K0 b is linear in K0 for fixed
    # gamma, so a 1-D grid over gamma with K0 in closed form gives a global
    # start, as for eq1. Geometric form: K0 enters non-linearly, so a 2-D grid.
    best = (math.inf, math.nan, math.nan)
    for gamma in np.geomspace(0.02, 50.0, 64):
        if form != "geometric":
            a = laws.velocity_limits_law(T, mu, 0.0, K1, gamma, n, form)
            b = laws.velocity_limits_law(T, mu, 1.0, K1, gamma, n, form) - a
            K0 = linear_scale(b, V - a, w)
            candidates = np.array([K0] if K0 > 0 else [])
        else:
            candidates = K1 * np.geomspace(1e-3, 1e3, 61)
        if not candidates.size:
            continue
        # Every candidate at once, one row each: the same operations on the same numbers as one at a time,
        # and each row's sum over T' the same sum, so the same start is chosen.
        model = laws.velocity_limits_law(T[None, :], mu, candidates[:, None], K1, gamma, n, form)
        chi2 = np.sum((w * (model - V)) ** 2, axis=1)
        # The first smallest, a NaN never chosen: as comparing them one by one with "<".
        j = int(np.argmin(np.where(np.isnan(chi2), np.inf, chi2)))
        if chi2[j] < best[0]:
            best = (float(chi2[j]), float(candidates[j]), gamma)
    return best[1], best[2]


def fit_limits_law(T, V, V_se, *, mu, K1, n, T_range=None, start=None, form="linear"):
    """Fit ``V'/mu = K(T') T'**n/(1 - T')`` with K(0) = K0, K(1) = K1; K1 and n fixed.

    The law (:func:`stickslip.model.laws.velocity_limits_law`; ``form="linear"``:
    ``K = K1 + (K0 - K1)(1 - T')**gamma``) is exact at T' -> 1 when
    K1 = tau sigma^2/2 and has the small-force power n at T' -> 0; K0 and
    gamma are fitted, in V' space weighted 1/V'_se like eq1's primary
    convention, with log-parameters so that both stay positive.

    Parameters
    ----------
    T : array_like, shape (nT,)
        Rescaled tangential forces T', 0 < T' < 1.
    V : array_like, shape (nT,)
        Pooled mean slip velocities V'.
    V_se : array_like, shape (nT,)
        Standard errors of V'.
    mu : float
        Friction coefficient of the curve.
    K1 : float
        Fixed T' -> 1 constant, V'(1 - T')/mu there (tau sigma^2/2).
    n : float
        Fixed small-T' exponent of V'.
    T_range : (float or None, float or None), optional
        Inclusive bounds on T' of the points used.
    start : (K0, gamma), optional
        Starting point; default from a grid search.
    form : {"linear", "geometric", "sqrt"}
        Interpolation of K between K0 and K1 (see the law).

    Returns
    -------
    dict
        ``convention`` ("limits-law-<form>-velocity-weighted"), ``K0``,
        ``gamma`` (NaN on failure), ``n_points``, ``n_input``, ``chi2``,
        ``dof``, ``success``, ``reason``, and the fixed ``K1``, ``n``, ``form``.
    """
    convention = f"limits-law-{form}-velocity-weighted"
    names = ("K0", "gamma")
    T = np.asarray(T, dtype=float)
    V = np.asarray(V, dtype=float)
    V_se = np.asarray(V_se, dtype=float)
    mask = velocity_points(T, V, V_se, T_range)
    n_used = int(mask.sum())
    if n_used < len(names) + 1:
        out = failed_fit(convention, names, n_used, T.size, f"only {n_used} usable points")
    else:
        Tm, Vm, wm = T[mask], V[mask], 1.0 / V_se[mask]
        if start is None or not np.all(np.isfinite(start)):
            start = _limits_law_start(Tm, Vm, wm, mu, K1, n, form)

        def fun(p):
            return (laws.velocity_limits_law(Tm, mu, math.exp(p[0]), K1, math.exp(p[1]), n, form) - Vm) * wm

        res = run_levenberg_marquardt(fun, np.log(np.asarray(start, dtype=float)))
        if isinstance(res, str):
            out = failed_fit(convention, names, n_used, T.size, res)
        else:
            p, chi2 = res
            out = fit_record(convention, {"K0": math.exp(p[0]), "gamma": math.exp(p[1])}, n_used, T.size, chi2)
    out.update(K1=float(K1), n=float(n), form=form)
    return out
