"""Every curve of a run fitted (:func:`fit_run`), each on its own by :func:`stickslip.analysis.fitting.bootstrap.fit_all`.

The fits of a run are tabulated on its curve dimensions by
:func:`stickslip.analysis.fitting.product.run_fit_dataset` (the pipeline's
``fits.nc``), which is what everything downstream reads.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...parallel import map_ordered
from ...simulation.pooling import estimator_variables
from . import bootstrap
from .curves import curve_data, curve_label, curve_parameters, curve_pooled, curve_selections, mu_s_of
from .grid_dependence import grid_dependence
from .least_squares import velocity_points


def fit_curve(
    sub: xr.Dataset, parameters: dict, fit_settings: dict, *, estimator: str = "time", T_range=None, n_boot=None
) -> dict:
    """:func:`stickslip.analysis.bootstrap.fit_all` on one curve under an estimator.

    ``T_range`` and ``n_boot`` default to the ``fit`` settings' T_min/T_max and bootstrap.
    """
    mean, square = estimator_variables(estimator)
    return bootstrap.fit_all(
        sub["T"].values,
        sub[mean].values,
        sub[square].values,
        T_yield_fixed=mu_s_of(fit_settings) / parameters["mu"],
        T_range=(fit_settings["T_min"], fit_settings["T_max"]) if T_range is None else T_range,
        n_boot=fit_settings["bootstrap"] if n_boot is None else n_boot,
        seed=fit_settings["seed"],
    )


def unusable_reason(sub: xr.Dataset, fit_settings: dict, estimator: str = "time") -> str | None:
    """Why no T' of a curve (:func:`curve_data`) can enter its fits, or None if one can.

    A fit uses a T' in [T_min, T_max], 0 < T' < 1, with a finite <V'> > 0 and
    a finite standard error > 0 (:func:`stickslip.analysis.bootstrap.fit_all`); the
    reason counts the T' that fail each condition.
    """
    T = sub["T"].values
    T_range = (fit_settings["T_min"], fit_settings["T_max"])
    in_range = (T >= T_range[0]) & (T <= T_range[1]) & (T > 0) & (T < 1)
    if sub.sizes["replica"] == 0:
        return "every replica's <V'> is NaN or infinite"
    with np.errstate(all="ignore"):
        pooled = curve_pooled(sub, estimator)
        V, V_se = pooled["V"], pooled["V_se"]
        if velocity_points(T, V, V_se, T_range).any():
            return None
        not_finite = in_range & ~np.isfinite(V)
        zero = in_range & np.isfinite(V) & (V <= 0)
        no_se = in_range & np.isfinite(V) & (V > 0)
    found = [
        (not_finite.sum(), "<V'> NaN or infinite"),
        (zero.sum(), "<V'> = 0 (the particle never slides there)"),
        (no_se.sum(), "no standard error > 0 (fewer than 2 replicas, or all alike)"),
    ]
    found = "; ".join(f"{n} have {what}" for n, what in found if n) or "there are none"
    return (
        f"of its {in_range.sum()} T' in fit.T_min/T_max = [{T_range[0]:g}, {T_range[1]:g}] "
        f"({estimator} estimator), {found}"
    )


def fit_run(ds: xr.Dataset, fit_settings: dict, *, workers: int = 1) -> dict:
    """Fit every curve of a run.

    Parameters
    ----------
    ds : xarray.Dataset
        Run dataset.
    fit_settings : dict
        The run's ``fit`` config section (T_min, T_max, bootstrap, seed, mu_s,
        estimator).
    workers : int
        Processes to fit the curves in (:func:`stickslip.parallel.map_ordered`):
        the results are the same, to the bit, for any number.

    Returns
    -------
    dict
        ``{"settings": ..., "curves": [{"selection", "parameters", "label", "result"}]}``
        with ``result`` as returned by :func:`stickslip.analysis.bootstrap.fit_all`,
        plus its ``grid_dependence``
        (:func:`stickslip.analysis.grid_dependence.grid_dependence`).

    Raises
    ------
    ValueError
        If a curve has no T' the fits can use (:func:`unusable_reason`),
        naming the run, the curve and the reason, before any curve is fitted.
    """
    estimator = fit_settings.get("estimator", "time")
    tasks = []
    for selection in curve_selections(ds):
        sub = curve_data(ds, selection)
        problem = unusable_reason(sub, fit_settings, estimator)
        if problem is not None:
            # Fits of nothing are NaN throughout: a product that reads as a
            # result ("only 0 usable points") for a run that has none.
            curve = f"curve {curve_label(selection)}" if selection else "its curve"
            raise ValueError(f"run {ds.attrs.get('run', '')!r}, {curve}: no T' can enter the fits: {problem}")
        tasks.append((selection, sub, curve_parameters(ds, selection), fit_settings))
    return {"settings": dict(fit_settings), "curves": map_ordered(_fit_one, tasks, workers)}


def _fit_one(task) -> dict:
    """One curve of :func:`fit_run`: ``(selection, its data, its parameters, the fit settings)`` -> its entry."""
    selection, sub, parameters, fit_settings = task
    estimator = fit_settings.get("estimator", "time")
    result = fit_curve(sub, parameters, fit_settings, estimator=estimator)
    mean, square = estimator_variables(estimator)
    result["grid_dependence"] = grid_dependence(
        sub["T"].values,
        sub[mean].values,
        sub[square].values,
        T_yield_fixed=result["settings"]["T_yield_fixed"],
        T_range=result["settings"]["T_range"],
    )
    return {"selection": selection, "parameters": parameters, "label": curve_label(selection), "result": result}
