"""Reconciliation with the paper: which reading of its unstated method reproduces its constants.

The paper leaves several choices unstated. A *reading* fixes each of them:

* the simulation: the force normalisation (unit mean, or the density as
  written) and the integrator (exact, or forward Euler at a step), and any
  other axis of the run -- one curve of the run dataset per combination;
* the estimator of <V'> and theta' (time averages, values at the force
  nodes, averages over the sliding time; :data:`stickslip.simulation.pooling.ESTIMATORS`);
* the T' grid (a named subset of the run's T') and the T' window of the fits;
* the fit convention of each law: eq1 and eq2 each in two residual spaces,
  the Navier slip length with T'_Y fitted or fixed to mu_s/mu.

The friction coefficient mu is not a reading: V'/mu does not depend on mu
(the same forces give V' = mu v(T')), so every constant is known as a
function of mu from one simulation. alpha and beta do not depend on it;
c1 and lambda/d (T'_Y fitted) scale as mu, c2 as mu^(2 - beta); the
fixed-yield lambda/d has T'_Y = mu_s/mu, and is refitted in closed form at
each mu (the model is linear in lambda/d).

Matching (how the ranking is computed)
--------------------------------------
The paper gives alpha 0.28 and c1 0.51 to two decimals, beta 1.5, c2 1.8 and
lambda/d 0.2 to one. A constant *rounds to the paper's value* when its
estimate lies within half a unit of that last digit: |x - p| <= h with
h = 0.005 (alpha, c1) or 0.05 (beta, c2, lambda/d). For each reading and
each mu on a log-spaced grid:

* ``count(mu)`` = how many of the five estimates round to the paper's values;
* ``distance(mu)`` = sqrt(sum_i ((x_i(mu) - p_i)/h_i)^2), the distance to the
  paper in rounding units (1 = half a unit of the last printed digit, for
  one constant).

The reading's *best count* is the largest count(mu); its *mu range* is the set
of mu where that count is reached (as intervals of the grid); its *best mu*
is the mu in that set with the smallest distance, and that distance is the
tie-breaker. Readings are ranked on their point estimates (the fitted
constants, no bootstrap) by best count (descending), then distance
(ascending). The *joint mu* is the mu of smallest distance over the whole
grid (the single mu that best matches all five constants jointly).

What the reports show, and only that, is bootstrapped (:func:`reconcile_run`):
the top readings and the readings the verdicts name. Their intervals at the
best mu are percentiles of the replica-bootstrap constants scaled to that mu
(c2 with each resample's beta, the fixed-yield lambda/d by the ratio of the
refitted estimates: exact for c1 and the free-yield lambda/d, approximate for
the fixed-yield one), and the *spread* of their distance is the standard
deviation of the resampled distances at the best mu. Two readings of the
same count whose distances differ by less than the larger of their spreads
are *tied* (:func:`stickslip.analysis.reconciliation.ranking.ties`): they share a rank.

Which choices matter (:func:`stickslip.analysis.reconciliation.verdicts.choice_effects`):
each choice varied alone, the others and mu held at the best reading, and
the change of each constant in units of its bootstrap standard error in the
best reading.

The steps live apart: the point fits of each curve and their bootstrap in
:mod:`stickslip.analysis.reconciliation.choice_fits`, the readings, their matching along
mu and their intervals in :mod:`stickslip.analysis.reconciliation.mu_matching`, the ranking
and its ties in :mod:`stickslip.analysis.reconciliation.ranking`, the verdicts, headline
and choices table in :mod:`stickslip.analysis.reconciliation.verdicts`; this module runs
them for the reconcile rule (:func:`run_curves`, :func:`reconcile_run`).
The report (:mod:`stickslip.reports.reconciliation`) and the dataset and
CSV (:mod:`stickslip.analysis.reconciliation.product`) read what
:func:`reconcile_run` returns.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ...model import laws
from ...model.constants import COMPARED
from ...storage import nan_for_none
from ..fitting import product as fits_product
from ..fitting.bootstrap import multimodality
from ..fitting.curves import curve_data, curve_parameters, curve_selections, mu_s_of
from .choice_fits import bootstrap_record, curve_choices, curve_fits, curve_name, curve_precision
from .mu_matching import ROUNDING, add_intervals, reading_words, readings
from .ranking import tied, ties
from .verdicts import choice_effects, headline, verdicts


def run_curve(ds: xr.Dataset, index: int, fit_settings: dict, settings: dict) -> dict:
    """The fits of curve ``index`` of a run (in :func:`stickslip.analysis.fitting.curves.curve_selections` order), JSON-ready."""
    selection = curve_selections(ds)[index]
    sub = curve_data(ds, selection)
    parameters = curve_parameters(ds, selection)
    spec = json.loads(str(sub["distribution_spec"].values))
    return {
        "name": curve_name(spec, parameters, selection),
        "choices": curve_choices(spec, parameters, selection),
        "selection": selection,
        "parameters": parameters,
        "fits": curve_fits(sub, parameters, fit_settings, settings),
    }


def run_curves(ds: xr.Dataset, fit_settings: dict, settings: dict) -> list[dict]:
    """The fits of every curve of a run (:func:`run_curve` of each, in order), JSON-ready."""
    return [run_curve(ds, index, fit_settings, settings) for index in range(len(curve_selections(ds)))]


def _public(reading: dict) -> dict:
    """A reading as the JSON summary holds it (its choices are its dimensions, already there)."""
    return {k: v for k, v in reading.items() if k != "choices"}


def _best_navier_minima(best: dict, sources: dict, samples: dict) -> dict | None:
    """The local minima of the best reading's free-yield Navier fit, and how its resamples share them (None: not free yield)."""
    source = sources[best["name"]]
    if source["conventions"]["navier"] != "navier-free-yield":
        return None
    record = source["record"]
    start = record["start"].get("navier-free-yield")
    if start is None:
        return None
    drawn = samples.get((source["curve"], source["fit"], "navier-free-yield")) or None
    return multimodality(
        np.asarray(record["T"], dtype=float),
        {"V": np.asarray(record["V"], dtype=float), "V_se": np.asarray(record["V_se"], dtype=float)},
        {"slip_length": start[0], "T_yield": start[1]},
        drawn,
        tuple(record["window"]),
    )


