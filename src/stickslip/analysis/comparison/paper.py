"""The comparison with the paper (its report: :mod:`stickslip.reports.comparison`): our constants beside the paper's, the meaning of its Navier constant, and the curves as the figures plot them.

It reads the fits of a run (``fits.nc``, :mod:`stickslip.analysis.fitting.product`)
and the run dataset; the guide's page on reproducing the paper says what the
comparison shows (``docs/guide/reproducing.md``).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ...model import laws
from ...model.constants import COMPARED, CONSTANTS, SYMBOLS, TWO_MINUS_BETA
from ...storage import none_for_nan
from ..fitting import product as fits_product
from ..fitting.curves import curve_data, curve_label, curve_parameters, curve_pooled, curve_selections
from ..fitting.product import conventions_of, curve_fit, estimate_of, fit_settings_of


def _mu_matching(name: str, estimate: float, beta: float, mu: float) -> float:
    """Mu at which this constant would equal the paper's value, from its scaling with mu.

    V'/mu does not depend on mu, so c1 and lambda/d (with T'_Y fitted) scale
    as mu, and theta'/mu^2 neither, so c2 scales as mu^(2 - beta).
    """
    paper = laws.PAPER_CONSTANTS[name]
    if not (np.isfinite(estimate) and estimate > 0):
        return math.nan
    power = CONSTANTS[name].mu_power
    if power == 1:
        return mu * paper / estimate
    if power == TWO_MINUS_BETA:
        # With beta at or near 2, c2 barely moves with mu: no finite, non-zero
        # mu may reach the paper's value (1 / (2 - beta) is infinite or huge).
        if not np.isfinite(beta) or beta == 2.0:
            return math.nan
        exponent = math.log(paper / estimate) / (2.0 - float(beta))
        if abs(exponent) > 700.0:  # exp would overflow or underflow to 0
            return math.nan
        # The power itself as before, so that ordinary values keep their bits.
        return mu * (paper / estimate) ** (1.0 / (2.0 - beta))
    return math.nan


def compare_with_paper(fits: xr.Dataset, ds: xr.Dataset, reconciliation: dict | None = None) -> dict:
    """Paper values beside ours: every curve's primary estimates, and the first curve in detail.

    The first curve in the grid's order is the one detailed (every
    convention, goodness of fit, the limit T' -> 1, precision): in the
    paper's run it is its only curve, the paper's setup; ``curves`` holds
    the primary estimates of every curve, the first included.

    Parameters
    ----------
    fits : xarray.Dataset
        The run's fits (:func:`stickslip.analysis.fitting.product.run_fit_dataset`, fits.nc).
    ds : xarray.Dataset
        The run dataset.
    reconciliation : dict, optional
        The summary of a reconciliation run (:func:`stickslip.analysis.reconciliation.verdicts.headline`),
        named in its own section; None: no such section.

    Returns
    -------
    dict
        ``rows``: one per (constant, convention) with the paper's value, our
        estimate and 95 % interval, whether the paper's value is inside it,
        whether this convention is the primary one, whether it moves outside
        the primary interval, and the matching mu; ``precision``: the run's
        worst relative standard error of <V'> and the interval half-widths of
        alpha and beta; ``curve``: the curve's parameters; ``goodness``: per
        convention the law's chi^2/dof and relative deviations
        (:func:`stickslip.analysis.fitting.goodness.goodness_of_fit`); ``coulomb_limit``: eq1 at
        T' -> 1 against the exact limit (:func:`stickslip.model.laws.eq1_limit_report`);
        ``curves``: per curve of the run, its ``label`` (:func:`curve_label`),
        parameters and primary ``rows``, in the grid's order.
    """
    selections = curve_selections(ds)
    selection = selections[0]
    fit = curve_fit(fits, selection)
    parameters = curve_parameters(ds, selection)
    estimator = fit_settings_of(fits).get("estimator", "time")
    sub = curve_data(ds, selection)
    variance = float(sub["distribution_variance"].values)
    limit = laws.eq1_limit_report(
        estimate_of(fit, "alpha"),
        estimate_of(fit, "c1"),
        mu=parameters["mu"],
        variance=variance,
        tau=parameters["tau"],
    )
    return {
        "curve": parameters,
        "estimator": estimator,
        "goodness": fits_product.goodness_from_dataset(fit),
        "coulomb_limit": limit | {"variance": variance},
        "reconciliation": reconciliation,
        "T_yield_fixed": none_for_nan(float(fit["T_yield_fixed"])),
        "T_range": [none_for_nan(float(fits.attrs["T_min"])), none_for_nan(float(fits.attrs["T_max"]))],
        "conventions": dict(zip(fit["convention"].values.tolist(), fit["description"].values.tolist())),
        "rows": comparison_rows(fit, parameters["mu"]),
        "navier": navier_meaning(fit),
        "precision": comparison_precision(sub, fit, estimator, parameters),
        "curves": [_curve_comparison(fits, ds, other) for other in selections],
    }


def _curve_comparison(fits: xr.Dataset, ds: xr.Dataset, selection: dict) -> dict:
    """One curve's label, parameters and primary rows (:func:`comparison_rows`)."""
    parameters = curve_parameters(ds, selection)
    rows = comparison_rows(curve_fit(fits, selection), parameters["mu"])
    return {"label": curve_label(selection), "curve": parameters, "rows": [row for row in rows if row["primary"]]}


