"""The reconciliation's ranking on point estimates, its ties, its intervals and its "which choices matter" table."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stickslip import render
from stickslip.analysis.reconciliation import mu_matching, ranking, verdicts
from stickslip.model import laws
from stickslip.reports import reconciliation as reconciliation_report

PAPER = laws.PAPER_CONSTANTS
MU0 = 1.0


def _reading(name, count, distance, spread):
    return {"name": name, "count": count, "distance": distance, "distance_spread": spread}


# -- ties ----------------------------------------------------------------------------------


def test_readings_closer_than_the_bootstrap_spread_share_a_rank_and_the_rest_keep_their_position():
    ranked = ranking.rank(
        [
            _reading("A", 4, 1.0, 0.3),
            _reading("B", 4, 1.2, 0.1),  # 0.2 from A, within A's spread: tied with A
            _reading("C", 4, 1.35, 0.2),  # within its own spread of B, but 0.35 from A: not tied (no chaining)
            _reading("D", 3, 1.36, 0.5),  # within C's spread, but one constant fewer: not tied
            _reading("E", 3, 1.4, math.nan),  # past the tested readings
        ]
    )
    groups = ranking.ties(ranked, n_tested=4)
    assert [r["name"] for r in ranked] == ["A", "B", "C", "D", "E"]
    assert [r["rank"] for r in ranked] == [1, 1, 3, 4, 5]
    assert [r["tied"] for r in ranked] == [True, True, False, False, False]
    assert [[r["name"] for r in g] for g in groups] == [["A", "B"], ["C"], ["D"], ["E"]]
    # E is within D's spread, but untested: no tie is claimed past n_tested.
    ranking.ties(ranked, n_tested=5)
    assert ranked[4]["rank"] == 4 and ranked[3]["tied"]


def test_a_tie_needs_a_known_spread_and_finite_distances():
    assert not ranking.tied(_reading("A", 4, 1.0, math.nan), _reading("B", 4, 1.0, math.nan))
    assert ranking.tied(_reading("A", 4, 1.0, math.nan), _reading("B", 4, 1.05, 0.1))
    assert not ranking.tied(_reading("A", 4, math.inf, 1.0), _reading("B", 4, math.inf, 1.0))
    assert not ranking.tied(_reading("A", 4, 1.0, 0.1), _reading("B", 4, 1.1, 0.1))  # less than, not equal


# -- synthetic fits: the readings of a run made of known constants ----------------------------------


T = np.round(np.arange(0.1, 0.91, 0.1), 10)


def _record(estimator, shift=None):
    """A fit of :func:`reconcile.curve_fits` whose every convention gives the paper's constants at mu = 1, plus ``shift``."""
    shift = shift or {}
    values = {name: PAPER[name] + shift.get(name, 0.0) for name in mu_matching.COMPARED}
    constants = {}
    for law, conventions in mu_matching.LAW_CONVENTIONS.items():
        for convention in conventions:
            constants[convention] = {
                name: {"estimate": values[name]}
                for name in mu_matching.COMPARED
                if mu_matching._LAW_OF_CONSTANT[name] == law
            }
    V = laws.velocity_navier_modified(T, 0.2, 0.4)
    return {
        "estimator": estimator,
        "T_grid": "all",
        "window": [0.05, 0.95],
        "constants": constants,
        "start": {},
        "goodness": {c: {"chi2_dof": 1.0} for cs in mu_matching.LAW_CONVENTIONS.values() for c in cs},
        "T_yield_fixed": 0.4,
        "T": T.tolist(),
        "V": V.tolist(),
        "V_se": (0.01 * V).tolist(),
    }


def _curve(integrator, fits):
    choices = {"normalisation": "unit-mean", "integrator": integrator}
    return {"name": f"unit-mean, {integrator}", "choices": choices, "parameters": {"mu": MU0}, "fits": fits}


def _run(nodes_shift, euler_shift):
    curves = [
        _curve("exact", [_record("time"), _record("nodes", nodes_shift)]),
        _curve("euler-0.1", [_record("time", euler_shift), _record("nodes", nodes_shift)]),
    ]
    return mu_matching.readings(curves, laws.JOP_MU_S, (0.5, 2.0), n_mu=401)


def test_the_ranking_is_on_point_estimates_and_needs_no_bootstrap():
    ranked, _, sources = _run({"alpha": 0.004}, {"c2": 0.2})
    # Every reading ranked, none with an interval yet: the ranking used the estimates alone.
    assert len(ranked) == 2 * 2 * 8 == len(sources)
    assert all(math.isnan(r["at_best_mu"][n]["ci_low"]) for r in ranked for n in mu_matching.COMPARED)
    assert all(math.isnan(r["distance_spread"]) for r in ranked)
    best = ranked[0]
    assert best["count"] == 5 and best["distance"] == pytest.approx(0, abs=1e-2)
    assert best["choices"] == {
        "normalisation": "unit-mean",
        "integrator": "exact",
        "estimator": "time",
        "T_grid": "all",
        "window": "[0.05, 0.95]",
        "eq1": best["eq1"],
        "eq2": best["eq2"],
        "navier": "navier-free-yield",
    }


