"""The scan summary's checks on synthetic runs: mu scaling, yield stress, Coulomb limit, and its figure."""

import json

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import xarray as xr

from stickslip.analysis.checks import summary
from stickslip.figures import scans, style
from stickslip.model import laws
from stickslip.model.constants import REPORTED
from stickslip.products.datasets import add_pooled_statistics

CUT = {"family": "mueth", "truncate": [0.5, None]}


def _run(T, velocity_mean, *, sliding=None, spec=None, mu=0.5, variance=0.6):
    """A one-curve run dataset with the variables the summary reads."""
    velocity_mean = np.asarray(velocity_mean, dtype=float)
    replicas = velocity_mean.shape[1]
    ds = xr.Dataset(
        {
            "velocity_mean": (("T", "replica"), velocity_mean),
            "velocity_square_mean": (("T", "replica"), 2 * velocity_mean**2),
            "sliding_fraction": (("T", "replica"), np.ones_like(velocity_mean) if sliding is None else sliding),
        },
        coords={
            "T": T,
            "replica": np.arange(replicas),
            "distribution": "d",
            "fluctuating": "P",
            "tau": 1.0,
            "mu": mu,
            "intervals": 1000,
            "burn_in": 0,
            "replicas": replicas,
            "seed": 0,
            "distribution_variance": variance,
            "distribution_spec": json.dumps(spec or {"family": "exponential"}),
        },
        attrs={"run": "synthetic"},
    )
    return add_pooled_statistics(ds)


def _table(mu, c1):
    """A constants table along mu where c1 is given and every other constant scales exactly."""
    mu = np.asarray(mu, dtype=float)
    beta = 1.5
    columns = {
        "alpha": 0.3 + 0 * mu,
        "beta": beta + 0 * mu,
        "c1": np.asarray(c1, dtype=float),
        "c2": 1.2 * mu ** (2 - beta),
        "slip_length": 0.2 * mu,
        "T_yield": 0.1 + 0 * mu,
    }
    estimate = np.column_stack([columns[name] for name in REPORTED])
    dims = ("mu", "constant")
    return xr.Dataset(
        {"estimate": (dims, estimate), "ci_low": (dims, 0.98 * estimate), "ci_high": (dims, 1.02 * estimate)},
        coords={"mu": mu, "constant": list(REPORTED)},
    )


def test_mu_scaling_holds_when_the_constants_scale_and_fails_when_not():
    mu = [0.4, 0.8, 1.6]
    result = summary.mu_scaling(_table(mu, [0.9 * m for m in mu]))
    assert result["holds"] and result["max_relative_spread"] == pytest.approx(0, abs=1e-12)
    quantities = result["groups"][0]["quantities"]
    assert quantities["c1"]["scaled"] == pytest.approx([0.9] * 3)
    assert quantities["c2"]["scaled"] == pytest.approx([1.2] * 3)

    broken = summary.mu_scaling(_table(mu, [0.9, 0.9, 0.9]))
    assert not broken["holds"] and broken["groups"][0]["quantities"]["c1"]["intervals_overlap"] is False
    assert summary.mu_scaling(_table(mu, mu).isel(mu=0, drop=True)) is None


def _mu_tau_table(mu, tau, power_of_tau=1.0):
    """A constants table on (mu, tau): every constant scales exactly with mu tau**power_of_tau (1: the true law)."""
    mu, tau = np.asarray(mu, dtype=float), np.asarray(tau, dtype=float)
    s = mu[:, None] * tau[None, :] ** power_of_tau
    beta = 1.5
    columns = {
        "alpha": 0.3 + 0 * s,
        "beta": beta + 0 * s,
        "c1": 0.9 * s,
        "c2": 1.2 * s ** (2 - beta),
        "slip_length": 0.2 * s,
        "T_yield": 0.1 + 0 * s,
    }
    estimate = np.stack([columns[name] for name in REPORTED], axis=-1)
    dims = ("mu", "tau", "constant")
    return xr.Dataset(
        {"estimate": (dims, estimate), "ci_low": (dims, 0.98 * estimate), "ci_high": (dims, 1.02 * estimate)},
        coords={"mu": mu, "tau": tau, "constant": list(REPORTED)},
    )


def test_the_scaling_is_checked_in_mu_tau_along_both_axes():
    result = summary.mu_scaling(_mu_tau_table([0.5, 1.0], [0.5, 1.0, 2.0]))
    assert result["axes"] == ["mu", "tau"] and result["holds"]
    (group,) = result["groups"]
    assert group["mu_tau"] == pytest.approx([0.25, 0.5, 1.0, 0.5, 1.0, 2.0])
    c1 = group["quantities"]["c1"]
    assert c1["scaled"] == pytest.approx([0.9] * 6) and all(c1["predicted_inside"])
    assert c1["predicted"] == pytest.approx(0.9 * np.array(group["mu_tau"]))
    c2 = group["quantities"]["c2"]
    assert c2["scaled"] == pytest.approx([1.2] * 6)
    # Constants that scale with mu alone, not with tau: the check fails, and says where.
    wrong = summary.mu_scaling(_mu_tau_table([0.5, 1.0], [0.5, 1.0, 2.0], power_of_tau=0.0))
    assert not wrong["holds"]
    quantities = wrong["groups"][0]["quantities"]
    assert not all(quantities["c1"]["predicted_inside"]) and all(quantities["alpha"]["predicted_inside"])


