"""The report of a scan's summary (summary.md, summary.html): the fitted constants along the scan, the goodness of fit, the trends, the scaling with mu, the yield stress and the Coulomb limit, one section per check of :func:`stickslip.analysis.checks.summary.summarize`."""

from __future__ import annotations

import math

import numpy as np

from .. import render
from ..analysis.checks.summary import COULOMB_WINDOW, MU_SCALING, MU_SCALING_TOLERANCE, selection_label
from ..model.constants import SYMBOLS
from ..render import Heading, Paragraph, Table, interval, number

#: The primary convention of each law, whose goodness of fit the summary reports.
GOODNESS_CONVENTIONS = ("velocity-weighted", "temperature-weighted", "navier-free-yield", "navier-fixed-yield")


def _cell(x, digits: int = 4) -> str:
    """A number in a summary table (4 significant digits unless said)."""
    return number(x, digits)


def _goodness_cell(goodness) -> str:
    chi2_dof = goodness["chi2_dof"] if goodness else math.nan
    if not np.isfinite(chi2_dof):
        return "–"
    return f"{_cell(chi2_dof, 3)} ({_cell(100 * goodness['max_relative_deviation'], 3)} %)"


def _yes(flag) -> str:
    return "–" if flag is None else ("yes" if flag else "**no**")


def _curve_cells(curve: dict, dims: list[str]) -> list[str]:
    """The first cells of a per-curve row: its coordinates, or its label when the run has one curve."""
    return [*(str(curve["selection"][d]) for d in dims), *([] if dims else [curve["label"]])]


def _constants_section(summary: dict) -> list:
    names = summary["constants"]["names"]
    conventions = summary["constants"]["conventions"]
    dims = summary["curve_dims"]
    return [
        Heading("Fitted constants along the scan"),
        Paragraph(
            "Primary estimate of each constant with its 95 % replica-bootstrap interval, one row per curve. "
            "Conventions: "
            + "; ".join(f"{SYMBOLS[n]}: {conventions[n]}" for n in names)
            + f". {SYMBOLS['T_yield']} is the yield stress of the free-yield Navier fit."
        ),
        Table(
            [*(dims or ["curve"]), *(SYMBOLS[n] for n in names)],
            [
                [
                    *_curve_cells(c, dims),
                    *(interval(*(c["values"][n][k] for k in ("estimate", "ci_low", "ci_high"))) for n in names),
                ]
                for c in summary["constants"]["curves"]
            ],
        ),
    ]


def _navier_section(summary: dict) -> list:
    """The paper's Navier constant k of each curve, with the slip length a solver needs and why k means little."""
    curves = [c for c in summary["constants"]["curves"] if c.get("navier", {}).get("navier-free-yield")]
    if not curves:
        return []
    dims = summary["curve_dims"]
    k = SYMBOLS["slip_length"]
    I0 = curves[0]["navier"]["I0"]
    n_subgrids = curves[0]["navier"]["n_subgrids"]
    rows = []
    for c in curves:
        free = c["navier"]["navier-free-yield"]
        rows.append(
            [
                *_curve_cells(c, dims),
                interval(free["k"], free["ci_low"], free["ci_high"]),
                interval(free["lambda_over_d"], free["lambda_over_d_ci_low"], free["lambda_over_d_ci_high"]),
                render.magnitude(free["chi2_dof"]),
                f"{_cell(free['subgrid_min'], 3)} to {_cell(free['subgrid_max'], 3)}",
                (
                    f"yes, {_cell(100 * free['other_minimum_fraction'], 2)} % of resamples elsewhere"
                    if free["multimodal"]
                    else "no"
                ),
            ]
        )
    return [
        Heading(f"The paper's Navier constant {k}"),
        Paragraph(
            f"{k} is the constant the paper calls λ/d: its V'(T') for Navier slip under μ(I) has no I0, and its "
            "force-based I is √(π/6) times the pressure-based I of μ(I) at ⟨P⟩ = σ_n d², so "
            f"{k} = λ I0 √(π/6)/d, and the slip length a solver imposes with V = λ γ̇ is λ/d = {k}/(I0 √(π/6)) "
            f"(I0 = {_cell(I0)}, fit.I0; wall area d² per wall particle). Neither means much where the Navier law misses the data by χ²/dof ≫ 1, "
            f"and {k} then depends on the T' grid: the next-to-last column is {k} refitted on {n_subgrids} "
            "sub-grids of each curve's T' (every 2nd, 3rd and 4th point). Multimodal: another local minimum of "
            "the free-yield fit holds at least 2.5 % of the bootstrap resamples, enough to move an end of the 95 % "
            "interval."
        ),
        Table(
            [
                *(dims or ["curve"]),
                f"{k} (free yield)",
                f"λ/d = {k}/(I0 √(π/6))",
                "χ²/dof",
                f"{k} on sub-grids of T'",
                "multimodal?",
            ],
            rows,
        ),
    ]


