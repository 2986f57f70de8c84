"""limits.nc and limits.json: the limit checks of a run (:func:`stickslip.analysis.checks.limits.analyse_run`) on named dimensions, and as JSON.

:func:`limits_dataset` makes the self-describing dataset, :func:`to_json`
the JSON form of the same result, and :func:`figure_data` reads the dataset
back as the limits figures (:mod:`stickslip.figures.scans`) take it.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ... import provenance
from ...storage import nan_for_none
from .limits import FIT_RANGES, LAW_FORMS, LAW_FORMULAS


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
