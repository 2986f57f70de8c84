"""The exact limits of the wall law, T' -> 1 and T' -> 0, tested on the simulation (:func:`analyse_run`).

At T' -> 1, <V'>(1 - T') -> mu tau sigma^2/2 exactly (eq1 gives alpha c1
there: :func:`eq1_limit_report` says how far it is); at T' -> 0 the powers
of :mod:`stickslip.model.asymptotics`. Why, and what a run checks, is in the
guide (``docs/guide/model.md``, "The exact limits"). The result is the run's
``limits.nc`` and ``limits.json`` (:mod:`.limits_product`) and its report
(:mod:`stickslip.reports.limits`), from the same per-curve result dict.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import xarray as xr

from ...model import laws
from ...model.asymptotics import expected_events, predicted_exponents, small_force_exponent
from ...model.laws import eq1_limit_report
from ...parallel import map_ordered
from ...simulation.pooling import pooled_statistics
from ..fitting import eq1_eq2, least_squares, limits_law
from ..fitting.curves import curve_data, curve_distribution, curve_label, curve_parameters, curve_selections

#: The laws compared by :func:`compare_laws` (:data:`stickslip.model.laws.LAWS`), and how they are labelled.
LAW_FORMULAS = {
    "eq1": f"eq1, {laws.LAWS['eq1'].formula} (velocity-weighted)",
    **{name: laws.LAWS[name].formula for name in laws.LIMITS_LAW_FORMS},
}
#: Interpolation form of each limits law (:func:`stickslip.model.laws.velocity_limits_law`).
LAW_FORMS = laws.LIMITS_LAW_FORMS
#: Fit ranges of :func:`compare_laws`.
FIT_RANGES = ("all", "window")


# --------------------------------------------------------------------------
# local exponents with a replica bootstrap
# --------------------------------------------------------------------------
def local_exponents(x, y):
    """Slopes d ln y/d ln x between consecutive points, at their geometric midpoints.

    Exact for a power law y = A x^n (every slope is n) whatever the spacing.

    Parameters
    ----------
    x, y : array_like, shape (..., m)
        Positive values along the last axis (NaN where either is not > 0).

    Returns
    -------
    x_mid : ndarray, shape (..., m - 1)
        sqrt(x_i x_(i+1)).
    slope : ndarray, shape (..., m - 1)
        (ln y_(i+1) - ln y_i)/(ln x_(i+1) - ln x_i).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        lx = np.where(x > 0, np.log(np.where(x > 0, x, 1.0)), np.nan)
        ly = np.where(y > 0, np.log(np.where(y > 0, y, 1.0)), np.nan)
        slope = np.diff(ly, axis=-1) / np.diff(lx, axis=-1)
    return np.exp(0.5 * (lx[..., 1:] + lx[..., :-1])), slope


#: Local exponents at T'_mid below this are extrapolated to T' -> 0 by :func:`extrapolate_to_zero`.
EXTRAPOLATE_BELOW = 0.1


def extrapolate_to_zero(T_mid, y, *, below=EXTRAPOLATE_BELOW):
    """Intercept y0 of an unweighted least-squares line y = y0 + a T'^(1/2) over T'_mid < ``below``.

    For k = 1 the corrections to the leading small-force powers are relative
    O(T'^(1/2)) (the guide's model page, "The exact limits"), so the local exponents approach their
    limits linearly in T'^(1/2).

    Parameters
    ----------
    T_mid : array_like, shape (m,)
        Midpoints of the local exponents.
    y : array_like, shape (..., m)
        Local exponents (NaN points are left out of each fit).

    Returns
    -------
    ndarray, shape (...)
        y0 (NaN with fewer than three finite points).
    """
    T_mid = np.asarray(T_mid, dtype=float)
    y = np.asarray(y, dtype=float)
    use = T_mid < below
    if use.sum() < 3:  # e.g. the paper's grid, which starts at T' = 0.05
        return np.full(y.shape[:-1], np.nan)
    x = np.sqrt(T_mid[use])
    flat = y[..., use].reshape(-1, use.sum())
    out = np.full(flat.shape[0], np.nan)
    for i, row in enumerate(flat):
        ok = np.isfinite(row)
        if ok.sum() >= 3:
            out[i] = np.polynomial.polynomial.polyfit(x[ok], row[ok], 1)[0]
    return out.reshape(y.shape[:-1])


