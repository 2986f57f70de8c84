"""The report of the limit checks (limits.md): the predicted exponents and yield, the local exponents, eq1 at T' -> 1 and eq1 against the limits laws, from :func:`stickslip.analysis.checks.limits.analyse_run`."""

from __future__ import annotations

import math

import numpy as np

from .. import render
from ..analysis.checks.limits import EXTRAPOLATE_BELOW, LAW_FORMULAS
from ..model.constants import CONSTANTS
from ..render import Bullets, Heading, Paragraph, Table, number

#: Unicode symbols of the constants (:data:`stickslip.model.constants.CONSTANTS`), for the report's text.
_S = {name: constant.symbol for name, constant in CONSTANTS.items()}


def _pm(value, se, digits=3):
    """A value with its standard error, ``"v ± se"``."""
    return f"{number(value, digits)} ± {number(se, 2)}"


def best_law(curve: dict) -> str:
    """The law with the smallest chi^2/dof on all points of a curve ("none" if every fit failed)."""
    scores = {law: curve["laws"][law]["all"]["chi2_dof"] for law in LAW_FORMULAS}
    scores = {law: float(v) for law, v in scores.items() if math.isfinite(float(v))}
    return min(scores, key=scores.get) if scores else "none"


def _predicted_section(result: dict) -> list:
    s = result["settings"]
    rows = []
    for c in result["curves"]:
        sf, pr = c["small_force"], c["predicted"]
        rows.append(
            [
                c["label"],
                number(sf["k"]),
                sf["reason"],
                f"{number(pr['velocity'])} ({pr['velocity_events']})",
                f"{number(pr['temperature'])} ({pr['temperature_events']})",
                number(pr["beta"]),
            ]
        )
    return [
        Heading("The exact limits of the wall law", 1),
        Paragraph(
            f"T' → 1: ⟨V'⟩(1 − T') → μτσ²/2 exactly; eq1 gives {_S['alpha']}{_S['c1']} there. T' → 0 (P fluctuating, node density "
            "p(f) ~ f^(k−1) at 0): pairs of consecutive nodes below T' give ⟨V'⟩ ~ μT'^(2k+1), θ' ~ μ²T'^(2k+2); "
            "single nodes below T' give μT'^(k+3), μ²T'^(k+5); the smaller power leads (log factor where they tie). "
            f"Local exponents: slopes between consecutive T'; ± is the standard deviation over {s['bootstrap']} "
            "bootstrap resamples of whole replicas. The pair events need N F(T')² ≫ 1 (N = replicas × intervals, "
            "F the node cdf): where the expected count is small the sample misses them."
        ),
        Heading("Predicted small-T' powers"),
        Table(["curve", "k", "reason", "n_V (events)", "n_θ (events)", "local β →"], rows),
    ]


def _local_exponents_section(c: dict) -> list:
    le = c["local_exponents"]
    T = np.asarray(c["pooled"]["T"], dtype=float)
    V, V_se = np.asarray(c["pooled"]["V"], dtype=float), np.asarray(c["pooled"]["V_se"], dtype=float)
    pairs = np.asarray(c["events"]["pair"], dtype=float)
    rows = [
        [
            f"{T[i]:g}–{T[i + 1]:g}",
            f"{tm:.4g}",
            number(V_se[i] / V[i], 2),
            number(pairs[i], 3),
            _pm(le["velocity"][i], le["velocity_se"][i]),
            _pm(le["temperature"][i], le["temperature_se"][i]),
            _pm(le["beta"][i], le["beta_se"][i]),
            number(tm / (1 - tm)),
        ]
        for i, tm in enumerate(le["T_mid"])
    ]
    return [
        Heading(f"Local exponents: {c['label']}"),
        Paragraph(
            f"Predicted at small T': d ln V'/d ln T' → {number(c['predicted']['velocity'])}, "
            f"d ln θ'/d ln V' → {number(c['predicted']['beta'])}; at T' → 1: T'/(1 − T') and 2. "
            f"Extrapolated to T' → 0 (line in T'^(1/2) through the T'_mid < {EXTRAPOLATE_BELOW:g}, "
            f"SE from the bootstrap): d ln V'/d ln T' → {_pm(le['velocity_limit'], le['velocity_limit_se'])}, "
            f"d ln θ'/d ln T' → {_pm(le['temperature_limit'], le['temperature_limit_se'])}, "
            f"d ln θ'/d ln V' → {_pm(le['beta_limit'], le['beta_limit_se'])}."
        ),
        Table(
            [
                "T' pair",
                "T'_mid",
                "SE(V')/V' at lower T'",
                "expected pairs at lower T'",
                "d ln V'/d ln T'",
                "d ln θ'/d ln T'",
                "d ln θ'/d ln V'",
                "Coulomb T'/(1−T')",
            ],
            rows,
        ),
    ]


