"""The report of the reconciliation (reconcile.md): the best readings of the simulation against the paper's constants, their ties, what each choice changes and the verdicts, from :func:`stickslip.analysis.reconciliation.reconcile.reconcile_run`."""

from __future__ import annotations

import math

import numpy as np

from .. import render
from ..analysis.reconciliation.mu_matching import ROUNDING
from ..analysis.reconciliation.verdicts import largest_finite, within_one_se
from ..model import laws
from ..model.constants import COMPARED, SYMBOLS
from ..render import Bullets, Heading, Paragraph, Table, interval, number


def _interval(entry: dict, digits: int = 3) -> str:
    return interval(entry["estimate"], entry["ci_low"], entry["ci_high"], digits)


def _ranking_text(top: dict, settings: dict) -> list:
    paper = ", ".join(f"{SYMBOLS[n]} {laws.PAPER_CONSTANTS[n]:g} (±{ROUNDING[n]:g})" for n in COMPARED)
    return [
        Heading("Reconciliation with the paper: which reading of its method reproduces its constants", 1),
        Paragraph(
            f"{top['n_readings']} readings: {top['dimensions']}. The paper's values and their rounding: {paper}."
        ),
        Heading("How the ranking is computed"),
        Paragraph(
            "A constant rounds to the paper's value when |x − p| ≤ h, h half a unit of the last digit the paper prints. "
            f"V'/μ does not depend on μ, so each reading's constants are known at every μ from one simulation: "
            f"{SYMBOLS['alpha']} and {SYMBOLS['beta']} do not depend on μ, {SYMBOLS['c1']} and {SYMBOLS['slip_length']} "
            f"(T'_Y fitted) scale as μ, {SYMBOLS['c2']} as μ^(2−{SYMBOLS['beta']}), and the fixed-yield "
            f"{SYMBOLS['slip_length']} (T'_Y = μs/μ) is refitted in closed form at each μ. For each reading, on "
            f"{settings['n_mu']} log-spaced μ in [{settings['mu_range'][0]:g}, {settings['mu_range'][1]:g}]: "
            "**count** = how many of the five estimates round to the paper's values; **distance** = "
            "√(Σ ((x − p)/h)²) in those rounding units. The best count is the largest count over μ, the **μ range** "
            "where it is reached, the **best μ** the one of smallest distance within it (the distance there breaks ties). "
            "Readings are ranked on their point estimates (the fitted constants, no bootstrap) by count, then "
            "distance. The **joint μ** minimises the distance over all μ."
        ),
        Paragraph(
            f"Only what this report shows is bootstrapped ({settings['bootstrap']} replica resamples): the top "
            f"{settings['top']} readings, every reading past them tied with the last, and the readings the verdicts "
            "name. Their 95 % intervals at the best μ are percentiles of the resampled constants scaled to that μ "
            f"({SYMBOLS['c2']} with each resample's {SYMBOLS['beta']}, the fixed-yield {SYMBOLS['slip_length']} by the "
            "ratio of the refitted estimates, approximate), and the **spread** of the distance is the standard deviation "
            "of the resampled distances at the best μ. Two readings of the same count are **tied** when their "
            "distances differ by less than the larger of their spreads (each against the first of its group): tied "
            "readings share a rank, written `1=`. Past the reported readings the order is that of the point estimates, "
            "untested for ties."
        ),
    ]


def _rank_label(reading: dict) -> str:
    return f"{reading['rank']}=" if reading["tied"] else str(reading["rank"])


def _ties_text(groups: list[list[dict]]) -> str:
    tied_groups = [g for g in groups if len(g) > 1]
    if not tied_groups:
        return "No two reported readings are tied: each step down the ranking exceeds the bootstrap spread."
    return (
        "Tied (distances within the bootstrap spread): "
        + "; ".join(
            f"rank {g[0]['rank']}, {len(g)} readings (distance {number(min(r['distance'] for r in g), 3)}–"
            f"{number(max(r['distance'] for r in g), 3)}, spread up to {number(largest_finite(r['distance_spread'] for r in g), 2)})"
            for g in tied_groups
        )
        + "."
    )


