"""The report of the comparison with the paper (comparison.md, comparison.html): the overview in three plain sentences, the tables of every convention, the goodness of fit, the exact limit T' -> 1 and the precision, from :func:`stickslip.analysis.comparison.paper.compare_with_paper`."""

from __future__ import annotations

import numpy as np

from .. import render
from ..analysis.comparison.paper import CLOSE
from ..model import laws
from ..model.constants import CONSTANTS
from ..render import Bullets, Heading, Paragraph, Table, magnitude, number, signed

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


def percent(fraction: float) -> str:
    """A signed relative deviation in per cent, two significant digits below 10 % (``"+6.3 %"``, ``"−57 %"``)."""
    if not np.isfinite(fraction):
        return "–"
    value = 100 * fraction
    text = f"{value:+.1f}" if abs(value) < 10 else f"{value:+.0f}"
    return text.replace("-", "−") + " %"


def _deviation(row: dict, navier: dict | None = None) -> str:
    """One constant against the paper: "α +6.3 % (0.2976 ± 0.0012 SE against 0.28, 15 SE)"."""
    symbol = row["symbol"]
    if row["constant"] == "slip_length":
        symbol = f"{symbol} (the paper's λ/d)"
    se = f" ± {number(row['se'], 2)} SE" if np.isfinite(row.get("se", np.nan)) else ""
    away = (
        f", {number(abs(row['deviation_in_se']), 2)} SE away" if np.isfinite(row.get("deviation_in_se", np.nan)) else ""
    )
    text = f"{symbol} {percent(row['relative_deviation'])} ({number(row['estimate'], 4)}{se} against {row['paper']:g}{away}"
    free = (navier or {}).get("navier-free-yield")
    if row["constant"] == "slip_length" and free and row["convention"] == "navier-free-yield":
        text += f", from a law that misses the data by χ²/dof = {magnitude(free['chi2_dof'])}"
    return text + ")"


def comparison_overview(comparison: dict) -> list[str]:
    """Three sentences a referee would write: what reproduces and by how much, what does not, the best explanation.

    On the detailed (first) curve, each compared constant's primary estimate
    against the paper's value, in per cent and in standard errors (the
    bootstrap's). A constant *reproduces* when the paper's value is inside
    our 95 % interval or within :data:`stickslip.analysis.comparison.paper.CLOSE`
    of ours. The explanation is the reconciliation's best reading in words
    when the run names one, else the μ at which each constant that scales
    with μ would equal the paper's. A run of several curves adds a fourth
    sentence: where the paper's values lie inside our intervals, curve by
    curve.
    """
    curves = comparison.get("curves") or [{"label": "", "rows": [r for r in comparison["rows"] if r["primary"]]}]
    several = len(curves) > 1
    detailed = curves[0]["label"]
    rows = [r for r in comparison["rows"] if r["primary"]]
    navier = comparison.get("navier")
    on = f" on the curve {detailed}, detailed below" if several else ""
    good = [r for r in rows if r["close"] or r["paper_inside_ci"]]
    bad = [r for r in rows if not (r["close"] or r["paper_inside_ci"])]
    if good:
        inside = [r["symbol"] for r in good if r["paper_inside_ci"]]
        precision = (
            f"; the paper's {_listed(inside)} inside our 95 % intervals"
            if inside
            else ", though not within our statistical precision: the paper's values lie outside our 95 % intervals"
        )
        reproduces = (
            f"What reproduces{on}: {_listed([_deviation(r, navier) for r in good])}, "
            f"within {100 * CLOSE:g} % of the paper's values{precision}."
        )
    else:
        reproduces = (
            f"What reproduces{on}: none of the paper's {len(rows)} constants comes within {100 * CLOSE:g} % of ours."
        )
    if bad:
        differs = f"What does not: {_listed([_deviation(r, navier) for r in bad])}."
    else:
        differs = "What does not: nothing, every constant the paper gives is within reach of ours."
    headline = comparison.get("reconciliation")
    if headline:
        best = headline["best"]
        words = best.get("words") or best["name"]
        explanation = (
            f"Best explanation found: μ = {number(best['mu'], 3)}, which the paper does not state, with {words} "
            f"(the best reading of the reconciliation run `{headline['run']}`, **{best['name']}**{_tied_text(best)}): "
            f"{best['count']} of the five constants then round to the paper's values; "
            f"unexplained: {headline['unexplained']}"
        )
    else:
        missed = [row for row in rows if not row["paper_inside_ci"]]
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
    sentences = [reproduces, differs, explanation]
    if several:
        sentences.append(_inside_on_every_curve(curves))
    return sentences