def _eq1_limit_section(result: dict) -> list:
    return [
        Heading("T' → 1: eq1 against the exact limit"),
        Paragraph("Eq1 fitted on all points (velocity-weighted)."),
        Table(
            [
                "curve",
                _S["alpha"],
                _S["c1"],
                f"{_S['alpha']}{_S['c1']}",
                "μτσ²/2",
                "ratio",
                f"{_S['c1']} forced by the limit",
            ],
            [
                [
                    c["label"],
                    *(number(c["eq1_limit"][k], 4) for k in ("alpha", "c1", "alpha_c1", "exact")),
                    number(c["eq1_limit"]["ratio"], 3),
                    number(c["eq1_limit"]["c1_forced"], 4),
                ]
                for c in result["curves"]
            ],
        ),
    ]


def _law_parameters(law: str, fit: dict) -> str:
    if not fit["success"]:
        return f"failed: {fit['reason']}"
    if law == "eq1":
        return f"{_S['alpha']} = {number(fit['alpha'], 4)}, {_S['c1']} = {number(fit['c1'], 4)}"
    return (
        f"{_S['K0']} = {number(fit['K0'], 4)}, {_S['gamma']} = {number(fit['gamma'], 4)} "
        f"(K1 = {number(fit['K1'], 4)}, n = {number(fit['n'])})"
    )


def _laws_section(result: dict) -> list:
    lo, hi = result["settings"]["window"]
    rows = []
    for c in result["curves"]:
        for law in LAW_FORMULAS:
            a, w = c["laws"][law]["all"], c["laws"][law]["window"]
            rows.append(
                [
                    c["label"],
                    law,
                    _law_parameters(law, a["fit"]),
                    number(a["chi2_dof"]),
                    number(w["chi2_dof"]),
                    _law_parameters(law, w["fit"]),
                ]
            )
    return [
        Heading("Eq1 against the law that honours both limits"),
        Bullets(
            [
                f"eq1: {LAW_FORMULAS['eq1']}",
                f"limits_law: {LAW_FORMULAS['limits_law']}",
                f"limits_law_geometric: {LAW_FORMULAS['limits_law_geometric']}",
                f"limits_law_sqrt: {LAW_FORMULAS['limits_law_sqrt']} (the O(T'^(1/2)) correction of the small-force events)",
            ]
        ),
        Paragraph(
            f"In the limits laws n = n_V predicted and K1 are fixed, {_S['K0']} and {_S['gamma']} fitted "
            "(as many as eq1)."
        ),
        Paragraph(
            f"χ²/dof on all points, and in the window T' ∈ [{lo}, {hi}]; then the window fits extrapolated to every "
            "T' outside the window: (model − data)/SE, and the relative error (model − data)/data."
        ),
        Table(["curve", "law", "parameters (all points)", "χ²/dof all", "χ²/dof window", "parameters (window)"], rows),
        Paragraph(
            "Best law by χ²/dof on all points: "
            + "; ".join(f"{c['label']}: {best_law(c)}" for c in result["curves"])
            + "."
        ),
    ]


def _extrapolation_section(c: dict) -> list:
    T = np.asarray(c["pooled"]["T"], dtype=float)
    fits = {law: c["laws"][law]["window"] for law in LAW_FORMULAS}
    outside = np.asarray(fits["eq1"]["outside"], dtype=bool)
    rows = [
        [f"{T[i]:g}", *(f"{number(f['z'][i])} ({number(f['relative_error'][i], 2)})" for f in fits.values())]
        for i in np.flatnonzero(outside)
    ]
    return [
        Heading(f"Extrapolation outside the window: {c['label']}", 3),
        Paragraph("(model − data)/SE, then the relative error in brackets."),
        Table(["T'", *LAW_FORMULAS], rows),
    ]


def limits_document(result: dict) -> list:
    """The limit checks (:func:`analyse_run`, arrays or lists) as a document of :mod:`stickslip.render`."""
    return [
        *_predicted_section(result),
        *(block for c in result["curves"] for block in _local_exponents_section(c)),
        *_eq1_limit_section(result),
        *_laws_section(result),
        *(block for c in result["curves"] for block in _extrapolation_section(c)),
    ]


def limits_markdown(result: dict) -> str:
    """The limit checks as a Markdown document (result of :func:`analyse_run`, arrays or lists)."""
    return render.markdown(limits_document(result))
