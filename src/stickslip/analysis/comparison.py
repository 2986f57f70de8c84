"""From a run dataset to fitted constants, the comparison with the paper, and scan summaries.

A run dataset (:func:`stickslip.products.datasets.combine_points`) holds one or more
*curves*: every combination of its dimensions other than ``T`` and
``replica``, each named by its *selection* ({dimension: value},
:func:`curve_selections`). Each curve is fitted on its own
(:func:`stickslip.analysis.bootstrap.fit_all`, :func:`fit_run`); the fits of a run are
tabulated on its curve dimensions (:func:`stickslip.analysis.fits_product.run_fit_dataset`, the pipeline's
``fits.nc``), which is what everything downstream reads
(:func:`stickslip.analysis.fits_product.curve_fit`, :func:`compare_with_paper`, :func:`curve_plot_data`).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import xarray as xr

from .. import render
from ..model import laws
from ..model.constants import COMPARED, CONSTANTS, SYMBOLS, TWO_MINUS_BETA
from ..products.datasets import curve_dims
from ..render import Bullets, Heading, Paragraph, Table, number
from ..simulation.pooling import estimator_variables, pooled_statistics
from ..storage import none_for_nan
from . import bootstrap, fits_product, fitting
from .fits_product import conventions_of, curve_fit, estimate_of, fit_settings_of


def curve_selections(ds: xr.Dataset) -> list[dict]:
    """Every curve of a run as {dimension: coordinate value} (empty dict for a single curve)."""
    dims = curve_dims(ds)
    values = [ds[d].values.tolist() for d in dims]
    return [dict(zip(dims, combo)) for combo in itertools.product(*values)]


_AXIS_BEFORE_IT_EXISTED = {"integrator": "exact"}


def curve_parameters(ds: xr.Dataset, selection: dict) -> dict:
    """Every axis value of a curve (scalar coordinates included), JSON-serialisable."""
    out = {}
    for name in ("distribution", "fluctuating", "integrator", "tau", "mu", "intervals", "burn_in", "replicas", "seed"):
        if name not in selection and name not in ds.variables:
            # Datasets from before an axis existed hold its only value then.
            out[name] = _AXIS_BEFORE_IT_EXISTED[name]
            continue
        value = selection[name] if name in selection else ds[name].values.item()
        out[name] = value.item() if isinstance(value, np.generic) else value
    return out


def curve_label(selection: dict) -> str:
    """Short legend label of a curve, made of the values that vary in its run ("" for a single curve)."""
    return ", ".join(f"{k}={v}" for k, v in selection.items())


def mu_s_of(fit_settings: dict) -> float:
    return laws.JOP_MU_S if fit_settings.get("mu_s") is None else float(fit_settings["mu_s"])


def mu_2_of(fit_settings: dict) -> float:
    return laws.JOP_MU_2 if fit_settings.get("mu_2") is None else float(fit_settings["mu_2"])


def curve_data(ds: xr.Dataset, selection: dict) -> xr.Dataset:
    """One curve, without the replicas that are padding (NaN)."""
    sub = ds.sel(selection) if selection else ds
    present = np.isfinite(sub["velocity_mean"].values).all(axis=0)
    return sub.isel(replica=np.flatnonzero(present))


def curve_pooled(sub: xr.Dataset, estimator: str = "time") -> dict:
    """Pooled V, V_se, theta, theta_se of one curve under an estimator (arrays of shape (nT,))."""
    mean, square = estimator_variables(estimator)
    return pooled_statistics(sub[mean].values, sub[square].values)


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
        if fitting.velocity_points(T, V, V_se, T_range).any():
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


def fit_run(ds: xr.Dataset, fit_settings: dict) -> dict:
    """Fit every curve of a run.

    Parameters
    ----------
    ds : xarray.Dataset
        Run dataset.
    fit_settings : dict
        The run's ``fit`` config section (T_min, T_max, bootstrap, seed, mu_s,
        estimator).

    Returns
    -------
    dict
        ``{"settings": ..., "curves": [{"selection", "parameters", "label", "result"}]}``
        with ``result`` as returned by :func:`stickslip.analysis.bootstrap.fit_all`.

    Raises
    ------
    ValueError
        If a curve has no T' the fits can use (:func:`unusable_reason`),
        naming the run, the curve and the reason.
    """
    out = []
    estimator = fit_settings.get("estimator", "time")
    for selection in curve_selections(ds):
        sub = curve_data(ds, selection)
        problem = unusable_reason(sub, fit_settings, estimator)
        if problem is not None:
            # Fits of nothing are NaN throughout: a product that reads as a
            # result ("only 0 usable points") for a run that has none.
            curve = f"curve {curve_label(selection)}" if selection else "its curve"
            raise ValueError(f"run {ds.attrs.get('run', '')!r}, {curve}: no T' can enter the fits: {problem}")
        parameters = curve_parameters(ds, selection)
        result = fit_curve(sub, parameters, fit_settings, estimator=estimator)
        out.append(
            {"selection": selection, "parameters": parameters, "label": curve_label(selection), "result": result}
        )
    return {"settings": dict(fit_settings), "curves": out}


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
        The run's fits (:func:`stickslip.analysis.fits_product.run_fit_dataset`, fits.nc).
    ds : xarray.Dataset
        The run dataset.
    reconciliation : dict, optional
        The summary of a reconciliation run (:func:`stickslip.analysis.reconciliation.headline`),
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
        (:func:`stickslip.analysis.fitting.goodness_of_fit`); ``coulomb_limit``: eq1 at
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
        "precision": comparison_precision(sub, fit, estimator, parameters),
        "curves": [_curve_comparison(fits, ds, other) for other in selections],
    }


def _curve_comparison(fits: xr.Dataset, ds: xr.Dataset, selection: dict) -> dict:
    """One curve's label, parameters and primary rows (:func:`comparison_rows`)."""
    parameters = curve_parameters(ds, selection)
    rows = comparison_rows(curve_fit(fits, selection), parameters["mu"])
    return {"label": curve_label(selection), "curve": parameters, "rows": [row for row in rows if row["primary"]]}


