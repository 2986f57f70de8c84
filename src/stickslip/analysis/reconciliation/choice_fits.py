"""The point fits of each curve of a run under every estimator, T' grid and window, and their replica bootstrap.

What the readings (:mod:`stickslip.analysis.reconciliation.mu_matching`) are built from: per
curve its reading of the simulation (:func:`curve_choices`, :func:`curve_name`),
every point fit the readings need (:func:`curve_fits`), the bootstrap of one
fit for some of its conventions (:func:`bootstrap_record`), and how precise
the curve's <V'> is (:func:`curve_precision`).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...forces.distributions import NORMALISATIONS
from ...model.constants import COMPARED
from ...simulation.pooling import estimator_variables
from ..fitting import bootstrap
from ..fitting.curves import curve_pooled
from ..fitting.least_squares import CONVENTION_CONSTANTS
from ..fitting.run_fits import fit_curve


def curve_fits(sub: xr.Dataset, parameters: dict, fit_settings: dict, settings: dict) -> list[dict]:
    """Every point fit of one curve that the readings need (no bootstrap: :func:`bootstrap_record`).

    Parameters
    ----------
    sub : xarray.Dataset
        One curve of a run dataset (:func:`stickslip.analysis.fitting.curves.curve_data`).
    parameters : dict
        Its parameters (:func:`stickslip.analysis.fitting.curves.curve_parameters`).
    fit_settings : dict
        The run's ``fit`` section (mu_s).
    settings : dict
        The run's ``reconcile`` section (estimators, windows, T_grids).

    Returns
    -------
    list of dict
        One per (estimator, T grid, window): those three, the fitted constants
        per convention (``estimate``), the goodness of fit per convention, the
        fitted parameters of each convention that converged (``start``, where
        the bootstrap's refits start), and the pooled points of the grid (T,
        V, V_se) that the fixed-yield refit at other mu needs.
    """
    grids = {"all": [float(T) for T in sub["T"].values], **settings["T_grids"]}
    out = []
    for estimator in settings["estimators"]:
        for grid_name, T_values in grids.items():
            on_grid = sub.sel(T=list(T_values))
            pooled = curve_pooled(on_grid, estimator)
            for window in settings["windows"]:
                result = fit_curve(
                    on_grid,
                    parameters,
                    fit_settings,
                    estimator=estimator,
                    T_range=(float(window[0]), float(window[1])),
                    n_boot=0,
                )
                constants = {}
                for name in COMPARED:
                    for convention, entry in result["constants"][name]["conventions"].items():
                        constants.setdefault(convention, {})[name] = {"estimate": float(entry["estimate"])}
                start = {
                    c: [float(fit[k]) for k in CONVENTION_CONSTANTS[c]]
                    for c, fit in result["fits"].items()
                    if fit["success"]
                }
                out.append(
                    {
                        "estimator": estimator,
                        "T_grid": grid_name,
                        "window": [float(window[0]), float(window[1])],
                        "constants": constants,
                        "start": start,
                        "goodness": result["goodness"],
                        "T_yield_fixed": result["settings"]["T_yield_fixed"],
                        "T": on_grid["T"].values.tolist(),
                        "V": pooled["V"].tolist(),
                        "V_se": pooled["V_se"].tolist(),
                    }
                )
    return out


def bootstrap_record(sub: xr.Dataset, record: dict, conventions, settings: dict) -> dict:
    """Replica-bootstrap constants of one fit of :func:`curve_fits`, for some of its conventions.

    The resampled replicas depend only on the seed and the number of
    replicas, never on the conventions asked for: samples of one convention
    drawn in two calls are the same samples.

    Parameters
    ----------
    sub : xarray.Dataset
        The curve the fit was made on (:func:`stickslip.analysis.fitting.curves.curve_data`).
    record : dict
        One entry of :func:`curve_fits`.
    conventions : iterable of str
        The conventions to bootstrap; one whose point fit failed gets no samples.
    settings : dict
        The run's ``reconcile`` section (bootstrap, seed).

    Returns
    -------
    dict
        convention -> constant -> ndarray of shape (bootstrap,), NaN where a
        refit failed; empty with fewer than 2 replicas.
    """
    wanted = [c for c in conventions if c in record["start"]]
    if not wanted or sub.sizes["replica"] < 2:
        return {}
    on_grid = sub.sel(T=list(record["T"]))
    mean, square = estimator_variables(record["estimator"])
    boot = bootstrap.bootstrap(
        on_grid["T"].values,
        on_grid[mean].values,
        on_grid[square].values,
        T_yield_fixed=record["T_yield_fixed"],
        T_range=(float(record["window"][0]), float(record["window"][1])),
        n_boot=int(settings["bootstrap"]),
        seed=int(settings["seed"]),
        conventions=wanted,
        start={c: tuple(record["start"][c]) for c in wanted},
    )
    return boot["estimates"]


def curve_choices(spec: dict, parameters: dict, selection: dict) -> dict:
    """A curve's reading of the simulation: its normalisation, integrator and any other varying axis.

    Parameters
    ----------
    spec : dict
        The curve's canonical distribution spec.
    parameters : dict
        Its parameters (:func:`stickslip.analysis.fitting.curves.curve_parameters`).
    selection : dict
        Its coordinates on the run's curve dimensions.

    Returns
    -------
    dict
        ``normalisation``, ``integrator``, then each other axis of ``selection`` -> its value (a string).
    """
    out = {"normalisation": spec.get("normalisation", NORMALISATIONS[0]), "integrator": parameters["integrator"]}
    return out | {k: str(v) for k, v in selection.items() if k not in ("distribution", "integrator")}


def curve_name(spec: dict, parameters: dict, selection: dict) -> str:
    """A curve's name: its :func:`curve_choices`, e.g. ``"as-written, exact, mu=0.8"``."""
    choices = curve_choices(spec, parameters, selection)
    parts = [choices.pop("normalisation"), choices.pop("integrator")]
    return ", ".join(parts + [f"{k}={v}" for k, v in choices.items()])


def curve_precision(curve_records: list[dict]) -> dict:
    """Per curve, the largest relative standard error of <V'> under each estimator (whole T' grid)."""
    out = {}
    for curve in curve_records:
        for record in curve["fits"]:
            if record["T_grid"] != "all":
                continue
            V, V_se = np.asarray(record["V"]), np.asarray(record["V_se"])
            with np.errstate(invalid="ignore", divide="ignore"):
                relative = V_se / V
            i = int(np.nanargmax(relative))
            out.setdefault(curve["name"], {})[record["estimator"]] = {
                "max_relative_se": float(relative[i]),
                "at_T": float(record["T"][i]),
            }
    return out