def bootstrap_local_exponents(T, velocity_mean, velocity_square_mean, *, n_boot=1000, seed=0):
    """Local exponents of <V'>(T') and theta'(<V'>) with a bootstrap over replicas.

    Parameters
    ----------
    T : array_like, shape (nT,)
        Increasing T'.
    velocity_mean, velocity_square_mean : array_like, shape (nT, R)
        Per-replica <V'>_r and <V'^2>_r. Whole replicas (columns) are
        resampled, as in :func:`stickslip.analysis.fitting.bootstrap.bootstrap`: all T' of a
        replica share the forces.
    n_boot : int
        Resamples B.
    seed : int
        Seed of the generator drawing the replica indices.

    Returns
    -------
    dict of ndarray, shape (nT - 1,)
        ``T_mid``; ``velocity`` (d ln V'/d ln T'), ``temperature``
        (d ln theta'/d ln T'), ``beta`` (d ln theta'/d ln V'), each from the
        pooled data, with ``<name>_se`` (bootstrap standard deviation),
        ``<name>_ci_low`` and ``<name>_ci_high`` (95 % percentiles); floats
        ``<name>_limit`` and ``<name>_limit_se``: :func:`extrapolate_to_zero`
        of the pooled exponents and the bootstrap SD of the same on every
        resample.
    """
    T = np.asarray(T, dtype=float)
    vm = np.asarray(velocity_mean, dtype=float)
    vsq = np.asarray(velocity_square_mean, dtype=float)
    R = vm.shape[1]
    idx = np.random.default_rng(seed).integers(0, R, size=(n_boot, R))
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        point = pooled_statistics(vm, vsq)
        boot = pooled_statistics(vm[:, idx], vsq[:, idx])  # each (nT, B)

    def exponents(V, theta):
        T_mid, nv = local_exponents(T, V)
        _, nt = local_exponents(T, theta)
        _, beta = local_exponents(V, theta)
        return T_mid, {"velocity": nv, "temperature": nt, "beta": beta}

    T_mid, est = exponents(point["V"], point["theta"])
    _, samples = exponents(boot["V"].T, boot["theta"].T)  # (B, nT - 1)
    out = {"T_mid": T_mid}
    for name, value in est.items():
        s = samples[name]
        out[name] = value
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            out[f"{name}_se"] = np.nanstd(s, axis=0, ddof=1)
            out[f"{name}_ci_low"] = nanpercentile_by_column(s, 2.5)
            out[f"{name}_ci_high"] = nanpercentile_by_column(s, 97.5)
            # the same extrapolation on every resample: its SE sees the correlation along T'
            out[f"{name}_limit"] = float(extrapolate_to_zero(T_mid, value))
            out[f"{name}_limit_se"] = float(np.nanstd(extrapolate_to_zero(T_mid, s), ddof=1))
    return out


def nanpercentile_by_column(samples: np.ndarray, q: float) -> np.ndarray:
    """``np.nanpercentile(samples, q, axis=0)``, the columns without NaN in one call.

    numpy takes a NaN-aware percentile column by column in Python; a column
    without NaN gives the same number from ``np.percentile``, which takes them
    all at once.
    """
    out = np.empty(samples.shape[1])
    full = ~np.isnan(samples).any(axis=0)
    out[full] = np.percentile(samples[:, full], q, axis=0)
    if not full.all():
        out[~full] = np.nanpercentile(samples[:, ~full], q, axis=0)
    return out


# --------------------------------------------------------------------------
# T' -> 1: eq1 against the exact limit
# --------------------------------------------------------------------------
# --------------------------------------------------------------------------
# eq1 against the law that honours both limits
# --------------------------------------------------------------------------
def _model(law: str, fit: dict, T, mu: float):
    if not fit["success"]:
        return np.full(np.shape(T), np.nan)
    fixed = {} if law == "eq1" else {"mu": mu, "K1": fit["K1"], "n": fit["n"]}
    return laws.LAWS[law].predict(T, fit, **fixed)


def _fit(law: str, T, V, V_se, *, mu, K1, n, T_range):
    if law == "eq1":
        return eq1_eq2.fit_eq1(T, V, V_se, "velocity-weighted", T_range=T_range)
    form = LAW_FORMS[law]
    if not np.isfinite(n):
        out = least_squares.failed_fit(
            f"limits-law-{form}-velocity-weighted",
            ("K0", "gamma"),
            0,
            len(T),
            "no small-force power law (yield stress or T fluctuating)",
        )
        out.update(K1=float(K1), n=float(n), form=form)
        return out
    return limits_law.fit_limits_law(T, V, V_se, mu=mu, K1=K1, n=n, T_range=T_range, form=form)


def compare_laws(T, V, V_se, *, mu: float, K1: float, n: float, window) -> dict:
    """Eq1 and the limits law, fitted on all points and in a window, with extrapolation.

    Parameters
    ----------
    T, V, V_se : array_like, shape (nT,)
        Pooled curve: T', <V'> and its standard error.
    mu : float
        Friction coefficient.
    K1 : float
        tau sigma^2/2, fixed in the limits law.
    n : float
        Small-T' power of the limits law (NaN: that law is not fitted).
    window : (float, float)
        Inclusive T' bounds of the window fits.

    Returns
    -------
    dict
        law -> fit range ("all", "window") -> {``fit`` (the fitter's dict),
        ``chi2_dof``, ``model`` (V' at every T'), ``z`` ((model - data)/SE),
        ``relative_error`` ((model - data)/data), ``outside`` (T' outside the
        fitted range, bool)}; and ``window``.
    """
    T = np.asarray(T, dtype=float)
    V = np.asarray(V, dtype=float)
    V_se = np.asarray(V_se, dtype=float)
    out = {"window": [float(window[0]), float(window[1])]}
    for law in LAW_FORMULAS:
        out[law] = {}
        for rng_name, T_range in (("all", None), ("window", tuple(window))):
            fit = _fit(law, T, V, V_se, mu=mu, K1=K1, n=n, T_range=T_range)
            model = _model(law, fit, T, mu)
            with np.errstate(all="ignore"):
                z = (model - V) / V_se
                rel = (model - V) / V
            outside = ~least_squares.range_mask(T, T_range)
            dof = fit["dof"]
            out[law][rng_name] = {
                "fit": fit,
                "chi2_dof": float(fit["chi2"] / dof) if fit["success"] and dof > 0 else math.nan,
                "model": model,
                "z": z,
                "relative_error": rel,
                "outside": outside,
            }
    return out