def _with_se(ranked, se):
    for name, value in se.items():
        ranked[0]["at_best_mu"][name]["se"] = value


def test_which_choices_matter_gives_each_choices_largest_change_in_standard_errors():
    ranked, _, sources = _run({"alpha": 0.004}, {"c2": 0.2})
    se = {"alpha": 0.002, "beta": 0.01, "c1": 0.005, "c2": 0.05, "slip_length": 0.01}
    _with_se(ranked, se)
    best = ranked[0]
    table = {c["choice"]: c for c in verdicts.choice_effects(ranked, sources, laws.JOP_MU_S)}
    # One value only: no row.
    assert set(table) == {"integrator", "estimator", "eq1", "eq2", "navier"}
    estimator = table["estimator"]
    assert estimator["best"] == "time" and estimator["values"] == ["nodes", "time"]
    nodes = estimator["per_value"]["nodes"]
    assert nodes["change"]["alpha"] == pytest.approx(0.004)
    assert nodes["in_se"]["alpha"] == pytest.approx(2.0)
    assert nodes["largest_in_se"] == pytest.approx(2.0) and nodes["largest_constant"] == "alpha"
    for name in ("beta", "c1", "c2", "slip_length"):
        assert nodes["change"][name] == pytest.approx(0, abs=1e-12)
    assert estimator["largest"]["alpha"] == {
        "change": pytest.approx(0.004),
        "in_se": pytest.approx(2.0),
        "value": "nodes",
    }
    # c2 moves with mu as mu^(2 - beta): the change is the shift at mu0 scaled to the best mu.
    euler = table["integrator"]["per_value"]["euler-0.1"]
    scaled = 0.2 * (best["mu"] / MU0) ** (2 - PAPER["beta"])
    assert euler["change"]["c2"] == pytest.approx(scaled, rel=1e-9)
    assert euler["in_se"]["c2"] == pytest.approx(scaled / 0.05, rel=1e-9)
    # The conventions give the same constants here, except the fixed-yield slip length (a refit).
    assert table["eq1"]["per_value"][next(iter(table["eq1"]["per_value"]))]["largest_in_se"] == pytest.approx(0)
    assert table["navier"]["largest"]["slip_length"]["value"] == "navier-fixed-yield"


def test_a_value_within_one_standard_error_is_named_as_such_in_the_report():
    ranked, _, sources = _run({"alpha": 0.004}, {"c2": 0.04})
    _with_se(ranked, {"alpha": 0.002, "beta": 0.01, "c1": 0.005, "c2": 0.05, "slip_length": 0.01})
    choices = verdicts.choice_effects(ranked, sources, laws.JOP_MU_S)
    quiet = {(c["choice"], value) for c, value, _ in verdicts.within_one_se(choices)}
    assert ("integrator", "euler-0.1") in quiet and ("estimator", "nodes") not in quiet
    text = render.markdown(reconciliation_report._choices_section(choices, ranked[0]))
    assert "## Which choices matter" in text
    euler = next(c for c in choices if c["choice"] == "integrator")["per_value"]["euler-0.1"]
    said = f"integrator euler-0.1 against exact (at most {verdicts.number(euler['largest_in_se'], 2)} SE"
    assert said in text and "estimator nodes against" not in text


def test_without_standard_errors_the_changes_are_given_alone():
    ranked, _, sources = _run({"alpha": 0.004}, {"c2": 0.04})
    choices = verdicts.choice_effects(ranked, sources, laws.JOP_MU_S)
    nodes = next(c for c in choices if c["choice"] == "estimator")["per_value"]["nodes"]
    assert nodes["change"]["alpha"] == pytest.approx(0.004) and math.isnan(nodes["in_se"]["alpha"])
    assert verdicts.within_one_se(choices) == []


# -- intervals of a reported reading ------------------------------------------------------


