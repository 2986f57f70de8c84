"""The fits of the modified Navier slip law V' = k (T' - T'_Y)/(1 - T'): T'_Y fixed or fitted, its profile chi^2 and its local minima."""

from __future__ import annotations

import math

import numpy as np

from ...model import laws
from .least_squares import (
    CONVENTION_CONSTANTS,
    failed_fit,
    fit_record,
    linear_scale,
    run_levenberg_marquardt,
    velocity_points,
)


def fit_navier(T, V, V_se, T_yield=None, *, T_range=None, start=None):
    """Fit the modified Navier slip law V' = k (T' - T'_Y)/(1 - T') (mu_2 = mu).

    Parameters
    ----------
    T : array_like, shape (nT,)
        Rescaled tangential forces T', 0 < T' < 1.
    V : array_like, shape (nT,)
        Pooled mean slip velocities V'.
    V_se : array_like, shape (nT,)
        Standard errors of V' (weights 1/V'_se).
    T_yield : float, optional
        None -> convention ``"navier-free-yield"``: k and T'_Y fitted together
        on all usable points (points below T'_Y then count with model 0).
        A float -> ``"navier-fixed-yield"``: T'_Y fixed (the pipeline passes
        mu_s/mu), k fitted in closed form (the model is linear in k) on the
        usable points with T' > T'_Y; fewer than 2 such points gives NaN.
    T_range : (float or None, float or None), optional
        Inclusive bounds on T' of the points used.
    start : (k, T_yield) or (k,), optional
        Starting point of the free-yield fit; default from a grid over T'_Y.

    Returns
    -------
    dict
        ``convention``, ``slip_length`` (k = lambda/d), ``T_yield`` (fitted or
        the fixed value), ``T_yield_fixed`` (bool), ``n_points`` (finite,
        0 < T' < 1, V' > 0, finite V'_se > 0, in range, and above T'_Y for
        the fixed-yield convention), ``n_input``, ``chi2``, ``dof``,
        ``success``, ``reason``. The model is ``laws.velocity_navier_modified``.
    """
    T = np.asarray(T, dtype=float)
    V = np.asarray(V, dtype=float)
    V_se = np.asarray(V_se, dtype=float)
    mask = velocity_points(T, V, V_se, T_range)
    if T_yield is not None:
        return _fit_navier_fixed_yield(T, V, V_se, mask, float(T_yield))
    return _fit_navier_free_yield(T, V, V_se, mask, start)


def _navier_failed(convention, n, n_input, reason, T_yield):
    out = failed_fit(convention, CONVENTION_CONSTANTS[convention], n, n_input, reason)
    out["T_yield"] = math.nan if T_yield is None else float(T_yield)
    out["T_yield_fixed"] = T_yield is not None
    return out


def _fit_navier_fixed_yield(T, V, V_se, mask, T_yield):
    """K in closed form (the model is linear in k) on the usable points above the fixed T'_Y."""
    convention = "navier-fixed-yield"
    if not math.isfinite(T_yield):
        return _navier_failed(convention, 0, T.size, "fixed T_yield is not finite", T_yield)
    mask = mask & (T > T_yield)
    n = int(mask.sum())
    if n < 2:
        return _navier_failed(convention, n, T.size, f"only {n} usable points above T_yield={T_yield:.4g}", T_yield)
    Tm, Vm, wm = T[mask], V[mask], 1.0 / V_se[mask]
    k = linear_scale(laws.velocity_navier_modified(Tm, 1.0, T_yield), Vm, wm)
    if not k > 0:
        return _navier_failed(convention, n, T.size, "non-positive slip length", T_yield)
    chi2 = float(np.sum((wm * (laws.velocity_navier_modified(Tm, k, T_yield) - Vm)) ** 2))
    out = fit_record(convention, {"slip_length": k}, n, T.size, chi2)
    out["T_yield"] = T_yield
    out["T_yield_fixed"] = True
    return out


#: T'_Y values of the global scan of the free-yield Navier fit, from -1 to
#: below the largest usable T' (the model is 0 at every point above it).
NAVIER_YIELD_SCAN = 221


def navier_yield_grid(T_max: float) -> np.ndarray:
    """The T'_Y scanned for the global start of the free-yield Navier fit, shape (NAVIER_YIELD_SCAN - 1,)."""
    return np.linspace(-1.0, float(T_max), NAVIER_YIELD_SCAN)[:-1]