def _goodness_section(summary: dict) -> list:
    curves = summary["constants"]["curves"]
    dims = summary["curve_dims"]
    conventions = [c for c in GOODNESS_CONVENTIONS if any(c in curve.get("goodness", {}) for curve in curves)]
    if not conventions:
        return []
    return [
        Heading("Goodness of fit"),
        Paragraph(
            "χ²/dof of each law in its data space (residual/SE; eq1 and the Navier laws in ⟨V'⟩, eq2 in θ'), "
            "and in brackets the largest relative deviation from a fitted point. The T' points of a curve share "
            "their forces, so χ² is not χ²-distributed; χ²/dof ≫ 1 with a deviation of a few per cent means "
            "a law that fails statistically but fits within those per cent."
        ),
        Table(
            [*(dims or ["curve"]), *conventions],
            [
                [*_curve_cells(c, dims), *(_goodness_cell(c.get("goodness", {}).get(conv)) for conv in conventions)]
                for c in curves
            ],
        ),
    ]


def trend_verdict(t: dict, scaling: dict | None) -> str:
    """The trend table's last cell: within intervals, or, along μ or τ, the exact scaling's verdict."""
    power = MU_SCALING.get(t["constant"])
    if scaling is not None and t["axis"] in scaling["axes"] and power not in (None, 0):
        return f"moves as μτ predicts ({'holds' if scaling['holds'] else '**fails**'})"
    return _yes(t["intervals_overlap"])


def _trends_section(summary: dict) -> list:
    if not summary["trends"]:
        return []
    return [
        Heading("How each constant moves along each axis"),
        Paragraph(
            "Range of the estimates along one axis with the others held; relative spread = (max − min)/|mean|. "
            "**no** in the last column: the 95 % intervals do not all share a value, so the constant changes "
            "along the axis beyond its uncertainty. Along μ and τ the constants that scale must change: there the "
            "column says whether they change as the exact scaling predicts (section “Scaling with μ and τ”)."
        ),
        Table(
            ["axis", "at", "constant", "min", "max", "relative spread", "constant within intervals?"],
            [
                [
                    t["axis"],
                    selection_label(t["at"]),
                    SYMBOLS[t["constant"]],
                    _cell(t["min"]),
                    _cell(t["max"]),
                    _cell(t["relative_spread"], 3),
                    trend_verdict(t, summary.get("mu_scaling")),
                ]
                for t in summary["trends"]
            ],
        ),
    ]


def _power_text(scaling: str) -> str:
    """A constant's power of μτ in words: "stays", "∝ μτ", "∝ (μτ)^(2−β)"."""
    if scaling == "mu^0":
        return "stays"
    if scaling == "mu^1":
        return "∝ μτ"
    return f"∝ (μτ)^(2−{SYMBOLS['beta']})"


def _curve_of_group(group: dict, i: int) -> str:
    parts = [f"μ = {group['mu'][i]:g}"] if group["mu"] is not None else []
    parts += [f"τ = {group['tau'][i]:g}"] if group["tau"] is not None else []
    return ", ".join(parts)


def scaling_section(scaling: dict | None) -> list:
    if scaling is None:
        return []
    rows = []
    for group in scaling["groups"]:
        for name, q in group["quantities"].items():
            rows.append(
                [
                    selection_label(group["at"]),
                    f"{SYMBOLS[name]} {_power_text(q['scaling'])}",
                    *(interval(e, lo, hi) for e, lo, hi in zip(q["scaled"], q["ci_low"], q["ci_high"])),
                    _cell(q["relative_spread"], 3),
                    "yes" if all(q["predicted_inside"]) else "**no**",
                ]
            )
    first = scaling["groups"][0]
    sym = SYMBOLS
    varied = " and ".join({"mu": "μ", "tau": "τ"}[a] for a in scaling["axes"])
    return [
        Heading("Scaling with μ and τ"),
        Paragraph(
            "The scaling is exact. Substituting s = t'/τ in dV'/dt' = αμ(T' − P'(t')) gives dV'/ds = αμτ(T' − P'(s)), "
            "with the force nodes one unit of s apart and a replica's forces independent of μ and τ: "
            "V'(T'; μ, τ) = μτ G(T') and θ' = (μτ)² H(T'), for every force distribution. Then "
            f"{sym['alpha']}, {sym['beta']} and {sym['T_yield']} (free yield) stay, {sym['c1']} and "
            f"{sym['slip_length']} scale as μτ, and {sym['c2']} as (μτ)^(2−{sym['beta']}) "
            f"(θ' = {sym['c2']} V'^{sym['beta']} with both sides rescaled). This scan varies {varied}: along it the "
            "constants change, as they must, and the question is whether they change as predicted."
        ),
        Paragraph(
            f"**Scaling {'holds' if scaling['holds'] else 'FAILS'}**: each constant divided by its power of μτ "
            f"({sym['c2']} with the curve's point {sym['beta']}) is the same on every curve to a relative "
            f"{_cell(scaling['max_relative_spread'], 3)} at most (the check: {MU_SCALING_TOLERANCE:g}; the identity "
            "is exact on common forces, what is left is the fits' convergence). Last column: the first curve's "
            "constant moved by the scaling to every other curve lies inside that curve's own 95 % interval."
        ),
        Table(
            [
                "at",
                "constant, divided by its power of μτ",
                *(_curve_of_group(first, i) for i in range(len(first["mu_tau"]))),
                "relative spread",
                "predicted inside every interval?",
            ],
            rows,
        ),
    ]