# --------------------------------------------------------------------------
# a whole run
# --------------------------------------------------------------------------
def curve_limits(ds_curve: xr.Dataset, parameters: dict, *, window, n_boot: int, seed: int) -> dict:
    """Every limit check of one curve (replica padding already removed).

    Parameters
    ----------
    ds_curve : xarray.Dataset
        One curve of a run dataset (:func:`stickslip.analysis.fitting.curves.curve_data`),
        dims (T, replica).
    parameters : dict
        :func:`stickslip.analysis.fitting.curves.curve_parameters` of the curve.
    window : (float, float)
        T' window of the extrapolation fits.
    n_boot, seed : int
        Bootstrap of the local exponents.

    Returns
    -------
    dict
        ``small_force`` (:func:`stickslip.model.asymptotics.small_force_exponent`), ``predicted``
        (:func:`stickslip.model.asymptotics.predicted_exponents`), ``pooled`` (T, V, V_se, theta,
        theta_se), ``events`` (:func:`stickslip.model.asymptotics.expected_events` over all replicas),
        ``local_exponents`` (:func:`bootstrap_local_exponents`), ``eq1_limit``
        (:func:`eq1_limit_report` of the all-points eq1 fit), ``laws``
        (:func:`compare_laws`), ``K1``.
    """
    distribution = curve_distribution(ds_curve)
    T = ds_curve["T"].values.astype(float)
    vm = ds_curve["velocity_mean"].values
    vsq = ds_curve["velocity_square_mean"].values
    mu, tau = float(parameters["mu"]), float(parameters["tau"])
    small = small_force_exponent(distribution, parameters["fluctuating"])
    predicted = predicted_exponents(small["k"])
    with np.errstate(all="ignore"):
        pooled = pooled_statistics(vm, vsq)
    K1 = 0.5 * tau * distribution.variance
    laws_ = compare_laws(T, pooled["V"], pooled["V_se"], mu=mu, K1=K1, n=predicted["velocity"], window=window)
    eq1 = laws_["eq1"]["all"]["fit"]
    return {
        "small_force": small,
        "predicted": predicted,
        "K1": K1,
        "variance": distribution.variance,
        "pooled": {"T": T, **pooled},
        "events": expected_events(distribution, T, int(parameters["intervals"]) * vm.shape[1]),
        "local_exponents": bootstrap_local_exponents(T, vm, vsq, n_boot=n_boot, seed=seed),
        "eq1_limit": eq1_limit_report(eq1["alpha"], eq1["c1"], mu=mu, variance=distribution.variance, tau=tau),
        "laws": laws_,
    }


def analyse_run(ds: xr.Dataset, settings: dict, *, workers: int = 1) -> dict:
    """The limit checks of every curve of a run.

    Parameters
    ----------
    ds : xarray.Dataset
        Run dataset (:func:`stickslip.products.datasets.combine_points`).
    settings : dict
        The run's ``limits`` config section: ``window``, ``bootstrap``, ``seed``.
    workers : int
        Processes to analyse the curves in (:func:`stickslip.parallel.map_ordered`):
        the results are the same, to the bit, for any number.

    Returns
    -------
    dict
        ``settings``, ``laws`` (descriptions) and ``curves``: a list of
        {``label``, ``selection``, ``parameters``, and the keys of
        :func:`curve_limits`}; arrays as numpy arrays (see
        :func:`stickslip.analysis.checks.limits_product.to_json`).
    """
    tasks = [
        (selection, curve_data(ds, selection), curve_parameters(ds, selection), settings)
        for selection in curve_selections(ds)
    ]
    out = map_ordered(_analyse_one, tasks, workers)
    return {"settings": dict(settings), "laws": dict(LAW_FORMULAS), "curves": out}


def _analyse_one(task) -> dict:
    """One curve of :func:`analyse_run`: ``(selection, its data, its parameters, the settings)`` -> its entry."""
    selection, sub, parameters, settings = task
    result = curve_limits(
        sub, parameters, window=settings["window"], n_boot=settings["bootstrap"], seed=settings["seed"]
    )
    label = curve_label(selection) or str(parameters["distribution"])
    return {"label": label, "selection": selection, "parameters": parameters, **result}
