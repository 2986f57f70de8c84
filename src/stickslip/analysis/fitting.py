"""Least-squares fits of the paper's wall laws to a simulated curve, and their goodness of fit.

It is one piece, the fit of a law under a convention: every fit (eq1, eq2,
the Navier law, the limits law) runs through the same Levenberg-Marquardt
driver, point selection and record of a fit or of its failure, and the
goodness of fit reads those records, so they stay together.

The simulation gives, for ``nT`` values of T' and ``R`` independent replicas,
per-replica time averages <V'>_r and <V'^2>_r. All T' of one replica share the
same random forces (common random numbers), so a replica is a whole curve and
its errors are correlated along T'. Uncertainties therefore come from a
bootstrap that resamples whole replicas (columns), never single points.

Laws fitted (formulas live in :mod:`stickslip.model.laws`, imported, not re-written):

* eq1, ``T' = (V'/(V' + c1))**alpha``: constants ``alpha``, ``c1``;
* eq2, ``theta' = c2 V'**beta``: constants ``c2``, ``beta``;
* modified Navier slip (mu_2 = mu), V' = k (T' - T'_Y)/(1 - T')
  -> constants ``slip_length`` (k = lambda/d) and ``T_yield``.

Each law can be fitted under several *conventions* (residual space and
weights), listed in :data:`CONVENTIONS`; :data:`PRIMARY_CONVENTION` names the
one reported as "the" estimate of each constant.

Everything is dimensionless (reduced units of the paper, units "1").

The replica bootstrap and the result of all fits of a curve are in
:mod:`stickslip.analysis.bootstrap`; their NetCDF form (``fits.nc``) in
:mod:`stickslip.analysis.fits_product`.
"""

from __future__ import annotations

import math

import numpy as np

from ..model import laws
from ..model.constants import CONSTANTS

#: Convention name -> one-line description (residual space and weights), for
#: the paper's laws (:data:`stickslip.model.laws.PAPER_LAWS`), in their order.
CONVENTIONS: dict[str, str] = {c.name: c.description for law in laws.PAPER_LAWS for c in laws.LAWS[law].conventions}

#: Constants fitted by each convention, in the order of their parameters.
CONVENTION_CONSTANTS: dict[str, tuple[str, ...]] = {
    c.name: c.constants for law in laws.PAPER_LAWS for c in laws.LAWS[law].conventions
}

#: Constant -> convention whose value is reported as the primary estimate.
PRIMARY_CONVENTION: dict[str, str] = {
    name: c.primary_convention for name, c in CONSTANTS.items() if c.primary_convention in CONVENTIONS
}

#: Constant -> long name, for reports and :func:`stickslip.analysis.fits_product.curve_fit_dataset`.
CONSTANT_LONG_NAMES: dict[str, str] = {name: c.long_name for name, c in CONSTANTS.items()}

CI_LEVEL = 0.95

EQ1_CONVENTIONS = laws.LAWS["eq1"].convention_names
EQ2_CONVENTIONS = laws.LAWS["eq2"].convention_names

# Residuals that overflow while the optimiser explores far from the data are
# replaced by a large finite penalty: MINPACK cannot recover from inf/nan.
_PENALTY = 1e10


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------
def range_mask(T, T_range):
    """Where T' lies in ``T_range`` (``(lo, hi)``, either end None for open; None: everywhere), as a bool array of T's shape."""
    T = np.asarray(T, dtype=float)
    if T_range is None:
        return np.ones(T.shape, dtype=bool)
    lo, hi = T_range
    mask = np.ones(T.shape, dtype=bool)
    if lo is not None:
        mask &= T >= lo
    if hi is not None:
        mask &= T <= hi
    return mask


