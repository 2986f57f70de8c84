"""From a run dataset to fitted constants, the comparison with the paper, and scan summaries.

A run dataset (:func:`stickslip.datasets.combine_points`) holds one or more
*curves*: every combination of its dimensions other than ``T`` and
``replica``. Each curve is fitted on its own (:func:`stickslip.fitting.fit_all`).
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pandas as pd
import xarray as xr

from . import fitting, laws

#: Constants compared with the paper, in the order of its text.
COMPARED = ("alpha", "beta", "c1", "c2", "slip_length")

SYMBOLS = {"alpha": "α", "beta": "β", "c1": "c1", "c2": "c2", "slip_length": "λ/d", "T_yield": "T'_Y"}


def curve_dims(ds: xr.Dataset) -> list[str]:
    """Dimensions of the per-replica variables other than T and replica."""
    return [d for d in ds["velocity_mean"].dims if d not in ("T", "replica")]


def curves(ds: xr.Dataset) -> list[dict]:
    """Every curve of a run as {dimension: coordinate value} (empty dict for a single curve)."""
    dims = curve_dims(ds)
    values = [ds[d].values.tolist() for d in dims]
    return [dict(zip(dims, combo)) for combo in itertools.product(*values)]


def curve_parameters(ds: xr.Dataset, selection: dict) -> dict:
    """Every axis value of a curve (scalar coordinates included), JSON-serialisable."""
    out = {}
    for name in ("distribution", "fluctuating", "tau", "mu", "intervals", "burn_in", "replicas", "seed"):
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


def fit_run(ds: xr.Dataset, fit_settings: dict) -> dict:
    """Fit every curve of a run.

    Parameters
    ----------
    ds : xarray.Dataset
        Run dataset.
    fit_settings : dict
        The run's ``fit`` config section (T_min, T_max, bootstrap, seed, mu_s).

    Returns
    -------
    dict
        ``{"settings": ..., "curves": [{"selection", "parameters", "label", "result"}]}``
        with ``result`` as returned by :func:`stickslip.fitting.fit_all`.
    """
    out = []
    mu_s = mu_s_of(fit_settings)
    for selection in curves(ds):
        sub = curve_data(ds, selection)
        parameters = curve_parameters(ds, selection)
        result = fitting.fit_all(
            sub["T"].values,
            sub["velocity_mean"].values,
            sub["velocity_square_mean"].values,
            T_yield_fixed=mu_s / parameters["mu"],
            T_range=(fit_settings["T_min"], fit_settings["T_max"]),
            n_boot=fit_settings["bootstrap"],
            seed=fit_settings["seed"],
        )
        out.append({"selection": selection, "parameters": parameters, "label": curve_label(selection), "result": result})
    return {"settings": dict(fit_settings), "curves": out}


def fits_dataset(fits: dict, ds: xr.Dataset) -> xr.Dataset:
    """The fits of every curve on the run's curve dimensions plus (constant, convention)."""
    dims = curve_dims(ds)
    parts = [fitting.fits_to_dataset(curve["result"]) for curve in fits["curves"]]
    if not dims:
        out = parts[0]
    else:
        index = pd.MultiIndex.from_tuples([tuple(c["selection"][d] for d in dims) for c in fits["curves"]], names=dims)
        out = xr.concat(parts, dim="curve").assign_coords(xr.Coordinates.from_pandas_multiindex(index, "curve"))
        out = out.unstack("curve")
        for d in dims:
            out[d].attrs = ds[d].attrs
    out.attrs.update(run=ds.attrs.get("run", ""), fit_settings=json.dumps(fits["settings"], sort_keys=True))
    return out


def as_float(x) -> float:
    """A float from a fit entry (JSON writes NaN as null)."""
    return math.nan if x is None else float(x)


def _mu_matching(name: str, estimate: float, beta: float, mu: float) -> float:
    """mu at which this constant would equal the paper's value, from its scaling with mu.

    V'/mu does not depend on mu, so c1 and lambda/d (with T'_Y fitted) scale
    as mu, and theta'/mu^2 neither, so c2 scales as mu^(2 - beta).
    """
    paper = laws.PAPER_CONSTANTS[name]
    if not (np.isfinite(estimate) and estimate > 0):
        return math.nan
    if name in ("c1", "slip_length"):
        return mu * paper / estimate
    if name == "c2":
        return mu * (paper / estimate) ** (1.0 / (2.0 - beta))
    return math.nan


