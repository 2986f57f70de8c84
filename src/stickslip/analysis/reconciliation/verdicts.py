"""What the ranked readings say: per constant the verdicts, the headline, and which choices matter.

From the readings of :func:`stickslip.analysis.reconciliation.mu_matching.readings`, ranked
and tied (:mod:`stickslip.analysis.reconciliation.ranking`): how many readings reproduce
each constant and along which choices (:func:`verdicts`), the best reading
and what stays unexplained (:func:`headline`), and how far each choice
moves each constant, in units of its bootstrap standard error
(:func:`choice_effects`, :func:`within_one_se`).
"""

from __future__ import annotations

import math

import numpy as np

from ...model import laws
from ...model.constants import COMPARED, SYMBOLS
from ...render import number
from .mu_matching import READING_DIMENSIONS, SCALABLE, constants_along_mu


def verdicts(ranked: list[dict]) -> dict:
    """Per constant: how many readings reproduce it at their best mu, and along which choices.

    Returns
    -------
    dict
        constant -> {``n``: readings that reproduce it, ``of``: all readings,
        ``by``: dimension -> value -> fraction of the readings with that value
        that reproduce it, ``best``: the best-ranked reading that does (None
        if none), ``value``: the constant in that reading at its best mu,
        with the intervals :func:`stickslip.analysis.reconciliation.mu_matching.add_intervals`
        gave it (None if none)}.
    """
    out = {}
    for name in COMPARED:
        hits = [r for r in ranked if r["within"][name]]
        by = {}
        for dimension in READING_DIMENSIONS:
            values = sorted({r[dimension] for r in ranked})
            by[dimension] = {
                v: sum(1 for r in hits if r[dimension] == v) / sum(1 for r in ranked if r[dimension] == v)
                for v in values
            }
        out[name] = {
            "n": len(hits),
            "of": len(ranked),
            "by": by,
            "best": hits[0]["name"] if hits else None,
            "value": dict(hits[0]["at_best_mu"][name]) if hits else None,
        }
    return out


def headline(ranked: list[dict], verdict: dict, run: str) -> dict:
    """What the comparison with the paper says of the reconciliation: the best reading and what stays unexplained."""
    best = ranked[0]
    matched = [SYMBOLS[n] for n in COMPARED if best["within"][n]]
    missed = [n for n in COMPARED if not best["within"][n]]
    values = best["at_best_mu"]
    described = (", ".join(matched) if matched else "none") + " round to the paper's values"
    if missed:
        described += "; off: " + ", ".join(
            f"{SYMBOLS[n]} = {number(values[n]['estimate'], 3)} (paper {laws.PAPER_CONSTANTS[n]:g})" for n in missed
        )
    never = [SYMBOLS[n] for n in COMPARED if verdict[n]["n"] == 0]
    single = ", ".join(f"{SYMBOLS[n]} at μ = {number(best['mu_matching'][n], 3)}" for n in SCALABLE)
    if not missed:
        unexplained = "nothing at this precision: all five constants round to the paper's values in the best reading."
    else:
        unexplained = (
            "no reading makes all five constants round to the paper's values at one μ; the best misses "
            + ", ".join(SYMBOLS[n] for n in missed)
            + (f", and no reading at all reproduces {', '.join(never)} at its best μ" if never else "")
            + f" (in the best reading each scalable constant alone would equal the paper's {single})."
        )
    dims = {d: sorted({r[d] for r in ranked}) for d in READING_DIMENSIONS}
    return {
        "run": run,
        "n_readings": len(ranked),
        "dimensions": "; ".join(f"{d}: {len(v)}" for d, v in dims.items()),
        "best": {
            "name": best["name"],
            "count": best["count"],
            "mu": best["mu"],
            "distance": best["distance"],
            "mu_ranges": best["mu_ranges"],
            "matched": described,
            "distance_spread": best["distance_spread"],
            "tied_with": [r["name"] for r in ranked[1:] if r["rank"] == best["rank"]],
        },
        "unexplained": unexplained,
    }


def largest_finite(values) -> float:
    """The largest finite value of ``values`` (NaN if none)."""
    finite = [v for v in values if np.isfinite(v)]
    return max(finite) if finite else math.nan


def choice_effects(ranked: list[dict], sources: dict, mu_s: float) -> list[dict]:
    """How far each choice moves each constant: varied alone, the others (and mu) held at the best reading.

    For each choice with at least two values among the readings, and each of
    its values, the reading that differs from the best only in that value
    (if the run has it) is evaluated at the best reading's best mu
    (:func:`stickslip.analysis.reconciliation.mu_matching.constants_along_mu`); its change of
    each constant against the best reading's value is also given in units of
    that constant's bootstrap standard error in the best reading (``se`` of
    :func:`stickslip.analysis.reconciliation.mu_matching.add_intervals`; NaN where it is
    unknown).

    Returns
    -------
    list of dict
        One per choice, in the order of the best reading's ``choices``:
        ``choice``, ``best`` (its value in the best reading), ``values``,
        ``se`` (constant -> the best reading's SE), ``per_value`` (value ->
        {``reading``, ``change``: constant -> change, ``in_se``: constant ->
        change/SE, ``largest_in_se``, ``largest_constant``}), ``largest``
        (constant -> {``change``: the largest |change| over the values,
        ``in_se``, ``value``: where it is reached}).
    """
    best = ranked[0]
    dims = list(best["choices"])
    index = {tuple(r["choices"][d] for d in dims): r for r in ranked}
    mu = np.array([best["mu"]])
    reference = {n: best["at_best_mu"][n]["estimate"] for n in COMPARED}
    se = {n: best["at_best_mu"][n]["se"] for n in COMPARED}
    out = []
    for d in dims:
        values = sorted({r["choices"][d] for r in ranked}, key=str)
        if len(values) < 2:
            continue
        per_value = {}
        for value in values:
            other = index.get(tuple(value if e == d else best["choices"][e] for e in dims))
            if other is None or value == best["choices"][d]:
                continue
            source = sources[other["name"]]
            along = constants_along_mu(source["record"], source["conventions"], source["mu0"], mu, mu_s)
            change = {n: float(along[n]["estimate"][0] - reference[n]) for n in COMPARED}
            in_se = {n: abs(change[n]) / se[n] if se[n] > 0 else math.nan for n in COMPARED}
            largest = largest_finite(in_se.values())
            per_value[value] = {
                "reading": other["name"],
                "change": change,
                "in_se": in_se,
                "largest_in_se": largest,
                "largest_constant": next((n for n in COMPARED if in_se[n] == largest), None),
            }
        largest = {}
        for n in COMPARED:
            sizes = {v: abs(e["change"][n]) for v, e in per_value.items() if np.isfinite(e["change"][n])}
            value = max(sizes, key=sizes.get) if sizes else None
            largest[n] = {
                "change": sizes[value] if sizes else math.nan,
                "in_se": per_value[value]["in_se"][n] if sizes else math.nan,
                "value": value,
            }
        out.append(
            {
                "choice": d,
                "best": best["choices"][d],
                "values": values,
                "se": se,
                "per_value": per_value,
                "largest": largest,
            }
        )
    return out


def within_one_se(choices: list[dict]) -> list[tuple[dict, str, dict]]:
    """The (choice, value, effect) of :func:`choice_effects` that move no constant beyond one standard error."""
    return [
        (choice, value, effect)
        for choice in choices
        for value, effect in choice["per_value"].items()
        if np.isfinite(effect["largest_in_se"]) and effect["largest_in_se"] <= 1
    ]