def navier_profile(T, V, w, grid):
    """chi^2 of the free-yield Navier law at each T'_Y of a grid, k at its best (closed form).

    The model k (T' - T'_Y)/(1 - T') is linear in k, so at fixed T'_Y the
    weighted least-squares k and its chi^2 are closed form: the profile
    chi^2(T'_Y) is exactly the objective minimised over k. Vectorised over
    any leading axes of ``V`` and ``w`` (the bootstrap's resamples).

    Parameters
    ----------
    T : array_like, shape (n,)
        T' of the points, 0 < T' < 1.
    V, w : array_like, shape (..., n)
        V' and weights 1/V'_se of the points; a weight 0 leaves a point out.
    grid : array_like, shape (G,)
        T'_Y values.

    Returns
    -------
    (ndarray, ndarray), each of shape (..., G)
        k at each T'_Y (NaN where no k > 0 fits) and its chi^2 (+inf there).
    """
    T = np.asarray(T, dtype=float)
    grid = np.asarray(grid, dtype=float)
    V = np.asarray(V, dtype=float)
    w2 = np.asarray(w, dtype=float) ** 2
    g = laws.velocity_navier_modified(T[None, :], 1.0, grid[:, None])  # (G, n)
    with np.errstate(all="ignore"):
        a = (w2 * V) @ g.T
        b = w2 @ (g * g).T
        k = a / b
        # sum w^2 (k g - V)^2 = sum w^2 V^2 - a^2/b at the best k.
        chi2 = np.sum(w2 * V * V, axis=-1)[..., None] - a * k
    fits = np.isfinite(k) & (k > 0)
    return np.where(fits, k, np.nan), np.where(fits, np.maximum(chi2, 0.0), np.inf)


def profile_minima(chi2) -> np.ndarray:
    """Indices of the interior local minima of a profile chi^2 (shape (G,)): below the value before, not above the next."""
    chi2 = np.asarray(chi2, dtype=float)
    inner = chi2[1:-1]
    return 1 + np.flatnonzero(np.isfinite(inner) & (inner < chi2[:-2]) & (inner <= chi2[2:]))


def navier_starts(T, V, V_se, T_range=None) -> np.ndarray:
    """Global starts (k, T'_Y) of the free-yield Navier fit of many curves at once: the best T'_Y of a scan.

    The profile of every curve (:func:`navier_profile`) on one grid
    (:func:`navier_yield_grid` up to the largest T' any curve can use; at a
    T'_Y above all of a curve's own points no k fits), in one product of
    arrays: the bootstrap's resamples each start from their own global scan
    for little more than the cost of one.

    Parameters
    ----------
    T : array_like, shape (nT,)
    V, V_se : array_like, shape (..., nT)
        Curves (e.g. the pooled resamples, shape (B, nT)).
    T_range : (float or None, float or None), optional

    Returns
    -------
    ndarray, shape (..., 2)
        k and T'_Y of the best grid value of each curve (NaN where none fits).
    """
    T = np.asarray(T, dtype=float)
    V = np.asarray(V, dtype=float)
    V_se = np.asarray(V_se, dtype=float)
    mask = velocity_points(T, V, V_se, T_range)
    out = np.full(V.shape[:-1] + (2,), np.nan)
    used = mask.any(axis=tuple(range(mask.ndim - 1)))
    if not used.any():
        return out
    grid = navier_yield_grid(T[used].max())
    with np.errstate(all="ignore"):
        k, chi2 = navier_profile(T, np.where(mask, V, 0.0), np.where(mask, 1.0 / V_se, 0.0), grid)
    fits = np.isfinite(chi2).any(axis=-1)
    best = np.argmin(np.where(np.isfinite(chi2), chi2, np.inf), axis=-1)
    out[..., 0] = np.where(fits, np.take_along_axis(k, best[..., None], axis=-1)[..., 0], np.nan)
    out[..., 1] = np.where(fits, grid[best], np.nan)
    return out