def comparison_rows(fit: xr.Dataset, mu: float) -> list[dict]:
    """One row per (compared constant, convention) of a curve's fits (:func:`stickslip.analysis.fits_product.curve_fit`) against the paper."""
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


#: Unicode symbols of the constants (:data:`stickslip.model.constants.CONSTANTS`), for the text of the reports.
S = {name: constant.symbol for name, constant in CONSTANTS.items()}


def describe_goodness(goodness: dict) -> str:
    """One sentence on a fit's goodness: its chi^2/dof, and how close it is in per cent."""
    if not np.isfinite(goodness["chi2_dof"]):
        return "no fit"
    chi2_dof = goodness["chi2_dof"]
    verdict = "consistent with the data" if chi2_dof < 2 else "fails statistically" if chi2_dof > 10 else "marginal"
    return (
        f"χ²/dof = {number(chi2_dof)} over {goodness['n_points']} points: {verdict} "
        f"(worst point {number(goodness['max_abs_z'], 2)} SE away), "
        f"within {number(100 * goodness['max_relative_deviation'], 3)} % of every point "
        f"(rms {number(100 * goodness['rms_relative_deviation'], 2)} %)"
    )


def _listed(items: list[str]) -> str:
    """Items joined as a list in a sentence: a; a and b; a, b and c."""
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def comparison_overview(comparison: dict) -> list[str]:
    """Three plain sentences: what matches the paper, what does not, and the best explanation found.

    "Matches" is the paper's value inside our 95 % interval (primary
    convention), on each curve of the run; what does not match is given with
    its values on the detailed (first) curve; the explanation is the
    reconciliation's best reading when the run names one, else the μ at
    which each constant that scales with μ would equal the paper's.
    """
    curves = comparison.get("curves") or [{"label": "", "rows": [r for r in comparison["rows"] if r["primary"]]}]
    several = len(curves) > 1
    detailed = curves[0]["label"]
    inside = {row["constant"]: [] for row in curves[0]["rows"]}
    for curve in curves:
        for row in curve["rows"]:
            if row["paper_inside_ci"]:
                inside[row["constant"]].append(curve["label"])
    everywhere = [S[name] for name, labels in inside.items() if len(labels) == len(curves)]
    somewhere = [
        f"{S[name]} on {', '.join(labels)} only" for name, labels in inside.items() if 0 < len(labels) < len(curves)
    ]
    where = f"every one of this run's {len(curves)} curves" if several else "this run's curve"
    if everywhere:
        matches = (
            f"What matches: the paper's {_listed(everywhere)} lie{'s' if len(everywhere) == 1 else ''} inside our "
            f"95 % intervals (primary conventions) on {where}" + "".join(f"; {text}" for text in somewhere) + "."
        )
    elif somewhere:
        matches = f"What matches: the paper's values lie inside our 95 % intervals (primary conventions) for {'; '.join(somewhere)}."
    else:
        matches = (
            f"What matches: none of the paper's {len(inside)} constants lies inside our 95 % intervals on {where}."
        )
    missed = [row for row in curves[0]["rows"] if not row["paper_inside_ci"]]
    on = f" on the curve {detailed}, detailed below" if several else ""
    if missed:
        differs = (
            f"What does not{on}: "
            + "; ".join(
                f"{row['symbol']} = {number(row['estimate'], 4)} [{number(row['ci_low'], 4)}, {number(row['ci_high'], 4)}] "
                f"against the paper's {row['paper']:g}"
                for row in missed
            )
            + "."
        )
    else:
        differs = f"What does not{on}: nothing, every constant the paper gives lies inside our intervals."
    headline = comparison.get("reconciliation")
    if headline:
        best = headline["best"]
        explanation = (
            f"Best explanation found: the reconciliation run `{headline['run']}`, whose best reading, "
            f"**{best['name']}**{_tied_text(best)}, makes {best['count']} of the five constants round to the paper's "
            f"values at μ = {number(best['mu'], 3)}; unexplained: {headline['unexplained']}"
        )
    else:
        scaling = [
            f"{row['symbol']} at μ = {number(row['mu_matching_paper'], 3)}"
            for row in missed
            if np.isfinite(row["mu_matching_paper"])
        ]
        explanation = (
            "Best explanation found: "
            + (
                f"μ, which the paper does not state: ours would equal the paper's {_listed(scaling)}"
                if scaling
                else "none, no constant outside our intervals would reach the paper's value at another μ"
            )
            + " (this run names no reconciliation run, compare.reconciliation)."
        )
    return [matches, differs, explanation]