def test_along_tau_alone_the_summary_says_the_constants_move_as_predicted():
    from stickslip.reports import summary as report

    table = _mu_tau_table([0.6438], [0.5, 1.0, 2.0]).isel(mu=0, drop=True)
    scaling = summary.mu_scaling(table)
    assert scaling["axes"] == ["tau"] and scaling["holds"]
    trends = summary.axis_trends(table)
    c1 = next(t for t in trends if t["constant"] == "c1")
    alpha = next(t for t in trends if t["constant"] == "alpha")
    assert c1["intervals_overlap"] is False  # it changes beyond its intervals ...
    assert report.trend_verdict(c1, scaling) == "moves as μτ predicts (holds)"  # ... as it must
    assert report.trend_verdict(alpha, scaling) == "yes"
    text = "\n".join(str(block) for block in report.scaling_section(scaling))
    assert "Scaling holds" in text and "τ = 0.5" in text and "∝ (μτ)^(2−β)" in text


def test_the_same_seed_at_mu_tau_fixed_gives_the_same_curve_and_half_mu_half_velocity():
    import stickslip

    T = [0.3, 0.7]
    kwargs = dict(intervals=2000, replicas=2, seed=5, burn_in=100)
    one = stickslip.simulate(T, mu=1.0, tau=1.0, **kwargs)
    other = stickslip.simulate(T, mu=0.5, tau=2.0, **kwargs)
    half = stickslip.simulate(T, mu=0.5, tau=1.0, **kwargs)
    for name in ("velocity_mean", "velocity_square_mean"):
        np.testing.assert_array_equal(one[name].values, other[name].values)
    # Halving mu tau halves V' and quarters <V'^2>: exact, a power of two.
    np.testing.assert_array_equal(half["velocity_mean"].values, 0.5 * one["velocity_mean"].values)
    np.testing.assert_array_equal(half["velocity_square_mean"].values, 0.25 * one["velocity_square_mean"].values)


@pytest.mark.parametrize("stuck_up_to, agrees", [(0.3, True), (0.4, False)])
def test_yield_check_measures_the_largest_T_without_sliding(stuck_up_to, agrees):
    T = np.array([0.2, 0.3, 0.4, 0.5])
    sliding = np.where(T[:, None] <= stuck_up_to, 0.0, 0.1) * np.ones((1, 3))
    (row,) = summary.yield_check(_run(T, np.where(sliding > 0, 0.1, 0.0), sliding=sliding, spec=CUT))
    assert row["measured_yield"] == stuck_up_to and row["agrees"] is agrees
    assert row["first_sliding"] == pytest.approx(stuck_up_to + 0.1)
    assert row["stuck_below_prediction"]
    assert row["should_slide_but_stuck"] == ([] if agrees else [0.4])
    assert row["verdict"] == ("agrees" if agrees else "disagrees")


def test_staying_stuck_where_no_node_can_start_a_slide_is_a_pseudo_yield():
    # Default forces, no cut-off: at T' = 1e-4 a node below T' has probability ~1e-4, so in 3 x 1000 intervals
    # about 0.2 are expected, and staying stuck there is chance, not a yield.
    T = np.array([1e-4, 0.3, 0.5])
    sliding = np.array([[0.0], [0.1], [0.2]]) * np.ones((1, 3))
    (row,) = summary.yield_check(_run(T, sliding, sliding=sliding, spec={"family": "mueth"}))
    assert row["predicted_yield"] == 0 and row["measured_yield"] == 1e-4
    assert row["expected_triggers"][0] < 1 and row["verdict"] == "pseudo-yield (finite sample)"


def test_coulomb_limit_extrapolates_to_the_exact_value():
    mu, variance = 0.5, 0.6
    limit = laws.coulomb_limit(mu, variance)
    assert limit == 0.15 and laws.coulomb_limit(0.6438, 0.63882) == pytest.approx(0.3194 * 0.6438, rel=1e-3)
    T = np.array([0.5, 0.9, 0.95, 0.96, 0.97, 0.98, 0.99])
    gap = 1 - T
    rng = np.random.default_rng(0)
    V = (limit / gap - 0.2)[:, None] * (1 + 0.01 * rng.standard_normal((T.size, 8)))
    (curve,) = summary.coulomb_limit_checks(_run(T, V, mu=mu, variance=variance))
    assert curve["limit"] == limit and curve["T_max"] == 0.99
    assert curve["extrapolated"]["n_points"] == 5 and curve["limit_inside_ci"]
    assert curve["extrapolated"]["slope"] == pytest.approx(-0.2, rel=0.2)
    assert curve["product_at_T_max"] == pytest.approx(limit - 0.2 * 0.01, rel=0.02)
    assert set(curve) >= {"label", "T", "V", "V_se", "limit"}  # what figure_coulomb_limit takes


def test_figure_constants_draws_one_series_per_value_of_another_axis(tmp_path):
    names = ["alpha", "beta", "c1"]
    estimate = np.random.default_rng(1).uniform(0.5, 1.5, (3, 2, len(names)))
    dims = ("distribution", "fluctuating", "constant")
    table = xr.Dataset(
        {"estimate": (dims, estimate), "ci_low": (dims, 0.9 * estimate), "ci_high": (dims, 1.1 * estimate)},
        coords={"distribution": ["mueth", "exponential", "uniform"], "fluctuating": ["P", "T"], "constant": names},
    )
    fig = scans.figure_constants(table, "distribution")
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert sorted(labels) == ["fluctuating=P", "fluctuating=T", "paper"]
    assert len(fig.axes[0].containers) == 2
    pdf, png = style.save_figure(fig, tmp_path / "constants")
    assert png.read_bytes()[:4] == b"\x89PNG" and pdf.read_bytes()[:4] == b"%PDF"