def _yield_section(yields: list | None) -> list:
    if yields is None:
        return []
    rows = []
    for r in yields:
        measured_index = r["T"].index(r["measured_yield"]) if r["measured_yield"] is not None else None
        expected = r["expected_triggers"][measured_index] if measured_index is not None else None
        rows.append(
            [
                r["label"],
                f"[{_cell(r['support'][0])}, {_cell(r['support'][1])}]",
                _cell(r["predicted_yield"]),
                _cell(r["measured_yield"]),
                _cell(r["first_sliding"]),
                r["verdict"] if r["verdict"] != "disagrees" else "**disagrees**",
                _yes(r["stuck_below_prediction"]),
                _cell(expected, 3),
            ]
        )
    return [
        Heading("Yield stress from a cut-off"),
        Paragraph(
            "A stuck particle restarts only when a force node has P' < T' (P fluctuating) or X > 1/T' "
            "(T fluctuating, T'(t) = T' X): the force is linear between nodes. A lower cut-off of P' (or an "
            "upper one of X) therefore gives V' = 0 exactly for T' below the predicted yield (support in final "
            "units). Measured yield: the largest T' of the grid at which no replica slid at all; first sliding: "
            "the next T' that slid. The prediction agrees when it lies between the two; a pseudo-yield is a "
            "measured yield above the prediction where the sample held hardly any node able to start a slide."
        ),
        Paragraph(
            "Expected trigger nodes: how many nodes able to start a slide the averaged intervals of all "
            "replicas should hold at the measured yield; far below 1, the particle stays stuck by chance of "
            "the finite sample (a pseudo-yield from the fast-decaying tail), not because of a cut-off."
        ),
        Table(
            [
                "curve",
                "support of the node force",
                "predicted yield T'",
                "measured yield T'",
                "first sliding T'",
                "verdict",
                "V' = 0 below prediction?",
                "expected trigger nodes at the measured yield",
            ],
            rows,
        ),
    ]


def _coulomb_section(coulomb: list | None) -> list:
    if coulomb is None:
        return []
    window = coulomb[0]["extrapolated"]["window"] if coulomb else COULOMB_WINDOW
    table = Table(
        [
            "curve",
            "σ²",
            "limit μτσ²/2",
            "T' max",
            "⟨V'⟩(1 − T') at T' max",
            "deviation",
            "extrapolated to T' = 1",
            "limit inside?",
        ],
        [
            [
                c["label"],
                _cell(c["variance"]),
                _cell(c["limit"]),
                _cell(c["T_max"]),
                f"{_cell(c['product_at_T_max'])} ± {_cell(c['product_se_at_T_max'], 2)}",
                f"{c['relative_deviation_at_T_max']:+.2%}",
                interval(*(c["extrapolated"][k] for k in ("estimate", "ci_low", "ci_high"))),
                _yes(c["limit_inside_ci"]),
            ]
            for c in coulomb
        ],
    )
    return [
        Heading("Coulomb limit"),
        Paragraph(
            "For T' → 1, ⟨V'⟩(1 − T') → μτσ²/2 (a reflected random walk; σ² the variance of the node force). "
            f"Extrapolated: a straight line in 1 − T' through the points with 1 − T' ≤ {window:g}, fitted per "
            "replica, its intercept with a 95 % interval from the replicas' spread."
        ),
        *([table] if coulomb else []),
    ]


def summary_document(summary: dict) -> list:
    """The summary (:func:`stickslip.analysis.checks.summary.summarize`) as a document of :mod:`stickslip.render`."""
    return [
        Heading(f"Scan summary: {summary['run']}", 1),
        *([Paragraph(summary["description"].strip(), plain=True)] if summary["description"] else []),
        Paragraph(
            f"Curves: {len(summary['constants']['curves'])}; scan axes: {', '.join(summary['curve_dims']) or 'none'}."
        ),
        *_constants_section(summary),
        *_navier_section(summary),
        *_goodness_section(summary),
        *_trends_section(summary),
        *scaling_section(summary["mu_scaling"]),
        *_yield_section(summary["yield"]),
        *_coulomb_section(summary["coulomb_limit"]),
    ]


def summary_markdown(summary: dict) -> str:
    """The summary as a Markdown document."""
    return render.markdown(summary_document(summary))


def summary_html(summary: dict) -> str:
    """The summary as a small standalone HTML page (for the Snakemake report), every value escaped."""
    return render.html(summary_document(summary), "Scan summary")