#: A constant within this fraction of the paper's value is *close*: the paper
#: prints two digits of fits of laws that do not hold exactly, so agreement to
#: a tenth is what its text can be held to, whatever our standard errors.
CLOSE = 0.10


def _optional(fit: xr.Dataset, variable: str, name: str, convention: str) -> float:
    """A (constant, convention) value of fits.nc that older products lack (NaN then)."""
    if variable not in fit.variables:
        return math.nan
    return float(fit[variable].sel(constant=name, convention=convention))


def navier_meaning(fit: xr.Dataset) -> dict:
    """What the paper's Navier constant k of a curve means: its slip length, its fit, its minima, its grid dependence.

    Parameters
    ----------
    fit : xarray.Dataset
        One curve's fits (:func:`stickslip.analysis.fitting.product.curve_fit`).

    Returns
    -------
    dict
        Per Navier convention (``navier-free-yield``, ``navier-fixed-yield``):
        ``k``, ``ci_low``, ``ci_high``, ``lambda_over_d`` = k/(I0 sqrt(pi/6)) and its
        interval, ``chi2_dof`` of the law, ``subgrid_min``/``subgrid_max``
        (k over sub-grids of T', :mod:`stickslip.analysis.fitting.grid_dependence`)
        and ``multimodal``, ``other_minimum_fraction``, ``minima`` (k and
        share of resamples of each local minimum, free yield only); and
        ``I0``, ``n_subgrids``.
    """
    I0 = float(fit["I0"]) if "I0" in fit.variables else laws.JOP_I0
    out = {"I0": I0, "n_subgrids": 0}
    for convention in ("navier-free-yield", "navier-fixed-yield"):
        if convention not in fit["convention"].values:
            continue
        k, low, high = (estimate_of(fit, "slip_length", convention, key) for key in ("estimate", "ci_low", "ci_high"))
        entry = {
            "k": k,
            "ci_low": low,
            "ci_high": high,
            "lambda_over_d": laws.slip_length_over_d(k, I0),
            "lambda_over_d_ci_low": laws.slip_length_over_d(low, I0),
            "lambda_over_d_ci_high": laws.slip_length_over_d(high, I0),
            "chi2_dof": float(fit["chi2_dof"].sel(convention=convention)),
            "subgrid_min": _optional(fit, "subgrid_min", "slip_length", convention),
            "subgrid_max": _optional(fit, "subgrid_max", "slip_length", convention),
            "multimodal": False,
            "other_minimum_fraction": math.nan,
            "minima": [],
        }
        if "multimodal" in fit.variables:
            at = fit.sel(convention=convention)
            entry["multimodal"] = bool(at["multimodal"])
            entry["other_minimum_fraction"] = float(at["other_minimum_fraction"])
            if convention == "navier-free-yield":
                entry["minima"] = [
                    {"k": float(m), "fraction": float(f)}
                    for m, f in zip(fit["navier_minimum_slip_length"].values, fit["navier_minimum_fraction"].values)
                    if np.isfinite(m)
                ]
        if "subgrid_n" in fit.variables:
            out["n_subgrids"] = max(
                out["n_subgrids"], int(fit["subgrid_n"].sel(constant="slip_length", convention=convention))
            )
        out[convention] = entry
    return out