def comparison_document(comparison: dict) -> list:
    """The comparison (:func:`compare_with_paper`) as a document of :mod:`stickslip.render`."""
    c = comparison["curve"]
    curves = comparison.get("curves") or []
    detailed = (
        f"The run has {len(curves)} curves: this table and the sections after it detail the first in the grid's "
        f"order ({curves[0]['label']}); the section “Every curve” gives the primary estimates of each. "
        if len(curves) > 1
        else ""
    )
    return [
        Heading("Fitted constants: the paper beside this reproduction", 1),
        Paragraph(" ".join(comparison_overview(comparison))),
        Paragraph(
            f"{detailed}Curve: {c['distribution']} forces, {c['fluctuating']} fluctuating, τ = {c['tau']}, "
            f"μ = {c['mu']}, {c['replicas']} replicas × {c['intervals']:,} intervals (burn-in {c['burn_in']}), "
            f"seed {c['seed']}."
        ),
        Table(
            ["constant", "paper", "ours (primary)", "95 % interval", "paper inside?", "μ at which ours = paper"],
            [
                [
                    row["symbol"],
                    f"{row['paper']:g}",
                    number(row["estimate"], 4),
                    f"[{number(row['ci_low'], 4)}, {number(row['ci_high'], 4)}]",
                    "yes" if row["paper_inside_ci"] else "no",
                    number(row["mu_matching_paper"]),
                ]
                for row in comparison["rows"]
                if row["primary"]
            ],
        ),
        *(_every_curve_section(curves) if len(curves) > 1 else []),
        *_conventions_section(comparison),
        *_goodness_section(comparison),
        *_coulomb_limit_section(comparison["coulomb_limit"]),
        *(
            [Heading("Reconciliation with the paper"), *reconciliation_blocks(comparison["reconciliation"])]
            if comparison.get("reconciliation")
            else []
        ),
        Paragraph(
            f"μ at which ours = paper: V'/μ does not depend on μ, so {S['c1']} and {S['slip_length']} (T'_Y fitted) "
            f"scale as μ and {S['c2']} as μ^(2−{S['beta']}); {S['alpha']} and {S['beta']} do not depend on μ. No such "
            f"μ exists for the fixed-yield {S['slip_length']}, whose T'_Y = μs/μ moves with μ."
        ),
        *_precision_section(comparison["precision"]),
    ]