def compare_with_paper(fits: dict, ds: xr.Dataset) -> dict:
    """Paper values beside ours for the first curve of a run (the paper's setup).

    Returns
    -------
    dict
        ``rows``: one per (constant, convention) with the paper's value, our
        estimate and 95 % interval, whether the paper's value is inside it,
        whether this convention is the primary one, whether it moves outside
        the primary interval, and the matching mu; ``precision``: the run's
        worst relative standard error of <V'> and the interval half-widths of
        alpha and beta; ``curve``: the curve's parameters.
    """
    curve = fits["curves"][0]
    constants = curve["result"]["constants"]
    mu = curve["parameters"]["mu"]
    beta = as_float(constants["beta"]["estimate"])
    rows = []
    for name in COMPARED:
        entry = {k: as_float(v) if k in ("estimate", "ci_low", "ci_high") else v for k, v in constants[name].items()}
        for convention, sub in entry["conventions"].items():
            sub = {k: as_float(v) if k in ("estimate", "ci_low", "ci_high") else v for k, v in sub.items()}
            primary = convention == entry["convention"]
            if name == "slip_length" and convention == "navier-fixed-yield":
                matching = math.nan  # T'_Y = mu_s/mu moves with mu: no scaling law
            else:
                matching = _mu_matching(name, sub["estimate"], beta, mu)
            rows.append(
                {
                    "constant": name,
                    "symbol": SYMBOLS[name],
                    "convention": convention,
                    "primary": primary,
                    "paper": laws.PAPER_CONSTANTS[name],
                    "estimate": sub["estimate"],
                    "ci_low": sub["ci_low"],
                    "ci_high": sub["ci_high"],
                    "paper_inside_ci": bool(sub["ci_low"] <= laws.PAPER_CONSTANTS[name] <= sub["ci_high"]),
                    "outside_primary_ci": bool(
                        not primary and not (entry["ci_low"] <= sub["estimate"] <= entry["ci_high"])
                    ),
                    "n_points": sub["n_points"],
                    "mu_matching_paper": matching,
                }
            )
    sub = curve_data(ds, curve["selection"])
    relative_se = (sub["velocity_mean_se"] / sub["velocity_mean_pooled"]).values
    half = {n: (as_float(constants[n]["ci_high"]) - as_float(constants[n]["ci_low"])) / 2 for n in ("alpha", "beta")}
    return {
        "curve": curve["parameters"],
        "T_yield_fixed": curve["result"]["settings"]["T_yield_fixed"],
        "T_range": curve["result"]["settings"]["T_range"],
        "conventions": curve["result"]["conventions"],
        "rows": rows,
        "precision": {
            "max_relative_se_velocity": float(np.nanmax(relative_se)),
            "T_at_max_relative_se": float(sub["T"].values[np.nanargmax(relative_se)]),
            "alpha_half_width": half["alpha"],
            "beta_half_width": half["beta"],
            "n_T": int(sub.sizes["T"]),
            "T_min": float(sub["T"].min()),
            "T_max": float(sub["T"].max()),
            "replicas": int(sub.sizes["replica"]),
            "intervals": int(curve["parameters"]["intervals"]),
        },
    }


def format_number(x, digits: int = 3) -> str:
    """x to ``digits`` significant digits for a table; "–" for a missing value."""
    if x is None or np.isnan(x):
        return "–"
    return ("∞" if x > 0 else "−∞") if np.isinf(x) else f"{x:.{digits}g}"


