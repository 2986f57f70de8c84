"""The readings of the paper's method: each changes what it should and nothing else; matching and ranking."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from stickslip.analysis.fitting import curves, eq1_eq2, goodness, navier
from stickslip.analysis.reconciliation import choice_fits, mu_matching, ranking
from stickslip.forces.distributions import DEFAULT_SPEC, make_distribution
from stickslip.model import dynamics, laws
from stickslip.simulation.pooling import ESTIMATORS
from stickslip.simulation.replicas import draw_nodes, replica_generator, simulate
from stickslip.simulation.replicas import statistics_from_accumulators as _statistics

T_GRID = np.round(np.arange(0.1, 0.91, 0.1), 10)
SMALL = dict(intervals=20_000, burn_in=100, replicas=4, seed=3)


# -- force normalisation ------------------------------------------------------------------


def test_as_written_on_a_family_with_unit_raw_mean_gives_bit_identical_points():
    unit = simulate(T_GRID, mu=0.6438, distribution={"family": "uniform"}, **SMALL)
    written = simulate(T_GRID, mu=0.6438, distribution={"family": "uniform", "normalisation": "as-written"}, **SMALL)
    assert make_distribution({"family": "uniform", "normalisation": "as-written"}).mean == 1.0
    for name in unit.data_vars:
        np.testing.assert_array_equal(unit[name].values, written[name].values, err_msg=name)


def test_as_written_is_the_unit_mean_law_with_T_and_mu_rescaled_by_the_raw_mean():
    # Both readings draw the same raw variates Y. As written dV/dt = mu (T' - Y);
    # rescaled, with Y/m and at (T'/m, mu m), the same: the velocities agree to rounding.
    written = {**DEFAULT_SPEC, "normalisation": "as-written"}
    m = make_distribution(written).mean
    assert m == pytest.approx(0.97705, abs=1e-5)
    a = simulate([0.3, 0.6, 0.9], mu=0.6, distribution=written, **SMALL)
    b = simulate(np.array([0.3, 0.6, 0.9]) / m, mu=0.6 * m, distribution=DEFAULT_SPEC, **SMALL)
    for name in ("velocity_mean", "velocity_square_mean", "velocity_mean_nodes", "sliding_fraction"):
        np.testing.assert_allclose(a[name].values, b[name].values, rtol=1e-9, err_msg=name)
    assert not np.allclose(
        a["velocity_mean"].values,
        simulate([0.3, 0.6, 0.9], mu=0.6, distribution=DEFAULT_SPEC, **SMALL)["velocity_mean"].values,
    )


# -- estimators ---------------------------------------------------------------------------


def test_every_estimator_equals_the_time_average_at_constant_velocity():
    # T' = P' = 1 exactly: no force, so a particle sliding at 0.7 keeps 0.7.
    nodes = np.ones(1_001)
    velocity = np.array([[0.7]])
    acc = np.zeros((1, 1, dynamics.N_ACC))
    dynamics.advance(nodes.reshape(1, -1), np.array([1.0]), 0.8, 1.0, False, 10, velocity, acc)
    acc = acc[0]
    stats = _statistics(acc)
    for estimator, (mean, square, _) in ESTIMATORS.items():
        assert stats[mean][0] == pytest.approx(0.7, rel=1e-14), estimator
        assert stats[square][0] == pytest.approx(0.49, rel=1e-14), estimator
    assert acc[0, dynamics.ACC_NODES] == 990


@pytest.mark.parametrize("T", [0.3, 0.7])
def test_euler_converges_to_the_exact_kernel_for_every_estimator(T):
    distribution = make_distribution(DEFAULT_SPEC)
    nodes = draw_nodes(replica_generator(5, distribution, 0), distribution, 3_000)
    velocity = np.zeros((1, 1))
    acc = np.zeros((1, 1, dynamics.N_ACC))
    dynamics.advance(nodes.reshape(1, -1), np.array([T]), 1.0, 1.0, False, 100, velocity, acc)
    exact = _statistics(acc[0])
    errors = {name: [] for name, *_ in ESTIMATORS.values()}
    for dt in (1e-2, 1e-3, 1e-4):
        euler = _statistics(dynamics.euler_reference(nodes, T, 1.0, 1.0, False, 100, dt)[None, :])
        for name in errors:
            errors[name].append(abs(euler[name][0] / exact[name][0] - 1))
    for name, (e2, e3, e4) in errors.items():
        # Converging, not agreeing by chance: each tenfold smaller step cuts the error at least threefold.
        assert e4 < 1e-3 and e4 < e3 / 3 and e3 < e2 / 3, (name, e2, e3, e4)


# -- mu matching ---------------------------------------------------------------------------


@pytest.mark.parametrize("integrator", ["exact", "euler-0.1"])
def test_constants_along_mu_equal_a_refit_at_another_mu_for_every_reading(integrator):
    mu0, mu1 = 0.6438, 1.1
    fit_settings = {"T_min": 0.05, "T_max": 0.95, "bootstrap": 20, "seed": 0, "mu_s": None}
    settings = {
        "estimators": list(ESTIMATORS),
        "windows": [[0.05, 0.95], [0.2, 0.8]],
        "T_grids": {"odd": [0.1, 0.3, 0.5, 0.7, 0.9]},
        "bootstrap": 20,
    }
    records = {}
    for mu in (mu0, mu1):
        ds = simulate(T_GRID, mu=mu, integrator=integrator, **SMALL)
        parameters = {"mu": mu, "integrator": integrator}
        records[mu] = choice_fits.curve_fits(ds, parameters, fit_settings, settings)
    mu_s = curves.mu_s_of(fit_settings)
    checked = 0
    for at0, at1 in zip(records[mu0], records[mu1]):
        for eq1, eq2, navier_convention in itertools.product(*mu_matching.LAW_CONVENTIONS.values()):
            conventions = {"eq1": eq1, "eq2": eq2, "navier": navier_convention}
            predicted = mu_matching.constants_along_mu(at0, conventions, mu0, np.array([mu1]), mu_s)
            for name in mu_matching.COMPARED:
                refit = at1["constants"][conventions[mu_matching._LAW_OF_CONSTANT[name]]][name]["estimate"]
                # The identity is exact; the fits converge to ~1e-8, and c2's scaling uses the fitted beta.
                assert predicted[name]["estimate"][0] == pytest.approx(refit, rel=2e-6), (name, conventions)
                checked += 1
    assert checked == 3 * 2 * 2 * 8 * 5


# -- matching and ranking ---------------------------------------------------------------


PAPER = {name: (laws.PAPER_CONSTANTS[name], mu_matching.ROUNDING[name]) for name in mu_matching.COMPARED}


def test_match_counts_constants_within_rounding_and_measures_distance_in_rounding_units():
    values = {
        "alpha": [0.28, 0.2849, 0.286],
        "beta": [1.5, 1.5, 1.5],
        "c1": [0.51, 0.51, 0.51],
        "c2": [1.8, 1.8, 1.9],
        "slip_length": [0.2, 0.2, np.nan],
    }
    m = mu_matching.match(values, PAPER)
    np.testing.assert_array_equal(m["count"], [5, 5, 2])
    np.testing.assert_allclose(m["distance"][:2], [0.0, 0.0049 / 0.005], rtol=1e-9)
    assert np.isinf(m["distance"][2])  # a missing constant puts a reading infinitely far


def test_best_match_and_ranking_on_a_synthetic_table():
    mu = np.geomspace(0.1, 10, 401)
    # Reading A: c1 and lambda/d scale as mu, equal to the paper's at mu = 1; alpha, beta, c2 off.
    a = {
        "alpha": np.full_like(mu, 0.30),
        "beta": np.full_like(mu, 1.5),
        "c1": 0.51 * mu,
        "c2": np.full_like(mu, 1.2),
        "slip_length": 0.2 * mu,
    }
    # Reading B: all five match at mu = 1 except c2, which is 2 rounding units off.
    b = a | {"alpha": np.full_like(mu, 0.28), "c2": np.full_like(mu, 1.9)}
    # Reading C: like B but alpha off by 0.004 (still rounds): same count, larger distance.
    c = b | {"alpha": np.full_like(mu, 0.284)}
    found = {name: mu_matching.best_match(values, mu, PAPER) for name, values in (("A", a), ("B", b), ("C", c))}
    assert found["A"]["count"] == 3 and found["B"]["count"] == 4 and found["C"]["count"] == 4
    assert found["B"]["mu"] == pytest.approx(1.0, rel=1e-9)
    assert found["B"]["distance"] == pytest.approx(2.0, rel=1e-9)
    assert found["C"]["distance"] == pytest.approx(np.hypot(2.0, 0.8), rel=1e-9)
    # c1 = 0.51 mu rounds to 0.51 for |mu - 1| <= 0.005/0.51: the mu range is that, on the grid.
    low, high = found["B"]["mu_ranges"][0]
    assert 1 - 0.005 / 0.51 <= low <= 1.0 <= high <= 1 + 0.005 / 0.51
    ranked = ranking.rank([{"name": k, **v} for k, v in found.items()])
    assert [r["name"] for r in ranked] == ["B", "C", "A"] and [r["rank"] for r in ranked] == [1, 2, 3]


def test_fixed_yield_slip_length_is_the_closed_form_refit():
    T = T_GRID
    V = laws.velocity_navier_modified(T, 0.3, 0.4) * (1 + 0.01 * np.sin(7 * T))
    V_se = 0.02 * V + 1e-4
    mu0, mu_s = 0.6438, laws.JOP_MU_S
    for mu in (0.6438, 0.9, 1.5):
        direct = navier.fit_navier(T, V * mu / mu0, V_se * mu / mu0, mu_s / mu, T_range=(0.05, 0.95))
        closed = mu_matching.fixed_yield_slip_length(T, V, V_se, mu0, [mu], mu_s, (0.05, 0.95))[0]
        assert closed == pytest.approx(direct["slip_length"], rel=1e-12)


# -- goodness of fit ---------------------------------------------------------------------


def test_goodness_of_fit_is_near_one_for_the_right_law_with_noise_at_the_stated_SE():
    rng = np.random.default_rng(12)
    T = np.linspace(0.05, 0.95, 19)
    V_true = laws.velocity_force_law(T, 0.3, 0.6)
    V_se = 0.01 * V_true
    chi2_dof = []
    for _ in range(40):
        V = V_true + V_se * rng.standard_normal(T.size)
        pooled = {"V": V, "V_se": V_se, "theta": np.ones_like(T), "theta_se": np.ones_like(T)}
        fit = eq1_eq2.fit_eq1(T, V, V_se, "velocity-weighted")
        g = goodness.goodness_of_fit("velocity-weighted", fit, T, pooled)
        assert g["dof"] == 17 and g["max_relative_deviation"] < 0.05
        chi2_dof.append(g["chi2_dof"])
    # chi^2/dof of a correct model averages 1 with SD sqrt(2/17) ~ 0.34 per draw: the
    # mean of 40 draws lies within 0.34/sqrt(40)*4 ~ 0.22 of 1.
    assert abs(np.mean(chi2_dof) - 1) < 0.22
    # A wrong law (eq1 with alpha off by 30 %) is many standard errors away.
    wrong = {"success": True, "alpha": 0.39, "c1": 0.6}
    assert goodness.goodness_of_fit("velocity-weighted", wrong, T, pooled)["chi2_dof"] > 100


# -- the pipeline on a tiny reconciliation -----------------------------------------------


def test_the_mu_matching_the_paper_is_nan_where_beta_makes_c2_barely_move_with_mu():
    from stickslip.analysis.comparison.paper import _mu_matching

    # c2 ~ mu^(2 - beta): at beta = 1.5 the paper's 1.8 from 1.2 at mu = 0.6 needs mu = 0.6 * 1.5^2.
    assert _mu_matching("c2", 1.2, 1.5, 0.6) == pytest.approx(0.6 * 1.5**2)
    assert _mu_matching("c1", 0.255, 1.5, 0.6) == pytest.approx(1.2)
    # At beta = 2 no mu moves c2; just below, the mu would be past any float (it raised OverflowError).
    for beta in (2.0, np.float64(2.0), 2.0 - 1e-12, 2.0 + 1e-12, math.nan):
        assert math.isnan(_mu_matching("c2", 1.2, beta, 0.6)), beta
    assert math.isnan(_mu_matching("c2", math.nan, 1.5, 0.6))