def comparison_rows(fit: xr.Dataset, mu: float) -> list[dict]:
    """One row per (compared constant, convention) of a curve's fits (:func:`stickslip.analysis.fitting.product.curve_fit`) against the paper."""
    beta = estimate_of(fit, "beta")
    rows = []
    for name in COMPARED:
        primary_convention = str(fit["primary_convention"].sel(constant=name).values)
        primary_low, primary_high = (estimate_of(fit, name, key=k) for k in ("ci_low", "ci_high"))
        paper = laws.PAPER_CONSTANTS[name]
        for convention in conventions_of(fit, name):
            estimate, low, high = (estimate_of(fit, name, convention, k) for k in ("estimate", "ci_low", "ci_high"))
            primary = convention == primary_convention
            if name == "slip_length" and convention == "navier-fixed-yield":
                matching = math.nan  # T'_Y = mu_s/mu moves with mu: no scaling law
            else:
                matching = _mu_matching(name, estimate, beta, mu)
            se = estimate_of(fit, name, convention, "boot_std")
            rows.append(
                {
                    "constant": name,
                    "symbol": SYMBOLS[name],
                    "convention": convention,
                    "primary": primary,
                    "paper": paper,
                    "estimate": estimate,
                    "ci_low": low,
                    "ci_high": high,
                    "se": se,
                    "relative_deviation": (estimate - paper) / paper,
                    "deviation_in_se": (estimate - paper) / se if se > 0 else math.nan,
                    "close": bool(abs(estimate - paper) <= CLOSE * abs(paper)),
                    "subgrid_min": _optional(fit, "subgrid_min", name, convention),
                    "subgrid_max": _optional(fit, "subgrid_max", name, convention),
                    "paper_inside_ci": bool(low <= paper <= high),
                    "outside_primary_ci": bool(not primary and not (primary_low <= estimate <= primary_high)),
                    "n_points": int(fit["n_points"].sel(constant=name, convention=convention)),
                    "mu_matching_paper": matching,
                }
            )
    return rows


def comparison_precision(sub: xr.Dataset, fit: xr.Dataset, estimator: str, parameters: dict) -> dict:
    """The precision of a curve (:func:`curve_data`) and of its fitted exponents."""
    pooled = curve_pooled(sub, estimator)
    relative_se = pooled["V_se"] / pooled["V"]
    half = {n: (estimate_of(fit, n, key="ci_high") - estimate_of(fit, n, key="ci_low")) / 2 for n in ("alpha", "beta")}
    return {
        "max_relative_se_velocity": float(np.nanmax(relative_se)),
        "T_at_max_relative_se": float(sub["T"].values[np.nanargmax(relative_se)]),
        "estimator": estimator,
        "alpha_half_width": half["alpha"],
        "beta_half_width": half["beta"],
        "n_T": int(sub.sizes["T"]),
        "T_min": float(sub["T"].min()),
        "T_max": float(sub["T"].max()),
        "replicas": int(sub.sizes["replica"]),
        "intervals": int(parameters["intervals"]),
    }


def curve_plot_data(ds: xr.Dataset, fits: xr.Dataset) -> list[dict]:
    """Per-curve arrays and primary fit parameters, as the plotting functions take them.

    Parameters
    ----------
    ds : xarray.Dataset
        The run dataset.
    fits : xarray.Dataset
        Its fits (:func:`stickslip.analysis.fitting.product.run_fit_dataset`, fits.nc).

    Returns
    -------
    list of dict
        One per curve (:func:`curve_selections` order): ``label``,
        ``parameters``, the pooled ``T``, ``V``, ``V_se``, ``theta``,
        ``theta_se`` (arrays over T'), ``T_range``, the primary parameters
        of ``eq1``, ``eq2`` and ``navier``, those of ``navier_fixed``, and
        ``goodness`` (:func:`stickslip.analysis.fitting.product.goodness_from_dataset`).
    """
    out = []
    estimator = fit_settings_of(fits).get("estimator", "time")
    T_range = [none_for_nan(float(fits.attrs["T_min"])), none_for_nan(float(fits.attrs["T_max"]))]
    for selection in curve_selections(ds):
        sub = curve_data(ds, selection)
        pooled = curve_pooled(sub, estimator)
        fit = curve_fit(fits, selection)
        value = {name: estimate_of(fit, name) for name in fit["constant"].values.tolist()}
        out.append(
            {
                "label": curve_label(selection),
                "parameters": curve_parameters(ds, selection),
                "T": sub["T"].values,
                "V": pooled["V"],
                "V_se": pooled["V_se"],
                "theta": pooled["theta"],
                "theta_se": pooled["theta_se"],
                "T_range": T_range,
                "eq1": {"alpha": value["alpha"], "c1": value["c1"]},
                "eq2": {"c2": value["c2"], "beta": value["beta"]},
                "navier": {"slip_length": value["slip_length"], "T_yield": value["T_yield"]},
                "navier_fixed": {
                    "slip_length": estimate_of(fit, "slip_length", "navier-fixed-yield"),
                    "T_yield": float(fit["T_yield_fixed"]),
                },
                "goodness": fits_product.goodness_from_dataset(fit),
            }
        )
    return out
