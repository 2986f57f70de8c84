"""The reconciliation run: every reading of the paper's unstated method ranked against its constants (:func:`reconcile_run`).

A *reading* fixes each unstated choice (the force normalisation, the
integrator, the estimator, the T' grid and window, the convention of each
law's fit). The steps live apart: the fits of each curve under every choice
and their bootstrap in :mod:`.choice_fits`, the matching of each reading to
the paper along mu and its intervals in :mod:`.mu_matching`, the ranking and
its ties in :mod:`.ranking`, the verdicts, headline and choices table in
:mod:`.verdicts`; the dataset and CSV in :mod:`.product`. How readings are
matched and ranked is in the guide (``docs/guide/reconciliation.md``).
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
    bootstrapped = _Bootstrap(ds, curve_records, sources, settings)
    n_reported, groups = _bootstrap_the_reported(ranked, bootstrapped, int(settings["top"]))
    for name in COMPARED:
        first = next((r for r in ranked if r["within"][name]), None)
        if first is not None and not np.isfinite(first["distance_spread"]):
            bootstrapped(first)
    precision = curve_precision(curve_records)
    verdict = verdicts(ranked)
    top = headline(ranked, verdict, run)
    top["best"]["words"] = reading_words(ranked[0]["choices"], settings["T_grids"])
    choices = choice_effects(ranked, sources, mu_s)
    ranked[0]["navier_minima"] = _best_navier_minima(ranked[0], sources, bootstrapped.samples)
    described = dict(settings) | {"n_mu": n_mu, "mu_s": mu_s, "I0": fits_product.I0_of(fit_settings)}
    summary = {
        "headline": top,
        "verdicts": verdict,
        "ties": _tie_summary(groups),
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


class _Bootstrap:
    """Adds the bootstrap intervals to a reading (:func:`add_intervals`), each fit resampled once per convention.

    ``samples`` holds the resamples drawn, by (curve, fit, convention): the
    readings that share a fit share them.
    """

    def __init__(self, ds: xr.Dataset, curve_records: list[dict], sources: dict, settings: dict):
        self.ds, self.curve_records, self.sources, self.settings = ds, curve_records, sources, settings
        self.samples: dict = {}
        self.curves: dict = {}

    def __call__(self, reading: dict) -> dict:
        source = self.sources[reading["name"]]
        c, f, conventions = source["curve"], source["fit"], source["conventions"]
        wanted = [v for v in conventions.values() if (c, f, v) not in self.samples]
        if wanted:
            if c not in self.curves:
                self.curves[c] = curve_data(self.ds, self.curve_records[c]["selection"])
            drawn = bootstrap_record(self.curves[c], source["record"], wanted, self.settings)
            self.samples.update({(c, f, v): drawn.get(v, {}) for v in wanted})
        add_intervals(
            reading,
            {v: self.samples[(c, f, v)] for v in conventions.values()},
            conventions,
            source["mu0"],
            int(self.settings["bootstrap"]),
        )
        return reading


def _bootstrap_the_reported(ranked: list[dict], bootstrapped: _Bootstrap, top: int) -> tuple[int, list[list[dict]]]:
    """Bootstrap the ``top`` best readings, then each next one while it ties with the last reported one's group.

    Returns the number of readings reported and their groups of ties (:func:`ties`).
    """
    n_reported = min(top, len(ranked))
    for reading in ranked[:n_reported]:
        bootstrapped(reading)
    while 0 < n_reported < len(ranked):
        ties(ranked, n_reported)
        # The first reading of the group the last reported one is in.
        first = ranked[ranked[n_reported - 1]["rank"] - 1]
        if not tied(first, bootstrapped(ranked[n_reported])):
            break
        n_reported += 1
    return n_reported, ties(ranked, n_reported)


def _tie_summary(groups: list[list[dict]]) -> list[dict]:
    """The groups of more than one tied reading, as the JSON summary holds them."""
    return [
        {
            "rank": g[0]["rank"],
            "readings": [r["name"] for r in g],
            "distance": [r["distance"] for r in g],
            "distance_spread": [r["distance_spread"] for r in g],
        }
        for g in groups
        if len(g) > 1
    ]
