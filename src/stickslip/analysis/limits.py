"""The exact limits of the wall law, T' -> 1 and T' -> 0, tested on the simulation.

T' -> 1 (Coulomb). <V'>(1 - T') -> mu tau sigma^2/2 exactly
(:func:`stickslip.model.laws.coulomb_limit`). Eq1 gives V'(1 - T') -> alpha c1
there, so a fitted eq1 honours the limit only if alpha c1 = mu tau sigma^2/2;
:func:`eq1_limit_report` says how far it is.

T' -> 0 (small forces; P fluctuating). The particle slides only while
P'(t) < T'. Let the node density behave as p(f) ~ f^(k-1) near 0
(:func:`stickslip.model.asymptotics.small_force_exponent`; k = 1 when p(0) > 0). Two kinds of event:

* a *pair*: two consecutive nodes below T' (probability ~ T'^(2k) per
  interval). P' < T' for a whole interval tau, so V' ~ mu T' tau, its time
  integral ~ mu T' tau^2 and that of V'^2 ~ mu^2 T'^2 tau^3:
  <V'> ~ mu T'^(2k+1), theta' ~ mu^2 T'^(2k+2);
* a *single* node f < T' between two O(1) neighbours (probability ~ T'^k).
  With Delta = T' - f, P' stays below T' for a time ~ Delta, V' ~ mu Delta^2:
  time integrals mu Delta^3 and mu^2 Delta^5, so <V'> ~ mu T'^(k+3) and
  theta' ~ mu^2 T'^(k+5). A neighbour a close to f weights the event by
  1/a^2 (V') and 1/a^3 (V'^2); integrated over a ~ a^(k-1) down to a ~ T'
  this turns into the pair scaling when k < 2 (V') or k < 3 (theta'), and
  gives a log(1/T') factor at k = 2 (V') and k = 3 (theta').

The leading powers are the smaller ones: n_V = min(2k+1, k+3) and
n_theta = min(2k+2, k+5), so the local beta = d ln theta'/d ln V' tends to
n_theta/n_V: (2k+2)/(2k+1) for k <= 2 (4/3 at k = 1; 6/5 at k = 2, approached
only logarithmically), (2k+2)/(k+3) for 2 <= k <= 3, (k+5)/(k+3) above. The
corrections are relative O(T'^(1/2)) for k = 1: after a pair the velocity
mu T' decays against a normal force rising at an O(1) rate, in a time
~ (T'/F)^(1/2). At T' -> 1, V' is a reflected
random walk whose stationary law is exponential, so theta' -> V'^2 (beta -> 2)
and d ln V'/d ln T' -> T'/(1 - T'). A positive lower end of the support
(truncation, uniform with low > 0) gives a yield stress instead: V' = 0 for
T' below it, no power law. With T fluctuating an upper end X_max does:
V' = 0 for T' <= 1/X_max (:func:`stickslip.model.asymptotics.predicted_yield`).

Everything is dimensionless (the paper's reduced units).

The theory above is :mod:`stickslip.model.asymptotics`; this module tests it
on a run (:func:`analyse_run`) and makes the run's ``limits.nc``
(:func:`limits_dataset`); :mod:`stickslip.reports.limits` writes its report
from the same per-curve result dict.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import xarray as xr

from .. import provenance
from ..forces.tables import distribution_of
from ..model import laws
from ..model.asymptotics import expected_events, predicted_exponents, small_force_exponent
from ..model.laws import eq1_limit_report
from ..simulation.pooling import pooled_statistics
from ..storage import nan_for_none
from . import comparison, fitting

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
    O(T'^(1/2)) (module docstring), so the local exponents approach their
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
        resampled, as in :func:`stickslip.analysis.bootstrap.bootstrap`: all T' of a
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
            out[f"{name}_ci_low"] = np.nanpercentile(s, 2.5, axis=0)
            out[f"{name}_ci_high"] = np.nanpercentile(s, 97.5, axis=0)
            # the same extrapolation on every resample: its SE sees the correlation along T'
            out[f"{name}_limit"] = float(extrapolate_to_zero(T_mid, value))
            out[f"{name}_limit_se"] = float(np.nanstd(extrapolate_to_zero(T_mid, s), ddof=1))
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
        return fitting.fit_eq1(T, V, V_se, "velocity-weighted", T_range=T_range)
    form = LAW_FORMS[law]
    if not np.isfinite(n):
        out = fitting.failed_fit(
            f"limits-law-{form}-velocity-weighted",
            ("K0", "gamma"),
            0,
            len(T),
            "no small-force power law (yield stress or T fluctuating)",
        )
        out.update(K1=float(K1), n=float(n), form=form)
        return out
    return fitting.fit_limits_law(T, V, V_se, mu=mu, K1=K1, n=n, T_range=T_range, form=form)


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
            outside = ~fitting.range_mask(T, T_range)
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
        One curve of a run dataset (:func:`stickslip.analysis.comparison.curve_data`),
        dims (T, replica).
    parameters : dict
        :func:`stickslip.analysis.comparison.curve_parameters` of the curve.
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
    distribution = distribution_of(ds_curve)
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


def analyse_run(ds: xr.Dataset, settings: dict) -> dict:
    """The limit checks of every curve of a run.

    Parameters
    ----------
    ds : xarray.Dataset
        Run dataset (:func:`stickslip.products.datasets.combine_points`).
    settings : dict
        The run's ``limits`` config section: ``window``, ``bootstrap``, ``seed``.

    Returns
    -------
    dict
        ``settings``, ``laws`` (descriptions) and ``curves``: a list of
        {``label``, ``selection``, ``parameters``, and the keys of
        :func:`curve_limits`}; arrays as numpy arrays (see :func:`to_json`).
    """
    out = []
    for selection in comparison.curve_selections(ds):
        parameters = comparison.curve_parameters(ds, selection)
        sub = comparison.curve_data(ds, selection)
        result = curve_limits(
            sub, parameters, window=settings["window"], n_boot=settings["bootstrap"], seed=settings["seed"]
        )
        label = comparison.curve_label(selection) or str(parameters["distribution"])
        out.append({"label": label, "selection": selection, "parameters": parameters, **result})
    return {"settings": dict(settings), "laws": dict(LAW_FORMULAS), "curves": out}


def to_json(obj):
    """The result of :func:`analyse_run` with arrays as lists (for :func:`stickslip.storage.write_json`)."""
    if isinstance(obj, dict):
        return {k: to_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_json(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def limits_dataset(result: dict, config: dict | None = None) -> xr.Dataset:
    """The result of :func:`analyse_run` on named dimensions, self-describing.

    Dims ``curve`` (one per curve, labelled), ``T`` (the run's T'), ``pair``
    (consecutive T' pairs of the local exponents), ``law`` (eq1, limits_law)
    and ``fit_range`` (all, window). Every variable has ``long_name`` and
    ``units`` ("1": everything is dimensionless); provenance in the attributes.
    """
    curves = result["curves"]
    T = np.asarray(curves[0]["pooled"]["T"], dtype=float)
    for c in curves:
        if not np.array_equal(np.asarray(c["pooled"]["T"], dtype=float), T):
            raise ValueError("curves of a run must share their T' grid")
    variables = _Variables(curves)
    _pooled_and_event_variables(variables)
    _exponent_variables(variables)
    _small_force_and_limit_variables(variables)
    _law_fit_variables(variables, T.size)
    attrs = {
        "title": "exact limits of the wall law: local exponents, eq1 at T' -> 1, eq1 against the limits law",
        "window_low": float(result["settings"]["window"][0]),
        "window_high": float(result["settings"]["window"][1]),
        "n_boot": int(result["settings"]["bootstrap"]),
        "seed": int(result["settings"]["seed"]),
        **provenance.attributes(config),
    }
    return xr.Dataset(variables.data, coords=_limits_coordinates(curves, T, result["settings"]["window"]), attrs=attrs)


class _Variables:
    """The data variables of :func:`limits_dataset` as they are added, every one dimensionless."""

    def __init__(self, curves: list[dict]):
        self.curves = curves
        self.data = {}

    def stack(self, get) -> np.ndarray:
        """``get(curve)`` of every curve, stacked along a first axis ``curve``."""
        return np.array([np.asarray(get(c), dtype=float) for c in self.curves])

    def put(self, name, dims, values, long_name) -> None:
        self.data[name] = (dims, values, {"long_name": long_name, "units": "1"})


def _pooled_and_event_variables(v: _Variables) -> None:
    v.put("velocity", ("curve", "T"), v.stack(lambda c: c["pooled"]["V"]), "mean slip velocity <V'> (pooled)")
    v.put("velocity_se", ("curve", "T"), v.stack(lambda c: c["pooled"]["V_se"]), "standard error of <V'>")
    v.put("temperature", ("curve", "T"), v.stack(lambda c: c["pooled"]["theta"]), "wall granular temperature theta'")
    v.put("temperature_se", ("curve", "T"), v.stack(lambda c: c["pooled"]["theta_se"]), "standard error of theta'")
    v.put(
        "expected_single_events",
        ("curve", "T"),
        v.stack(lambda c: c["events"]["single"]),
        "expected number of nodes below T' in all replicas",
    )
    v.put(
        "expected_pair_events",
        ("curve", "T"),
        v.stack(lambda c: c["events"]["pair"]),
        "expected number of consecutive node pairs below T' in all replicas",
    )


def _exponent_variables(v: _Variables) -> None:
    for name, long in (
        ("velocity", "local exponent d ln<V'>/d ln T'"),
        ("temperature", "local exponent d ln theta'/d ln T'"),
        ("beta", "local exponent d ln theta'/d ln <V'>"),
    ):
        for suffix, long_name in (
            ("", long),
            ("_se", f"replica-bootstrap standard deviation of the {long}"),
            ("_ci_low", f"2.5 % replica-bootstrap percentile of the {long}"),
            ("_ci_high", f"97.5 % replica-bootstrap percentile of the {long}"),
        ):
            key = f"{name}{suffix}"
            v.put(
                f"{name}_exponent{suffix}",
                ("curve", "pair"),
                v.stack(lambda c, key=key: c["local_exponents"][key]),
                long_name,
            )


def _small_force_and_limit_variables(v: _Variables) -> None:
    curves = v.curves
    v.put(
        "small_force_k",
        ("curve",),
        np.array([float(nan_for_none(c["small_force"]["k"])) for c in curves]),
        "small-force exponent k of the node density, p(f) ~ f^(k-1) at 0 (NaN: none)",
    )
    v.put(
        "yield_T",
        ("curve",),
        np.array([float(nan_for_none(c["small_force"]["yield_T"])) for c in curves]),
        "T' at and below which <V'> = 0 exactly (P fluctuating: lower end of the force support; "
        "T fluctuating: 1 over its upper end; NaN: none)",
    )
    for key, long in (
        ("velocity", "predicted small-T' exponent n_V of <V'> ~ mu T'^n_V"),
        ("temperature", "predicted small-T' exponent of theta' ~ mu^2 T'^n_theta"),
        ("beta", "predicted small-T' local beta = n_theta/n_V"),
    ):
        v.put(
            f"predicted_{key}_exponent",
            ("curve",),
            np.array([float(nan_for_none(c["predicted"][key])) for c in curves]),
            long,
        )
    v.put("K1", ("curve",), np.array([c["K1"] for c in curves]), "tau sigma^2/2, exact limit of <V'>(1-T')/mu")
    for key, long in (
        ("alpha_c1", "alpha c1 of the all-points eq1 fit, its limit of V'(1-T')"),
        ("exact", "exact limit mu tau sigma^2/2 of <V'>(1-T')"),
        ("ratio", "alpha c1 over the exact limit"),
        ("c1_forced", "c1 = mu tau sigma^2/(2 alpha) that the exact limit forces"),
    ):
        v.put(f"eq1_limit_{key}", ("curve",), np.array([c["eq1_limit"][key] for c in curves]), long)


def _law_fit_variables(v: _Variables, n_T: int) -> None:
    law_names, ranges = list(LAW_FORMULAS), list(FIT_RANGES)
    shape = (len(v.curves), len(law_names), len(ranges))
    chi2_dof = np.full(shape, np.nan)
    parameters = {k: np.full(shape, np.nan) for k in ("alpha", "c1", "K0", "gamma")}
    per_T = {k: np.full(shape + (n_T,), np.nan) for k in ("model", "z", "relative_error")}
    for i, c in enumerate(v.curves):
        for j, law in enumerate(law_names):
            for r, range_name in enumerate(ranges):
                entry = c["laws"][law][range_name]
                chi2_dof[i, j, r] = float(nan_for_none(entry["chi2_dof"]))
                for k, array in parameters.items():
                    if k in entry["fit"]:
                        array[i, j, r] = float(nan_for_none(entry["fit"][k]))
                for k, array in per_T.items():
                    array[i, j, r] = np.asarray(entry[k], dtype=float)
    dims = ("curve", "law", "fit_range")
    v.put("chi2_dof", dims, chi2_dof, "chi^2 per degree of freedom of the fit (residuals in V' over SE)")
    v.put("alpha", dims, parameters["alpha"], "eq1 exponent alpha (NaN for the limits law)")
    v.put("c1", dims, parameters["c1"], "eq1 velocity scale c1 (NaN for the limits law)")
    v.put("K0", dims, parameters["K0"], "limits-law small-T' prefactor K0 (NaN for eq1)")
    v.put("gamma", dims, parameters["gamma"], "limits-law crossover exponent gamma (NaN for eq1)")
    v.put("model_velocity", dims + ("T",), per_T["model"], "<V'> of the fitted law")
    v.put("residual_z", dims + ("T",), per_T["z"], "(model - data)/SE of <V'>")
    v.put("relative_error", dims + ("T",), per_T["relative_error"], "(model - data)/data of <V'>")


def _limits_coordinates(curves: list[dict], T: np.ndarray, window) -> dict:
    one = "1"
    T_mid = np.asarray(curves[0]["local_exponents"]["T_mid"], dtype=float)
    return {
        "curve": (
            "curve",
            np.array([c["label"] for c in curves]),
            {"long_name": "curve of the run (its varying axes)"},
        ),
        "distribution": (
            "curve",
            np.array([str(c["parameters"]["distribution"]) for c in curves]),
            {"long_name": "force distribution (label in the run's config)"},
        ),
        "mu": (
            "curve",
            np.array([float(c["parameters"]["mu"]) for c in curves]),
            {"long_name": "particle-wall friction coefficient mu", "units": one},
        ),
        "T": ("T", T, {"long_name": "rescaled tangential force T' = T/(mu <P>)", "units": one}),
        "T_mid": ("pair", T_mid, {"long_name": "geometric midpoint of two consecutive T'", "units": one}),
        "T_low": ("pair", T[:-1], {"long_name": "lower T' of the pair", "units": one}),
        "T_high": ("pair", T[1:], {"long_name": "upper T' of the pair", "units": one}),
        "law": (
            "law",
            np.array(list(LAW_FORMULAS)),
            {"long_name": "wall law; " + "; ".join(f"{k}: {v}" for k, v in LAW_FORMULAS.items())},
        ),
        "fit_range": (
            "fit_range",
            np.array(list(FIT_RANGES)),
            {"long_name": f"T' used by the fit: all points, or the window {window}"},
        ),
    }


def figure_data(ds: xr.Dataset) -> tuple[list[dict], list[dict], list[float]]:
    """What the limits figures take, from :func:`limits_dataset` (limits.nc).

    Returns
    -------
    (list of dict, list of dict, [float, float])
        The curves of :func:`stickslip.figures.scans.figure_local_exponents`, those
        of :func:`stickslip.figures.scans.figure_limits_law` (the window fits), and
        the window.
    """
    exponents, law_fits = [], []
    for i, label in enumerate(ds["curve"].values.tolist()):
        curve = ds.isel(curve=i)
        exponents.append(
            {
                "label": label,
                "T_mid": ds["T_mid"].values,
                **{
                    key: curve[f"{name}_exponent{suffix}"].values
                    for name in ("velocity", "beta")
                    for key, suffix in ((name, ""), (f"{name}_se", "_se"))
                },
                "predicted_velocity": float(curve["predicted_velocity_exponent"]),
                "predicted_beta": float(curve["predicted_beta_exponent"]),
            }
        )
        window_fits = curve.sel(fit_range="window")
        laws_ = []
        for name in ds["law"].values.tolist():
            fit = window_fits.sel(law=name)
            if name == "eq1":
                form, params = None, {k: float(fit[k]) for k in ("alpha", "c1")}
            else:
                form = LAW_FORMS[name]
                params = {
                    "K0": float(fit["K0"]),
                    "K1": float(curve["K1"]),
                    "gamma": float(fit["gamma"]),
                    "n": float(curve["predicted_velocity_exponent"]),
                }
            laws_.append({"name": name, "form": form, "params": params, "z": fit["residual_z"].values})
        law_fits.append(
            {
                "label": label,
                "mu": float(curve["mu"]),
                "T": ds["T"].values,
                "V": curve["velocity"].values,
                "V_se": curve["velocity_se"].values,
                "laws": laws_,
            }
        )
    return exponents, law_fits, [float(ds.attrs["window_low"]), float(ds.attrs["window_high"])]