def _ranked_table(ranked: list[dict], top: dict, n_reported: int, groups: list[list[dict]]) -> list:
    rows = []
    for r in ranked[:n_reported]:
        ranges = " ∪ ".join(f"[{number(a, 3)}, {number(b, 3)}]" for a, b in r["mu_ranges"])
        values = [
            ("**" if r["within"][n] else "") + _interval(r["at_best_mu"][n]) + ("**" if r["within"][n] else "")
            for n in COMPARED
        ]
        rows.append(
            [
                _rank_label(r),
                r["curve"],
                r["estimator"],
                r["T_grid"],
                r["window"],
                r["eq1"],
                r["eq2"],
                r["navier"],
                str(r["count"]),
                f"{number(r['distance'], 3)} ± {number(r['distance_spread'], 2)}",
                number(r["mu"], 3),
                ranges,
                number(r["joint_mu"], 3),
                *values,
            ]
        )
    tied = top["best"]["tied_with"]
    best = f"Best: **{top['best']['name']}** — {top['best']['matched']}."
    if tied:
        best += f" Tied with it at rank 1: {len(tied)} other reading{'s' if len(tied) > 1 else ''} (below)."
    return [
        Heading("Best readings"),
        Paragraph(f"{best} Unexplained: {top['unexplained']}"),
        Table(
            [
                "rank",
                "curve",
                "estimator",
                "T' grid",
                "window",
                "eq1",
                "eq2",
                "Navier",
                "count",
                "distance ± spread",
                "best μ",
                "μ range",
                "joint μ",
                *(SYMBOLS[n] for n in COMPARED),
            ],
            rows,
        ),
        Paragraph(
            f"Constants at the best μ with 95 % intervals; **bold**: rounds to the paper's value. {_ties_text(groups)} "
            f"All {len(ranked)} readings (point estimates): `reconcile.csv`, `reconcile.nc`."
        ),
    ]


def _change(entry: dict) -> str:
    if not np.isfinite(entry["change"]):
        return "–"
    if not np.isfinite(entry["in_se"]):
        return number(entry["change"], 2)
    return f"{number(entry['change'], 2)} ({number(entry['in_se'], 2)} SE)"


def _choices_section(choices: list[dict], best: dict) -> list:
    if not choices:
        return []
    rows = [
        [
            c["choice"],
            ", ".join(f"**{v}**" if v == c["best"] else str(v) for v in c["values"]),
            *(_change(c["largest"][n]) for n in COMPARED),
            "; ".join(
                f"{v}: {number(e['largest_in_se'], 2)} SE"
                + (f" ({SYMBOLS[e['largest_constant']]})" if e["largest_constant"] else "")
                for v, e in c["per_value"].items()
            ),
        ]
        for c in choices
    ]
    se = ", ".join(f"{SYMBOLS[n]} {number(choices[0]['se'][n], 2)}" for n in COMPARED)
    quiet = within_one_se(choices)
    if quiet:
        said = "Within one standard error on every constant: " + "; ".join(
            f"{choice['choice']} {value} against {choice['best']} (at most {number(effect['largest_in_se'], 2)} SE, "
            f"{SYMBOLS[effect['largest_constant']]}: Δ = {number(effect['change'][effect['largest_constant']], 2)})"
            for choice, value, effect in quiet
        )
        said += ". Such a value changes no constant beyond its standard error against the best reading's."
    else:
        said = "Every value of every choice moves some constant beyond its standard error (or its SE is unknown)."
    return [
        Heading("Which choices matter"),
        Paragraph(
            f"Each choice varied alone, every other choice held at the best reading (**{best['name']}**) and μ at its "
            f"best μ = {number(best['mu'], 3)}: the largest |change| of each constant over the choice's values, "
            "against the best reading's value (**bold** value), and in units of that constant's bootstrap standard "
            f"error in the best reading (SE: {se}); the last column gives, per value, its largest change over the "
            "five constants."
        ),
        Table(["choice", "values", *(SYMBOLS[n] for n in COMPARED), "per value, largest"], rows),
        Paragraph(said),
    ]