def _every_curve_section(curves: list[dict]) -> list:
    """One row per curve: its primary estimates, and whether the paper's value is inside each interval."""
    names = [row["constant"] for row in curves[0]["rows"]]
    paper = {row["constant"]: row["paper"] for row in curves[0]["rows"]}
    return [
        Heading("Every curve"),
        Table(
            ["curve", *(f"{S[name]} (paper {paper[name]:g})" for name in names)],
            [
                [
                    curve["label"],
                    *(
                        f"{number(row['estimate'], 4)} [{number(row['ci_low'], 4)}, {number(row['ci_high'], 4)}]"
                        + (" ✓" if row["paper_inside_ci"] else "")
                        for row in curve["rows"]
                    ),
                ]
                for curve in curves
            ],
        ),
        Paragraph("✓: the paper's value inside our 95 % interval (primary conventions)."),
    ]


def _conventions_section(comparison: dict) -> list:
    lo, hi = comparison["T_range"]
    return [
        Heading("Every convention"),
        Paragraph(
            "The paper does not say how it fitted. Each constant under each convention; "
            "**moves** marks an estimate outside the primary convention's 95 % interval."
        ),
        Table(
            ["constant", "convention", "estimate", "95 % interval", "points", "moves", "μ at which = paper"],
            [
                [
                    row["symbol"],
                    f"{row['convention']}{' (primary)' if row['primary'] else ''}",
                    number(row["estimate"], 4),
                    f"[{number(row['ci_low'], 4)}, {number(row['ci_high'], 4)}]",
                    str(row["n_points"]),
                    "**moves**" if row["outside_primary_ci"] else "",
                    number(row["mu_matching_paper"]),
                ]
                for row in comparison["rows"]
            ],
        ),
        Heading("Conventions"),
        Paragraph(
            f"All fits use the T' points in [{lo}, {hi}]; {S['slip_length']} is the modified Navier law "
            f"V' = ({S['slip_length']})(T' − T'_Y)/(1 − T') "
            f"(μ2 = μ), with T'_Y fitted (navier-free-yield) or fixed to μs/μ = {number(comparison['T_yield_fixed'], 4)} "
            "(navier-fixed-yield, Jop et al. glass beads, only T' > T'_Y). Intervals: 95 % percentile bootstrap over "
            "replicas (a replica is a whole curve: its T' points share the forces)."
        ),
        Bullets([f"**{name}**: {text}" for name, text in comparison["conventions"].items()]),
    ]


def _goodness_section(comparison: dict) -> list:
    goodness = comparison["goodness"]
    return [
        Heading("Goodness of fit"),
        Paragraph(
            "Every convention judged in its law's data space: eq1 and the Navier laws by (V'_model − V')/SE(V'), "
            "eq2 by (θ'_model − θ')/SE(θ'), on the points the fit used. The T' points of a curve share their forces, "
            "so their errors are correlated and χ² is not χ²-distributed; χ²/dof ≫ 1 still means the law misses "
            "the data by many standard errors. Residual figures: `figures/fig3_residuals`, `figures/fig4_residuals`."
        ),
        Table(
            [
                "law",
                "convention",
                "χ²/dof",
                "points",
                "worst residual / SE",
                "largest relative deviation",
                "rms relative deviation",
            ],
            [
                [
                    g["law"],
                    convention,
                    number(g["chi2_dof"]),
                    str(g["n_points"]),
                    number(g["max_abs_z"], 2),
                    f"{number(100 * g['max_relative_deviation'], 3)} %",
                    f"{number(100 * g['rms_relative_deviation'], 2)} %",
                ]
                for convention, g in goodness.items()
            ],
        ),
        Bullets([f"**{convention}**: {describe_goodness(g)}." for convention, g in goodness.items()]),
    ]