def _navier_start(Tm, Vm, wm):
    """Global start of the free-yield fit: linear in k at fixed T'_Y, so a scan of T'_Y with k in closed form."""
    grid = navier_yield_grid(Tm.max())
    k, chi2 = navier_profile(Tm, Vm, wm, grid)
    if not np.isfinite(chi2).any():
        return math.nan, math.nan
    i = int(np.argmin(chi2))
    return float(k[i]), float(grid[i])


def _fit_navier_free_yield(T, V, V_se, mask, start):
    """K and T'_Y together, Levenberg-Marquardt in (log k, T'_Y)."""
    convention = "navier-free-yield"
    n = int(mask.sum())
    if n < 3:
        return _navier_failed(convention, n, T.size, f"only {n} usable points", None)
    Tm, Vm, wm = T[mask], V[mask], 1.0 / V_se[mask]
    if start is None or not np.all(np.isfinite(start)):
        start = _navier_start(Tm, Vm, wm)

    def fun(p):
        return (laws.velocity_navier_modified(Tm, math.exp(p[0]), p[1]) - Vm) * wm

    out = run_levenberg_marquardt(fun, (math.log(start[0]), start[1]))
    if isinstance(out, str):
        return _navier_failed(convention, n, T.size, out, None)
    p, chi2 = out
    if not p[1] < float(Tm.max()):
        # every point below T_Y: model identically 0, the optimiser got lost
        return _navier_failed(convention, n, T.size, "T_yield above all points", None)
    out = fit_record(convention, {"slip_length": math.exp(p[0]), "T_yield": p[1]}, n, T.size, chi2)
    out["T_yield_fixed"] = False
    return out


#: Two refined minima closer than this (relative in k, absolute in T'_Y) are one.
_SAME_MINIMUM = 1e-6


def navier_minima(T, V, V_se, *, T_range=None) -> list[dict]:
    """Every local minimum of the free-yield Navier fit, the global one first.

    Each interior local minimum of the profile chi^2(T'_Y)
    (:func:`navier_profile` on :func:`navier_yield_grid`) is refined by the
    fit itself, started there; minima the refinement merges are kept once.
    The model is 0 below T'_Y and its slope jumps at every T' of the data,
    so the profile can hold one minimum between two T' of the grid: a fit
    with more than one is *multimodal*, and which minimum is the lowest can
    change from one bootstrap resample to the next.

    Parameters
    ----------
    T, V, V_se : array_like, shape (nT,)
        As :func:`fit_navier`.
    T_range : (float or None, float or None), optional
        Inclusive bounds on T' of the points used.

    Returns
    -------
    list of dict
        The :func:`fit_navier` record of each minimum (``slip_length``,
        ``T_yield``, ``chi2``, ...), by increasing chi^2; empty with fewer
        than 3 usable points.
    """
    T = np.asarray(T, dtype=float)
    V = np.asarray(V, dtype=float)
    V_se = np.asarray(V_se, dtype=float)
    mask = velocity_points(T, V, V_se, T_range)
    if mask.sum() < 3:
        return []
    Tm, Vm, wm = T[mask], V[mask], 1.0 / V_se[mask]
    grid = navier_yield_grid(Tm.max())
    k, chi2 = navier_profile(Tm, Vm, wm, grid)
    found: list[dict] = []
    for i in profile_minima(chi2):
        fit = _fit_navier_free_yield(T, V, V_se, mask, (float(k[i]), float(grid[i])))
        if not fit["success"]:
            continue
        same = (
            abs(fit["slip_length"] - other["slip_length"]) <= _SAME_MINIMUM * other["slip_length"]
            and abs(fit["T_yield"] - other["T_yield"]) <= _SAME_MINIMUM
            for other in found
        )
        if not any(same):
            found.append(fit)
    return sorted(found, key=lambda fit: fit["chi2"])


def nearest_minimum(minima: list[dict], T_yield) -> np.ndarray:
    """Index into ``minima`` (:func:`navier_minima`) of the minimum nearest in T'_Y to each fitted T'_Y (-1 for NaN)."""
    T_yield = np.asarray(T_yield, dtype=float)
    if not minima:
        return np.full(T_yield.shape, -1)
    centres = np.array([m["T_yield"] for m in minima])
    with np.errstate(invalid="ignore"):
        index = np.argmin(np.abs(T_yield[..., None] - centres), axis=-1)
    return np.where(np.isfinite(T_yield), index, -1)
