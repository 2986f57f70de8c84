"""The fits of eq1, ``T' = (V'/(V' + c1))**alpha``, and eq2, ``theta' = c2 V'**beta``, under each of their conventions."""

from __future__ import annotations

import math

import numpy as np

from ...model import laws
from .least_squares import (
    CONVENTION_CONSTANTS,
    EQ1_CONVENTIONS,
    EQ2_CONVENTIONS,
    failed_fit,
    finite_positive,
    fit_record,
    linear_scale,
    range_mask,
    required_standard_errors,
    run_levenberg_marquardt,
    too_few_points,
)


def _eq1_start(T, V, w):
    # V_model is linear in c1 for fixed alpha, so a 1-D grid over alpha with
    # c1 in closed form gives a global start that needs no prior guess.
    best = (math.inf, math.nan, math.nan)
    for alpha in np.geomspace(0.02, 5.0, 48):
        g = laws.velocity_force_law(T, alpha, 1.0)
        if not np.all(np.isfinite(g)):
            continue
        c1 = linear_scale(g, V, w)
        if not c1 > 0:
            continue
        chi2 = float(np.sum((w * (c1 * g - V)) ** 2))
        if chi2 < best[0]:
            best = (chi2, alpha, c1)
    return best[1], best[2]


def fit_eq1(T, V, V_se=None, convention="velocity-weighted", *, T_range=None, start=None):
    """Fit eq1, ``T' = (V'/(V'+c1))**alpha``.

    Parameters
    ----------
    T : array_like, shape (nT,)
        Rescaled tangential forces T', 0 < T' < 1.
    V : array_like, shape (nT,)
        Pooled mean slip velocities V'.
    V_se : array_like, shape (nT,), optional
        Standard errors of V'; required by ``"velocity-weighted"``, ignored by
        ``"tangential-unweighted"``.
    convention : {"velocity-weighted", "tangential-unweighted"}
        ``"velocity-weighted"`` (primary): residuals
        (laws.velocity_force_law(T') - V')/V'_se. ``"tangential-unweighted"``:
        residuals laws.tangential_force_law(V') - T', unweighted.
    T_range : (float or None, float or None), optional
        Inclusive bounds on T' of the points used; None = unbounded.
    start : (alpha, c1), optional
        Starting point (e.g. the point estimate, in the bootstrap); default
        from a grid search.

    Returns
    -------
    dict
        ``convention``, ``alpha``, ``c1`` (floats, NaN on failure),
        ``n_points`` (points used: finite, 0 < T' < 1, V' > 0, and for the
        weighted convention finite V'_se > 0, within ``T_range``),
        ``n_input`` (points given), ``chi2`` (sum of squared residuals),
        ``dof``, ``success`` (bool), ``reason`` ("" on success).
    """
    if convention not in EQ1_CONVENTIONS:
        raise ValueError(f"unknown eq1 convention {convention!r}; choose from {EQ1_CONVENTIONS}")
    T = np.asarray(T, dtype=float)
    V = np.asarray(V, dtype=float)
    names = CONVENTION_CONSTANTS[convention]
    mask = range_mask(T, T_range) & np.isfinite(T) & (T > 0) & (T < 1) & finite_positive(V)
    if convention == "velocity-weighted":
        V_se = required_standard_errors(V_se, "velocity-weighted eq1", "V_se")
        mask &= finite_positive(V_se)
    n = int(mask.sum())
    if n < len(names) + 1:
        return too_few_points(convention, names, n, T.size)
    Tm, Vm = T[mask], V[mask]

    if start is None or not np.all(np.isfinite(start)):
        # relative weights give a sensible start for the unweighted fit too
        w0 = 1.0 / V_se[mask] if convention == "velocity-weighted" else 1.0 / Vm
        start = _eq1_start(Tm, Vm, w0)
    p0 = np.log(np.asarray(start, dtype=float))

    # log-parameters keep alpha, c1 > 0 without bounds, so fast MINPACK LM applies
    if convention == "velocity-weighted":
        wm = 1.0 / V_se[mask]

        def fun(p):
            return (laws.velocity_force_law(Tm, math.exp(p[0]), math.exp(p[1])) - Vm) * wm
    else:

        def fun(p):
            return laws.tangential_force_law(Vm, math.exp(p[0]), math.exp(p[1])) - Tm

    out = run_levenberg_marquardt(fun, p0)
    if isinstance(out, str):
        return failed_fit(convention, names, n, T.size, out)
    p, chi2 = out
    return fit_record(convention, {"alpha": math.exp(p[0]), "c1": math.exp(p[1])}, n, T.size, chi2)