def _coulomb_limit_section(limit: dict) -> list:
    eq1_limit = laws.LAWS["eq1"].limits["T'->1"]
    return [
        Heading("The exact limit T' → 1"),
        Paragraph(
            f"Near T' = 1 the dynamics give ⟨V'⟩(1 − T') → μτσ²/2 = {number(limit['exact'], 4)} "
            f"(σ² = {number(limit['variance'], 4)}, the variance of the node force). Eq1 implies "
            f"{eq1_limit} = {number(limit['alpha_c1'], 4)}, {number(limit['ratio'], 3)} of the exact "
            f"value: honouring the limit at this {S['alpha']} would force {S['c1']} = {number(limit['c1_forced'], 4)} "
            f"(fitted: {number(limit['c1'], 4)})."
        ),
    ]


def _precision_section(p: dict) -> list:
    return [
        Heading("Precision"),
        Bullets(
            [
                f"largest relative standard error of ⟨V'⟩: {p['max_relative_se_velocity']:.2%} "
                f"(at T' = {p['T_at_max_relative_se']:g}), over {p['n_T']} values of T' from {p['T_min']:g} to {p['T_max']:g}",
                f"95 % half-width of {S['alpha']}: {number(p['alpha_half_width'], 2)}; "
                f"of {S['beta']}: {number(p['beta_half_width'], 2)}",
            ]
        ),
    ]


def comparison_markdown(comparison: dict) -> str:
    """The comparison as a Markdown document (tables and the fit conventions)."""
    return render.markdown(comparison_document(comparison))


def comparison_html(comparison: dict) -> str:
    """The comparison as a small standalone HTML page (for the Snakemake report), every value escaped."""
    return render.html(comparison_document(comparison), "Comparison with the paper")


def _tied_text(best: dict) -> str:
    """The words "(tied with N other readings)" when the best reading shares its rank, else nothing."""
    n = len(best.get("tied_with", []))
    return f" (tied with {n} other reading{'s' if n > 1 else ''}, within the bootstrap spread)" if n else ""


def reconciliation_blocks(headline: dict) -> list:
    """Paragraphs naming a reconciliation's best reading (see :func:`stickslip.analysis.reconciliation.headline`)."""
    best = headline["best"]
    return [
        Paragraph(
            f"The reconciliation run `{headline['run']}` tried {headline['n_readings']} readings of the paper's unstated "
            f"method ({headline['dimensions']}). The best, **{best['name']}**{_tied_text(best)}, has {best['count']} "
            "of the five constants "
            f"rounding to the paper's values at μ = {number(best['mu'], 3)} "
            f"(distance {number(best['distance'], 3)} rounding units): {best['matched']}. "
            f"Products: `results/{headline['run']}/reconcile.md` (ranked table, ties, which choices matter, verdicts), "
            "`reconcile.csv`, `reconcile.nc`, "
            f"`figures/reconcile_constants.png`."
        ),
        Paragraph(f"Unexplained: {headline['unexplained']}"),
    ]


def curve_plot_data(ds: xr.Dataset, fits: xr.Dataset) -> list[dict]:
    """Per-curve arrays and primary fit parameters, as the plotting functions take them.

    Parameters
    ----------
    ds : xarray.Dataset
        The run dataset.
    fits : xarray.Dataset
        Its fits (:func:`stickslip.analysis.fits_product.run_fit_dataset`, fits.nc).

    Returns
    -------
    list of dict
        One per curve (:func:`curve_selections` order): ``label``,
        ``parameters``, the pooled ``T``, ``V``, ``V_se``, ``theta``,
        ``theta_se`` (arrays over T'), ``T_range``, the primary parameters
        of ``eq1``, ``eq2`` and ``navier``, those of ``navier_fixed``, and
        ``goodness`` (:func:`stickslip.analysis.fits_product.goodness_from_dataset`).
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