def reconcile_run(
    curve_records: list[dict],
    ds: xr.Dataset,
    fit_settings: dict,
    settings: dict,
    *,
    run: str,
    n_mu: int = 2001,
) -> dict:
    """Everything the reconcile rule writes, from the per-curve point fits (:func:`run_curve`) and the run dataset.

    The readings are ranked on point estimates; the top ``settings["top"]``
    readings are bootstrapped
    (:func:`stickslip.analysis.reconciliation.choice_fits.bootstrap_record`,
    :func:`stickslip.analysis.reconciliation.mu_matching.add_intervals`), and then each next
    reading while it ties with the group the last reported one is in, so that
    a reported tie is whole; then the readings the verdicts name. Each fit is bootstrapped once per convention whatever the
    number of readings that use it.

    Returns
    -------
    dict
        ``ranked`` (the readings), ``verdicts``, ``headline``, ``choices``
        (:func:`stickslip.analysis.reconciliation.verdicts.choice_effects`), ``n_reported``,
        ``summary`` (JSON-ready: headline, verdicts, ties, choices, settings,
        the reported readings), ``settings`` (as described in the report),
        ``precision`` (:func:`stickslip.analysis.reconciliation.choice_fits.curve_precision`),
        ``groups`` (:func:`stickslip.analysis.reconciliation.ranking.ties` of the reported
        readings); the report is
        :func:`stickslip.reports.reconciliation.reconcile_report` of it, the
        dataset and CSV :mod:`stickslip.analysis.reconciliation.product`'s.
    """
    mu_s = mu_s_of(fit_settings)
    # Curve records read back from JSON (reconcile/curves.json) hold a failed fit's NaN as null.
    curve_records = [curve | {"fits": nan_for_none(curve["fits"])} for curve in curve_records]
    ranked, _, sources = readings(curve_records, mu_s, settings["mu_range"], n_mu)
    samples: dict = {}
    curves: dict = {}

    def bootstrapped(reading: dict) -> dict:
        source = sources[reading["name"]]
        c, f, conventions = source["curve"], source["fit"], source["conventions"]
        wanted = [v for v in conventions.values() if (c, f, v) not in samples]
        if wanted:
            if c not in curves:
                curves[c] = curve_data(ds, curve_records[c]["selection"])
            drawn = bootstrap_record(curves[c], source["record"], wanted, settings)
            samples.update({(c, f, v): drawn.get(v, {}) for v in wanted})
        add_intervals(
            reading,
            {v: samples[(c, f, v)] for v in conventions.values()},
            conventions,
            source["mu0"],
            int(settings["bootstrap"]),
        )
        return reading

    n_reported = min(int(settings["top"]), len(ranked))
    for reading in ranked[:n_reported]:
        bootstrapped(reading)
    while 0 < n_reported < len(ranked):
        ties(ranked, n_reported)
        # The first reading of the group the last reported one is in.
        first = ranked[ranked[n_reported - 1]["rank"] - 1]
        if not tied(first, bootstrapped(ranked[n_reported])):
            break
        n_reported += 1
    groups = ties(ranked, n_reported)
    for name in COMPARED:
        first = next((r for r in ranked if r["within"][name]), None)
        if first is not None and not np.isfinite(first["distance_spread"]):
            bootstrapped(first)
    precision = curve_precision(curve_records)
    verdict = verdicts(ranked)
    top = headline(ranked, verdict, run)
    top["best"]["words"] = reading_words(ranked[0]["choices"], settings["T_grids"])
    choices = choice_effects(ranked, sources, mu_s)
    ranked[0]["navier_minima"] = _best_navier_minima(ranked[0], sources, samples)
    described = dict(settings) | {"n_mu": n_mu, "mu_s": mu_s, "I0": fits_product.I0_of(fit_settings)}
    summary = {
        "headline": top,
        "verdicts": verdict,
        "ties": [
            {
                "rank": g[0]["rank"],
                "readings": [r["name"] for r in g],
                "distance": [r["distance"] for r in g],
                "distance_spread": [r["distance_spread"] for r in g],
            }
            for g in groups
            if len(g) > 1
        ],
        "choices": choices,
        "settings": described,
        "paper": {n: {"value": laws.PAPER_CONSTANTS[n], "rounding": ROUNDING[n]} for n in COMPARED},
        "precision": precision,
        "top": [_public(r) for r in ranked[:n_reported]],
    }
    return {
        "ranked": ranked,
        "verdicts": verdict,
        "headline": top,
        "choices": choices,
        "n_reported": n_reported,
        "summary": summary,
        "settings": described,
        "precision": precision,
        "groups": groups,
    }