# --------------------------------------------------------------------------
# eq2
# --------------------------------------------------------------------------
def fit_eq2(V, theta, theta_se=None, convention="temperature-weighted", *, T=None, T_range=None, start=None):
    """Fit eq2, ``theta' = c2 V'**beta``.

    Parameters
    ----------
    V : array_like, shape (nT,)
        Pooled mean slip velocities V'.
    theta : array_like, shape (nT,)
        Pooled granular temperatures theta'.
    theta_se : array_like, shape (nT,), optional
        Standard errors of theta'; required by ``"temperature-weighted"``.
    convention : {"temperature-weighted", "loglog-unweighted"}
        ``"temperature-weighted"`` (primary): residuals
        (laws.temperature_law(V') - theta')/theta'_se, linear space.
        ``"loglog-unweighted"``: ordinary least squares of log theta' on
        log V' (a straight line, solved in closed form).
    T : array_like, shape (nT,), optional
        T' of the points, only needed with ``T_range``.
    T_range : (float or None, float or None), optional
        Inclusive bounds on T' of the points used.
    start : (c2, beta), optional
        Starting point of the weighted fit; default from the log-log line.

    Returns
    -------
    dict
        ``convention``, ``c2``, ``beta``, ``n_points`` (finite V' > 0,
        theta' > 0, and for the weighted convention finite theta'_se > 0),
        ``n_input``, ``chi2``, ``dof``, ``success``, ``reason``.
    """
    if convention not in EQ2_CONVENTIONS:
        raise ValueError(f"unknown eq2 convention {convention!r}; choose from {EQ2_CONVENTIONS}")
    V = np.asarray(V, dtype=float)
    theta = np.asarray(theta, dtype=float)
    names = CONVENTION_CONSTANTS[convention]
    mask = finite_positive(V) & finite_positive(theta)
    if T_range is not None:
        if T is None:
            raise ValueError("T_range needs T")
        mask &= range_mask(T, T_range)
    if convention == "temperature-weighted":
        theta_se = required_standard_errors(theta_se, "temperature-weighted eq2", "theta_se")
        mask &= finite_positive(theta_se)
    n = int(mask.sum())
    if n < len(names) + 1:
        return too_few_points(convention, names, n, V.size)
    Vm, thm = V[mask], theta[mask]
    x, y = np.log(Vm), np.log(thm)

    if convention == "loglog-unweighted" or start is None or not np.all(np.isfinite(start)):
        if np.ptp(x) == 0:
            return failed_fit(convention, names, n, V.size, "all V' equal")
        beta, logc2 = np.polyfit(x, y, 1)
        if convention == "loglog-unweighted":
            chi2 = float(np.sum((logc2 + beta * x - y) ** 2))
            return fit_record(convention, {"c2": math.exp(logc2), "beta": beta}, n, V.size, chi2)
        start = (math.exp(logc2), beta)

    wm = 1.0 / theta_se[mask]

    def fun(p):
        return (laws.temperature_law(Vm, math.exp(p[0]), p[1]) - thm) * wm

    out = run_levenberg_marquardt(fun, (math.log(start[0]), start[1]))
    if isinstance(out, str):
        return failed_fit(convention, names, n, V.size, out)
    p, chi2 = out
    return fit_record(convention, {"c2": math.exp(p[0]), "beta": p[1]}, n, V.size, chi2)