def _inside_on_every_curve(curves: list[dict]) -> str:
    """Where the paper's values lie inside our 95 % intervals, curve by curve."""
    inside = {row["constant"]: [] for row in curves[0]["rows"]}
    symbols = {row["constant"]: row["symbol"] for row in curves[0]["rows"]}
    for curve in curves:
        for row in curve["rows"]:
            if row["paper_inside_ci"]:
                inside[row["constant"]].append(curve["label"])
    everywhere = [symbols[name] for name, labels in inside.items() if len(labels) == len(curves)]
    somewhere = [
        f"{symbols[name]} on {', '.join(labels)} only"
        for name, labels in inside.items()
        if 0 < len(labels) < len(curves)
    ]
    where = f"every one of this run's {len(curves)} curves"
    if everywhere:
        return (
            f"Inside our 95 % intervals: the paper's {_listed(everywhere)} on {where}"
            + "".join(f"; {text}" for text in somewhere)
            + "."
        )
    if somewhere:
        return f"Inside our 95 % intervals: {'; '.join(somewhere)}."
    return f"Inside our 95 % intervals: none of the paper's {len(inside)} constants, on {where}."


def navier_paragraph(navier: dict) -> str:
    """What the paper's Navier constant k means: the slip length a solver needs, and why k itself means little."""
    free, fixed = navier.get("navier-free-yield"), navier.get("navier-fixed-yield")
    if not free:
        return ""
    text = (
        f"{S['slip_length']} = {number(free['k'], 4)} [{number(free['ci_low'], 4)}, {number(free['ci_high'], 4)}] is "
        "the paper's Navier constant, the one it calls λ/d: its V'(T') for Navier slip under μ(I) has no I0, and "
        "its I is force-based, √(π/6) times Jop et al.'s pressure-based one at ⟨P⟩ = σ_n d², so "
        f"{S['slip_length']} = λ I0 √(π/6)/d. The slip length a solver imposes with Navier slip V = λ γ̇ is "
        f"λ/d = {S['slip_length']}/(I0 √(π/6)) = {number(free['lambda_over_d'], 4)} "
        f"[{number(free['lambda_over_d_ci_low'], 4)}, {number(free['lambda_over_d_ci_high'], 4)}], with "
        f"I0 = {number(navier['I0'], 4)} (fit.I0; Jop et al.'s glass beads by default) and a wall area d² per "
        "wall particle. Neither means much: the "
        f"Navier law misses the data by χ²/dof = {magnitude(free['chi2_dof'])}"
    )
    if navier.get("n_subgrids") and np.isfinite(free["subgrid_min"]):
        text += (
            f", and {S['slip_length']} depends on the T' grid: it takes {number(free['subgrid_min'], 3)} to "
            f"{number(free['subgrid_max'], 3)} refitted on {navier['n_subgrids']} sub-grids of this curve's T' "
            "(every 2nd, 3rd and 4th point)"
        )
    if free["minima"]:
        shares = ", ".join(
            f"{number(m['k'], 4)} ({number(100 * m['fraction'], 2)} % of the resamples)" for m in free["minima"]
        )
        state = (
            f"multimodal: {number(100 * free['other_minimum_fraction'], 2)} % of the bootstrap resamples fall in "
            "another minimum than the estimate's (2.5 % or more: enough to move an end of the 95 % interval)"
            if free["multimodal"]
            else "not multimodal: fewer than 2.5 % of the bootstrap resamples fall in another minimum"
        )
        text += f". The free-yield fit has {len(free['minima'])} local minima, at {S['slip_length']} = {shares}: it is {state}"
    text += "."
    if fixed and np.isfinite(fixed["k"]):
        text += (
            f" With T'_Y fixed to μs/μ, as μ(I) itself implies: {S['slip_length']} = {number(fixed['k'], 4)}, "
            f"λ/d = {number(fixed['lambda_over_d'], 4)} (χ²/dof = {magnitude(fixed['chi2_dof'])})."
        )
    return text


def comparison_document(comparison: dict) -> list:
    """The comparison (:func:`stickslip.analysis.comparison.paper.compare_with_paper`) as a document of :mod:`stickslip.render`."""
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
            [
                "constant",
                "paper",
                "ours (primary)",
                "95 % interval",
                "ours − paper",
                "paper inside?",
                "μ at which ours = paper",
            ],
            [
                [
                    row["symbol"],
                    f"{row['paper']:g}",
                    number(row["estimate"], 4),
                    f"[{number(row['ci_low'], 4)}, {number(row['ci_high'], 4)}]",
                    f"{percent(row['relative_deviation'])}, {signed(row['deviation_in_se'])} SE",
                    "yes" if row["paper_inside_ci"] else "no",
                    number(row["mu_matching_paper"]),
                ]
                for row in comparison["rows"]
                if row["primary"]
            ],
        ),
        *([Paragraph(navier_paragraph(comparison["navier"]))] if comparison.get("navier") else []),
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
    """Paragraphs naming a reconciliation's best reading (see :func:`stickslip.analysis.reconciliation.verdicts.headline`)."""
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