def test_intervals_at_the_best_mu_scale_each_resample_and_the_distance_spread_is_their_sd():
    ranked, _, sources = _run({"alpha": 0.004}, {"c2": 0.2})
    reading = next(r for r in ranked if r["navier"] == "navier-free-yield")
    reading["mu"] = 1.7  # far from the simulated mu, for the scaling to show
    conventions = sources[reading["name"]]["conventions"]
    rng = np.random.default_rng(5)
    n = 400
    draws = {name: PAPER[name] + 0.01 * rng.standard_normal(n) for name in mu_matching.COMPARED}
    draws["beta"] = PAPER["beta"] + 0.1 * rng.standard_normal(n)
    samples = {}
    for name, x in draws.items():
        samples.setdefault(conventions[mu_matching._LAW_OF_CONSTANT[name]], {})[name] = x
    mu_matching.add_intervals(reading, samples, conventions, MU0, n)
    ratio = reading["mu"] / MU0
    at_best = {
        "alpha": draws["alpha"],
        "beta": draws["beta"],
        "c1": draws["c1"] * ratio,
        "c2": draws["c2"] * ratio ** (2 - draws["beta"]),  # each resample's own beta
        "slip_length": draws["slip_length"] * ratio,
    }
    for name, x in at_best.items():
        entry = reading["at_best_mu"][name]
        assert [entry["ci_low"], entry["ci_high"]] == pytest.approx(np.percentile(x, [2.5, 97.5]), rel=1e-12)
        assert entry["se"] == pytest.approx(x.std(ddof=1), rel=1e-12)
        assert reading["at_simulated_mu"][name]["se"] == pytest.approx(draws[name].std(ddof=1), rel=1e-12)
    units = np.sqrt(sum(((at_best[n] - PAPER[n]) / mu_matching.ROUNDING[n]) ** 2 for n in mu_matching.COMPARED))
    assert reading["distance_spread"] == pytest.approx(units.std(ddof=1), rel=1e-12)


def test_too_many_failed_resamples_leave_the_interval_unknown():
    ranked, _, sources = _run({}, {})
    reading = ranked[0]
    conventions = sources[reading["name"]]["conventions"]
    n = 100
    samples = {}
    for name in mu_matching.COMPARED:
        x = np.full(n, PAPER[name])
        x[: 11 if name == "c1" else 0] = np.nan  # 89 % succeeded: fewer than bootstrap.MIN_BOOT_SUCCESS
        samples.setdefault(conventions[mu_matching._LAW_OF_CONSTANT[name]], {})[name] = x
    mu_matching.add_intervals(reading, samples, conventions, MU0, n)
    assert math.isnan(reading["at_best_mu"]["c1"]["se"]) and math.isnan(reading["distance_spread"])
    assert reading["at_best_mu"]["alpha"]["se"] == pytest.approx(0, abs=1e-12)


# -- what the comparison says of a tied best reading ----------------------------------------


def test_the_comparison_says_when_the_best_reading_is_tied():
    from stickslip import render
    from stickslip.reports import comparison as comparison_report

    best = {"name": "as-written, exact", "count": 4, "mu": 0.71, "distance": 2.5, "mu_ranges": [], "matched": "x"}
    headline = {"run": "reconcile", "n_readings": 12, "dimensions": "d", "best": best, "unexplained": "β."}
    alone = render.markdown(comparison_report.reconciliation_blocks(headline | {"best": best | {"tied_with": []}}))
    tied = render.markdown(
        comparison_report.reconciliation_blocks(headline | {"best": best | {"tied_with": ["b", "c"]}})
    )
    assert "tied" not in alone
    assert "**as-written, exact** (tied with 2 other readings, within the bootstrap spread), has 4" in tied


def test_the_report_says_what_k_means_and_how_far_the_T_grid_moves_it():
    every_other = _record("time", {"slip_length": 0.05}) | {"T_grid": "every-other"}
    curves = [_curve("exact", [_record("time"), every_other])]
    ranked, _, sources = mu_matching.readings(curves, laws.JOP_MU_S, (0.5, 2.0), n_mu=401)
    best = ranked[0]
    assert best["T_grid"] == "all"
    choices = verdicts.choice_effects(ranked, sources, laws.JOP_MU_S)
    text = render.markdown(reconciliation_report.navier_section(best, choices, {"I0": 0.25}))
    k = best["at_best_mu"]["slip_length"]["estimate"]
    shifted = k + 0.05 * best["mu"] / MU0  # k scales as mu
    assert "## What k means" in text
    assert f"λ/d = k/(I0 √(π/6)) = {render.number(k / (0.25 * math.sqrt(math.pi / 6)), 3)} (I0 = 0.25" in text
    assert f"{render.number(k, 3)} on **all**, every-other: {render.number(shifted, 3)}" in text
    assert f"χ²/dof = {render.magnitude(best['goodness']['navier'])}" in text


def test_the_report_says_when_the_best_readings_navier_fit_is_multimodal():
    curves = [_curve("exact", [_record("time")])]
    ranked, _, _ = mu_matching.readings(curves, laws.JOP_MU_S, (0.5, 2.0), n_mu=401)
    best = ranked[0]
    minima = [{"slip_length": 0.09, "fraction": 0.7}, {"slip_length": 0.12, "fraction": 0.3}]
    best["navier_minima"] = {"minima": minima, "other_minimum_fraction": 0.3, "multimodal": True}
    text = render.markdown(reconciliation_report.navier_section(best, [], {}))
    assert "2 local minima, at k = 0.09 (70 %), 0.12 (30 %)" in text
    assert "multimodal, 30 % of the resamples in another minimum" in text
    best["navier_minima"] = {"minima": minima[:1], "other_minimum_fraction": 0.0, "multimodal": False}
    assert "local minima" not in render.markdown(reconciliation_report.navier_section(best, [], {}))