def comparison_markdown(comparison: dict) -> str:
    """The comparison as a Markdown document (tables and the fit conventions)."""
    c = comparison["curve"]
    p = comparison["precision"]
    lines = [
        "# Fitted constants: the paper beside this reproduction",
        "",
        f"Curve: {c['distribution']} forces, {c['fluctuating']} fluctuating, τ = {c['tau']}, μ = {c['mu']}, "
        f"{c['replicas']} replicas × {c['intervals']:,} intervals (burn-in {c['burn_in']}), seed {c['seed']}.",
        "",
        "| constant | paper | ours (primary) | 95 % interval | paper inside? | μ at which ours = paper |",
        "|---|---|---|---|---|---|",
    ]
    for row in (r for r in comparison["rows"] if r["primary"]):
        lines.append(
            f"| {row['symbol']} | {row['paper']:g} | {format_number(row['estimate'], 4)} | "
            f"[{format_number(row['ci_low'], 4)}, {format_number(row['ci_high'], 4)}] | {'yes' if row['paper_inside_ci'] else 'no'} | "
            f"{format_number(row['mu_matching_paper'])} |"
        )
    lines += [
        "",
        "## Every convention",
        "",
        "The paper does not say how it fitted. Each constant under each convention; "
        "**moves** marks an estimate outside the primary convention's 95 % interval.",
        "",
        "| constant | convention | estimate | 95 % interval | points | moves | μ at which = paper |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in comparison["rows"]:
        lines.append(
            f"| {row['symbol']} | {row['convention']}{' (primary)' if row['primary'] else ''} | {format_number(row['estimate'], 4)} | "
            f"[{format_number(row['ci_low'], 4)}, {format_number(row['ci_high'], 4)}] | {row['n_points']} | "
            f"{'**moves**' if row['outside_primary_ci'] else ''} | {format_number(row['mu_matching_paper'])} |"
        )
    lo, hi = comparison["T_range"]
    lines += [
        "",
        "## Conventions",
        "",
        f"All fits use the T' points in [{lo}, {hi}]; λ/d is the modified Navier law V' = (λ/d)(T' − T'_Y)/(1 − T') "
        f"(μ2 = μ), with T'_Y fitted (navier-free-yield) or fixed to μs/μ = {format_number(comparison['T_yield_fixed'], 4)} "
        "(navier-fixed-yield, Jop et al. glass beads, only T' > T'_Y). Intervals: 95 % percentile bootstrap over "
        "replicas (a replica is a whole curve: its T' points share the forces).",
        "",
    ]
    lines += [f"- **{name}**: {text}" for name, text in comparison["conventions"].items()]
    lines += [
        "",
        "μ at which ours = paper: V'/μ does not depend on μ, so c1 and λ/d (T'_Y fitted) scale as μ and c2 as μ^(2−β); "
        "α and β do not depend on μ. No such μ exists for the fixed-yield λ/d, whose T'_Y = μs/μ moves with μ.",
        "",
        "## Precision",
        "",
        f"- largest relative standard error of ⟨V'⟩: {p['max_relative_se_velocity']:.2%} (at T' = {p['T_at_max_relative_se']:g}), "
        f"over {p['n_T']} values of T' from {p['T_min']:g} to {p['T_max']:g}",
        f"- 95 % half-width of α: {format_number(p['alpha_half_width'], 2)}; of β: {format_number(p['beta_half_width'], 2)}",
        "",
    ]
    return "\n".join(lines)


def comparison_html(comparison: dict) -> str:
    """The primary-convention table as a small standalone HTML page (for the Snakemake report)."""
    rows = "".join(
        f"<tr><td>{r['symbol']}</td><td>{r['convention']}</td><td>{r['paper']:g}</td><td>{format_number(r['estimate'], 4)}</td>"
        f"<td>[{format_number(r['ci_low'], 4)}, {format_number(r['ci_high'], 4)}]</td><td>{'yes' if r['paper_inside_ci'] else 'no'}</td>"
        f"<td>{format_number(r['mu_matching_paper'])}</td></tr>"
        for r in comparison["rows"]
    )
    return (
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>Comparison with the paper</title>"
        "<style>table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 6px}</style></head><body>"
        f"<p>μ = {comparison['curve']['mu']}, {comparison['curve']['distribution']} forces.</p>"
        "<table><tr><th>constant</th><th>convention</th><th>paper</th><th>ours</th><th>95 % interval</th>"
        f"<th>paper inside?</th><th>μ at which ours = paper</th></tr>{rows}</table></body></html>\n"
    )


def plot_curves(ds: xr.Dataset, fits: dict) -> list[dict]:
    """Per-curve arrays and primary fit parameters, as the plotting functions take them."""
    out = []
    for curve in fits["curves"]:
        sub = curve_data(ds, curve["selection"])
        constants = curve["result"]["constants"]
        value = {name: as_float(constants[name]["estimate"]) for name in constants}
        out.append(
            {
                "label": curve["label"],
                "parameters": curve["parameters"],
                "T": sub["T"].values,
                "V": sub["velocity_mean_pooled"].values,
                "V_se": sub["velocity_mean_se"].values,
                "theta": sub["temperature_pooled"].values,
                "theta_se": sub["temperature_se"].values,
                "eq1": {"alpha": value["alpha"], "c1": value["c1"]},
                "eq2": {"c2": value["c2"], "beta": value["beta"]},
                "navier": {"slip_length": value["slip_length"], "T_yield": value["T_yield"]},
            }
        )
    return out