def _finite_positive(x):
    x = np.asarray(x, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.isfinite(x) & (x > 0)


def velocity_points(T, V, V_se, T_range):
    """Points a fit weighted in V' space can use: in range, 0 < T' < 1, finite V' > 0 and SE > 0."""
    return range_mask(T, T_range) & np.isfinite(T) & (T > 0) & (T < 1) & _finite_positive(V) & _finite_positive(V_se)


def failed_fit(convention, names, n_points, n_input, reason):
    """The record of a fit that could not be made: NaN for every parameter in ``names``, ``success`` False, the ``reason``."""
    out = {"convention": convention}
    out.update({name: math.nan for name in names})
    out.update(
        n_points=int(n_points),
        n_input=int(n_input),
        chi2=math.nan,
        dof=int(n_points - len(names)),
        success=False,
        reason=reason,
    )
    return out


def _too_few(convention, names, n_points, n_input):
    return failed_fit(convention, names, n_points, n_input, f"only {n_points} usable points")


def _standard_errors(se, fit: str, name: str):
    """The standard errors a weighted fit needs, as an array; a clear error without them."""
    if se is None:
        raise ValueError(f"{fit} fit needs {name}")
    return np.asarray(se, dtype=float)


def _ok(convention, values, n_points, n_input, chi2):
    out = {"convention": convention}
    out.update({k: float(v) for k, v in values.items()})
    out.update(
        n_points=int(n_points),
        n_input=int(n_input),
        chi2=float(chi2),
        dof=int(n_points - len(values)),
        success=True,
        reason="",
    )
    return out


#: Relative tolerances on the sum of squares, the parameters and the
#: gradient's cosine (scipy's least_squares defaults, which the fits used).
_LM_TOLERANCE = 1e-8
#: MINPACK's info values of convergence (5: too many evaluations; 6-8: a
#: tolerance too small to reach).
_LM_CONVERGED = (1, 2, 3, 4)


def _run_lm(fun, p0):
    """Levenberg-Marquardt (MINPACK lmdif) from p0; returns (params, chi2) or a reason str.

    ``scipy.optimize.leastsq`` rather than ``least_squares(method="lm")``: the
    same MINPACK algorithm with the same scaling (diag from the Jacobian's
    column norms) and tolerances, without the Python wrappers around it: the
    paper run's 4004 fits take 2.4 times less, and the estimates agree to
    better than the tolerance (a few 1e-9, relative).
    """

    def safe(p):
        r = fun(p)
        if np.isfinite(r).all():
            return r
        return np.nan_to_num(r, nan=_PENALTY, posinf=_PENALTY, neginf=-_PENALTY)

    # Imported here: the jobs that only read fits (figures, the comparison)
    # then never load scipy.optimize, a sizeable part of their start.
    from scipy.optimize import leastsq

    p0 = np.asarray(p0, dtype=float)
    if not np.all(np.isfinite(p0)):
        return "non-finite starting point"
    try:
        # One floating-point context for the whole fit, not one per evaluation: it costs as much as a small residual.
        with np.errstate(all="ignore"):
            x, _, info, message, status = leastsq(
                safe, p0, full_output=True, ftol=_LM_TOLERANCE, xtol=_LM_TOLERANCE, gtol=_LM_TOLERANCE
            )
    except (ValueError, TypeError, np.linalg.LinAlgError) as exc:  # e.g. fewer residuals than parameters
        return f"leastsq error: {exc}"
    if status not in _LM_CONVERGED:
        return f"leastsq did not converge: {message}"
    if not np.all(np.isfinite(x)):
        return "non-finite parameters"
    return x, float(np.dot(info["fvec"], info["fvec"]))


def _linear_scale(g, y, w):
    """Weighted least-squares s minimising sum (w (s g - y))^2; closed form."""
    wg = w * g
    den = np.dot(wg, wg)
    if not den > 0:
        return math.nan
    return float(np.dot(wg, w * y) / den)


# --------------------------------------------------------------------------
# eq1
# --------------------------------------------------------------------------
def _eq1_start(T, V, w):
    # V_model is linear in c1 for fixed alpha, so a 1-D grid over alpha with
    # c1 in closed form gives a global start that needs no prior guess.
    best = (math.inf, math.nan, math.nan)
    for alpha in np.geomspace(0.02, 5.0, 48):
        g = laws.velocity_force_law(T, alpha, 1.0)
        if not np.all(np.isfinite(g)):
            continue
        c1 = _linear_scale(g, V, w)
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
    mask = range_mask(T, T_range) & np.isfinite(T) & (T > 0) & (T < 1) & _finite_positive(V)
    if convention == "velocity-weighted":
        V_se = _standard_errors(V_se, "velocity-weighted eq1", "V_se")
        mask &= _finite_positive(V_se)
    n = int(mask.sum())
    if n < len(names) + 1:
        return _too_few(convention, names, n, T.size)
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

    out = _run_lm(fun, p0)
    if isinstance(out, str):
        return failed_fit(convention, names, n, T.size, out)
    p, chi2 = out
    return _ok(convention, {"alpha": math.exp(p[0]), "c1": math.exp(p[1])}, n, T.size, chi2)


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
    mask = _finite_positive(V) & _finite_positive(theta)
    if T_range is not None:
        if T is None:
            raise ValueError("T_range needs T")
        mask &= range_mask(T, T_range)
    if convention == "temperature-weighted":
        theta_se = _standard_errors(theta_se, "temperature-weighted eq2", "theta_se")
        mask &= _finite_positive(theta_se)
    n = int(mask.sum())
    if n < len(names) + 1:
        return _too_few(convention, names, n, V.size)
    Vm, thm = V[mask], theta[mask]
    x, y = np.log(Vm), np.log(thm)

    if convention == "loglog-unweighted" or start is None or not np.all(np.isfinite(start)):
        if np.ptp(x) == 0:
            return failed_fit(convention, names, n, V.size, "all V' equal")
        beta, logc2 = np.polyfit(x, y, 1)
        if convention == "loglog-unweighted":
            chi2 = float(np.sum((logc2 + beta * x - y) ** 2))
            return _ok(convention, {"c2": math.exp(logc2), "beta": beta}, n, V.size, chi2)
        start = (math.exp(logc2), beta)

    wm = 1.0 / theta_se[mask]

    def fun(p):
        return (laws.temperature_law(Vm, math.exp(p[0]), p[1]) - thm) * wm

    out = _run_lm(fun, (math.log(start[0]), start[1]))
    if isinstance(out, str):
        return failed_fit(convention, names, n, V.size, out)
    p, chi2 = out
    return _ok(convention, {"c2": math.exp(p[0]), "beta": p[1]}, n, V.size, chi2)


# --------------------------------------------------------------------------
# Navier slip
# --------------------------------------------------------------------------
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
    k = _linear_scale(laws.velocity_navier_modified(Tm, 1.0, T_yield), Vm, wm)
    if not k > 0:
        return _navier_failed(convention, n, T.size, "non-positive slip length", T_yield)
    chi2 = float(np.sum((wm * (laws.velocity_navier_modified(Tm, k, T_yield) - Vm)) ** 2))
    out = _ok(convention, {"slip_length": k}, n, T.size, chi2)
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

    out = _run_lm(fun, (math.log(start[0]), start[1]))
    if isinstance(out, str):
        return _navier_failed(convention, n, T.size, out, None)
    p, chi2 = out
    if not p[1] < float(Tm.max()):
        # every point below T_Y: model identically 0, the optimiser got lost
        return _navier_failed(convention, n, T.size, "T_yield above all points", None)
    out = _ok(convention, {"slip_length": math.exp(p[0]), "T_yield": p[1]}, n, T.size, chi2)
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


# --------------------------------------------------------------------------
# goodness of fit
# --------------------------------------------------------------------------
#: Law of each convention: the data space its goodness of fit is judged in.
LAW_OF_CONVENTION: dict[str, str] = {c: laws.law_of_convention(c).name for c in CONVENTIONS}


def law_prediction(convention: str, fit: dict, T, V):
    """What a fitted convention predicts for the quantity its law describes.

    Returns V'(T') for eq1 and the Navier laws, theta'(V') for eq2, as an
    ndarray of the shape of ``T``.
    """
    law = laws.LAWS[LAW_OF_CONVENTION[convention]]
    return law.predict(V if law.argument == "V" else T, fit)


def goodness_of_fit(convention: str, fit: dict, T, pooled: dict, T_range=None) -> dict:
    """chi^2/dof and relative deviations of a fit, judged in its law's data space.

    Every convention is judged the same way, whatever it minimised: eq1 and
    the Navier laws by (V'_model(T') - V')/V'_se, eq2 by
    (theta'_model(V') - theta')/theta'_se, on the points the fit could use
    (in ``T_range``, finite positive data and standard errors, and T' > T'_Y
    for the fixed-yield Navier law). The T' points of a curve share their
    forces (common random numbers), so their errors are positively
    correlated and chi^2 is not chi^2-distributed with dof degrees of
    freedom; chi^2/dof >> 1 still means the law misses the data by many
    standard errors.

    Parameters
    ----------
    convention : str
        A key of :data:`CONVENTIONS`.
    fit : dict
        The convention's fit (:func:`fit_eq1`, :func:`fit_eq2`, :func:`fit_navier`).
    T : array_like, shape (nT,)
    pooled : dict
        ``V``, ``V_se``, ``theta``, ``theta_se`` of shape (nT,)
        (:func:`stickslip.simulation.pooling.pooled_statistics`).
    T_range : (float or None, float or None), optional

    Returns
    -------
    dict
        ``law``, ``n_points``, ``n_parameters``, ``chi2``, ``dof``, ``chi2_dof``,
        ``max_abs_z`` (largest ``|residual|/SE``), ``max_relative_deviation`` and
        ``rms_relative_deviation`` (of model/data - 1); NaN where the fit failed.
    """
    law = LAW_OF_CONVENTION[convention]
    n_par = len(CONVENTION_CONSTANTS[convention])
    out = {
        "law": law,
        "n_points": 0,
        "n_parameters": n_par,
        "chi2": math.nan,
        "dof": 0,
        "chi2_dof": math.nan,
        "max_abs_z": math.nan,
        "max_relative_deviation": math.nan,
        "rms_relative_deviation": math.nan,
    }
    if not fit["success"]:
        return out
    T = np.asarray(T, dtype=float)
    V = np.asarray(pooled["V"], dtype=float)
    data, se = (pooled["theta"], pooled["theta_se"]) if law == "eq2" else (V, pooled["V_se"])
    data, se = np.asarray(data, dtype=float), np.asarray(se, dtype=float)
    mask = (
        range_mask(T, T_range)
        & np.isfinite(T)
        & (T > 0)
        & (T < 1)
        & _finite_positive(V)
        & _finite_positive(data)
        & _finite_positive(se)
    )
    if convention == "navier-fixed-yield":
        mask &= T > fit["T_yield"]
    n = int(mask.sum())
    with np.errstate(all="ignore"):
        model = law_prediction(convention, fit, T[mask], V[mask])
        z = (model - data[mask]) / se[mask]
        relative = model / data[mask] - 1.0
    chi2 = float(np.sum(z**2))
    dof = n - n_par
    out.update(
        n_points=n,
        chi2=chi2,
        dof=int(dof),
        chi2_dof=chi2 / dof if dof > 0 else math.nan,
        max_abs_z=float(np.max(np.abs(z))) if n else math.nan,
        max_relative_deviation=float(np.max(np.abs(relative))) if n else math.nan,
        rms_relative_deviation=float(np.sqrt(np.mean(relative**2))) if n else math.nan,
    )
    return out


# --------------------------------------------------------------------------
# the law that honours both exact limits (stickslip.analysis.limits)
# --------------------------------------------------------------------------
def _limits_law_start(T, V, w, mu, K1, n, form):
    # Linear and sqrt forms: V_model = a + K0 b is linear in K0 for fixed
    # gamma, so a 1-D grid over gamma with K0 in closed form gives a global
    # start, as for eq1. Geometric form: K0 enters non-linearly, so a 2-D grid.
    best = (math.inf, math.nan, math.nan)
    for gamma in np.geomspace(0.02, 50.0, 64):
        if form != "geometric":
            a = laws.velocity_limits_law(T, mu, 0.0, K1, gamma, n, form)
            b = laws.velocity_limits_law(T, mu, 1.0, K1, gamma, n, form) - a
            K0 = _linear_scale(b, V - a, w)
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

        res = _run_lm(fun, np.log(np.asarray(start, dtype=float)))
        if isinstance(res, str):
            out = failed_fit(convention, names, n_used, T.size, res)
        else:
            p, chi2 = res
            out = _ok(convention, {"K0": math.exp(p[0]), "gamma": math.exp(p[1])}, n_used, T.size, chi2)
    out.update(K1=float(K1), n=float(n), form=form)
    return out
