"""The report of a scan's summary (summary.md, summary.html): the fitted constants along the scan, the goodness of fit, the trends, the scaling with mu, the yield stress and the Coulomb limit, one section per check of :func:`stickslip.analysis.summary.summarize`."""

from __future__ import annotations

import math

import numpy as np

from .. import render
from ..analysis.summary import COULOMB_WINDOW, MU_SCALING_TOLERANCE, selection_label
from ..model.constants import CONSTANTS, SYMBOLS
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


def _trends_section(summary: dict) -> list:
    if not summary["trends"]:
        return []
    return [
        Heading("How each constant moves along each axis"),
        Paragraph(
            "Range of the estimates along one axis with the others held; relative spread = (max − min)/|mean|. "
            "**no** in the last column: the 95 % intervals do not all share a value, so the constant changes "
            "along the axis beyond its uncertainty."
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
                    _yes(t["intervals_overlap"]),
                ]
                for t in summary["trends"]
            ],
        ),
    ]


def _mu_scaling_section(scaling: dict | None) -> list:
    if scaling is None:
        return []
    rows = []
    for group in scaling["groups"]:
        for name, q in group["quantities"].items():
            rows.append(
                [
                    selection_label(group["at"]),
                    CONSTANTS[name].scaled_symbol,
                    *(interval(e, lo, hi) for e, lo, hi in zip(q["scaled"], q["ci_low"], q["ci_high"])),
                    _cell(q["relative_spread"], 3),
                    _yes(q["intervals_overlap"]),
                ]
            )
    mus = scaling["groups"][0]["mu"]
    sym = SYMBOLS
    return [
        Heading("Scaling with μ"),
        Paragraph(
            f"V'/μ does not depend on μ (and a replica's forces do not either), so {sym['alpha']} and {sym['beta']} "
            f"should stay and {sym['c1']}, {sym['slip_length']} (free yield) and {sym['c2']} scale as μ, μ and "
            f"μ^(2−{sym['beta']}). Each constant divided by its power of μ, with its interval ({sym['c2']}'s scaled "
            f"at the point {sym['beta']}). As the identity is exact on "
            "common forces, the check holds when every scaled constant's relative spread along μ is at most "
            f"{MU_SCALING_TOLERANCE:g}."
        ),
        Paragraph(
            f"**Scaling {'holds' if scaling['holds'] else 'FAILS'}**; largest relative spread of a scaled "
            f"constant along μ: {_cell(scaling['max_relative_spread'], 3)}."
        ),
        Table(["at", "scaled constant", *(f"μ = {m:g}" for m in mus), "relative spread", "intervals overlap?"], rows),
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
    """The summary (:func:`stickslip.analysis.summary.summarize`) as a document of :mod:`stickslip.render`."""
    return [
        Heading(f"Scan summary: {summary['run']}", 1),
        *([Paragraph(summary["description"].strip(), plain=True)] if summary["description"] else []),
        Paragraph(
            f"Curves: {len(summary['constants']['curves'])}; scan axes: {', '.join(summary['curve_dims']) or 'none'}."
        ),
        *_constants_section(summary),
        *_goodness_section(summary),
        *_trends_section(summary),
        *_mu_scaling_section(summary["mu_scaling"]),
        *_yield_section(summary["yield"]),
        *_coulomb_section(summary["coulomb_limit"]),
    ]


def summary_markdown(summary: dict) -> str:
    """The summary as a Markdown document."""
    return render.markdown(summary_document(summary))


def summary_html(summary: dict) -> str:
    """The summary as a small standalone HTML page (for the Snakemake report), every value escaped."""
    return render.html(summary_document(summary), "Scan summary")