def navier_section(best: dict, choices: list[dict], settings: dict) -> list:
    """What the best reading's k means: the slip length a solver imposes, the Navier law's misfit, its grid dependence."""
    k = SYMBOLS["slip_length"]
    value = best["at_best_mu"]["slip_length"]
    if not np.isfinite(value["estimate"]):
        return []
    I0 = float(settings.get("I0") or laws.JOP_I0)
    chi2 = best.get("goodness", {}).get("navier", math.nan)
    text = (
        f"{k} = {_interval(value)} in the best reading at its best μ is the paper's Navier constant, the one it "
        f"calls λ/d ({k} = λ I0 √(π/6)/d: its V'(T') for Navier slip has no I0, and its I is force-based); the "
        f"slip length a solver imposes is λ/d = {k}/(I0 √(π/6)) = "
        f"{number(laws.slip_length_over_d(value['estimate'], I0), 3)} (I0 = {number(I0, 3)}, ⟨P⟩ = σ_n d²). "
        "It means little: in this "
        f"reading the Navier law ({best['navier']}) misses the data by χ²/dof = {render.magnitude(chi2)}"
    )
    grid = next((c for c in choices if c["choice"] == "T_grid"), None)
    if grid is not None:
        on = [f"{v}: {number(value['estimate'] + e['change']['slip_length'], 3)}" for v, e in grid["per_value"].items()]
        if on:
            text += (
                f", and {k} depends on the T' grid: {number(value['estimate'], 3)} on **{grid['best']}**, "
                + ", ".join(on)
                + f" (the largest change {_change(grid['largest']['slip_length'])})"
            )
    found = best.get("navier_minima")
    if found and len(found["minima"]) > 1:
        # At the simulated mu: the minima move with mu as k does, and the shares do not move at all.
        shares = ", ".join(
            f"{number(m['slip_length'], 3)} ({number(100 * m['fraction'], 2)} %)"
            if np.isfinite(m["fraction"])
            else number(m["slip_length"], 3)
            for m in found["minima"]
        )
        text += (
            f". Its free-yield fit has {len(found['minima'])} local minima, at {k} = {shares} at the simulated μ "
            "(share of the bootstrap resamples in each): "
            + (
                f"multimodal, {number(100 * found['other_minimum_fraction'], 2)} % of the resamples in another minimum "
                "than the estimate's (2.5 % or more: enough to move an end of the 95 % interval)"
                if found["multimodal"]
                else "not multimodal, fewer than 2.5 % of the resamples in another minimum"
            )
        )
    return [Heading(f"What {k} means"), Paragraph(text + ".")]


def _verdict_section(verdict: dict) -> list:
    items = []
    for name in COMPARED:
        v = verdict[name]
        if v["n"] == 0:
            items.append(f"**{SYMBOLS[name]}**: **no reading reproduces it** (of {v['of']}).")
            continue
        shares = [
            f"{dimension}: " + ", ".join(f"{value} {100 * share:.0f} %" for value, share in by.items())
            for dimension, by in v["by"].items()
            if len(by) > 1
        ]
        items.append(
            (
                f"**{SYMBOLS[name]}**: reproduced by {v['n']} of {v['of']} readings; the best-ranked is {v['best']} "
                f"({SYMBOLS[name]} = {_interval(v['value'])} at its best μ).",
                shares,
            )
        )
    return [
        Heading("Per constant: which readings reproduce it"),
        Paragraph(
            "A reading reproduces a constant when, at the reading's best μ, the estimate rounds to the paper's "
            "value. The fractions say, for each choice, which share of the readings making it reproduce the "
            "constant."
        ),
        Bullets(items),
    ]


def _precision_section(precision: dict | None) -> list:
    if not precision:
        return []
    return [
        Heading("Precision"),
        Paragraph("Largest relative standard error of ⟨V'⟩ over the whole T' grid, per curve and estimator:"),
        Bullets(
            [
                f"{name}: "
                + ", ".join(f"{e} {100 * p['max_relative_se']:.2g} % (T' = {p['at_T']:g})" for e, p in by.items())
                for name, by in precision.items()
            ]
        ),
    ]


def reconcile_document(
    ranked: list[dict],
    verdict: dict,
    top: dict,
    settings: dict,
    precision: dict | None = None,
    *,
    n_reported: int,
    groups: list[list[dict]],
    choices: list[dict],
) -> list:
    """The reconciliation as a document of :mod:`stickslip.render`.

    How it is computed, the reported readings (the first ``n_reported``;
    ``groups`` their :func:`ties`), which choices matter
    (:func:`choice_effects`), the verdicts and the precision.
    """
    return [
        *_ranking_text(top, settings),
        *_ranked_table(ranked, top, n_reported, groups),
        *_choices_section(choices, ranked[0]),
        *navier_section(ranked[0], choices, settings),
        *_verdict_section(verdict),
        *_precision_section(precision),
    ]


def reconcile_markdown(*args, **kwargs) -> str:
    """The reconciliation as a Markdown document (:func:`reconcile_document`, same arguments)."""
    return render.markdown(reconcile_document(*args, **kwargs))


def _result_document(result: dict) -> list:
    """:func:`reconcile_document` of a :func:`stickslip.analysis.reconciliation.reconcile.reconcile_run` result."""
    return reconcile_document(
        result["ranked"],
        result["verdicts"],
        result["headline"],
        result["settings"],
        result["precision"],
        n_reported=result["n_reported"],
        groups=result["groups"],
        choices=result["choices"],
    )


def reconcile_report(result: dict) -> str:
    """The Markdown report of a :func:`stickslip.analysis.reconciliation.reconcile.reconcile_run` result."""
    return render.markdown(_result_document(result))


def reconcile_html(result: dict) -> str:
    """The same report as :func:`reconcile_report`, as a small standalone HTML page (for the Snakemake report)."""
    return render.html(_result_document(result), "Reconciliation with the paper")
