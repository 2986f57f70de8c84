"""Tests of stickslip.analysis.checks.limits, the limits law and its fitter.

Exact answers where there is one (power laws, the law's two limits, the
exponents of each family); a fit to synthetic data with noise at a known
standard error, judged against the covariance that noise implies; one short
simulation whose tolerance comes from its measured standard error.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi2 as chi2_dist

from stickslip.analysis.checks import limits, limits_product
from stickslip.analysis.fitting import limits_law
from stickslip.forces.distributions import make_distribution
from stickslip.model import asymptotics, laws
from stickslip.reports.limits import limits_markdown
from stickslip.simulation.replicas import simulate

MU = 0.6438
TRUE_LAW = {"K0": 0.7, "K1": 0.5 * 0.63882, "gamma": 1.8, "n": 3.0}
T_GRID = np.array([0.01, 0.02, 0.04, 0.08, 0.16, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95])


# --------------------------------------------------------------------------
# local exponents
# --------------------------------------------------------------------------
def test_local_exponents_exact_on_a_power_law():
    x = np.array([0.01, 0.013, 0.05, 0.07, 0.3, 0.9])  # uneven on purpose
    x_mid, slope = limits.local_exponents(x, 3.7 * x**2.5)
    np.testing.assert_allclose(slope, 2.5, rtol=1e-12)
    np.testing.assert_allclose(x_mid, np.sqrt(x[1:] * x[:-1]), rtol=1e-15)


def test_local_exponents_nan_where_not_positive():
    _, slope = limits.local_exponents([0.1, 0.2, 0.4], [1.0, 0.0, 2.0])
    assert np.isnan(slope).all()


def test_bootstrap_local_exponents_exact_without_noise():
    # identical replicas: theta' = B T'^m exactly, V' = A T'^n, so beta = m/n and every SE is 0
    T = np.array([0.01, 0.02, 0.05, 0.1, 0.2])
    V = 2.0 * T**3
    theta = 5.0 * T**4
    vm = np.repeat(V[:, None], 6, axis=1)
    vsq = np.repeat((theta + V**2)[:, None], 6, axis=1)
    out = limits.bootstrap_local_exponents(T, vm, vsq, n_boot=50, seed=1)
    np.testing.assert_allclose(out["velocity"], 3.0, rtol=1e-10)
    np.testing.assert_allclose(out["temperature"], 4.0, rtol=1e-8)
    np.testing.assert_allclose(out["beta"], 4.0 / 3.0, rtol=1e-8)
    np.testing.assert_allclose(out["velocity_se"], 0.0, atol=1e-10)


def test_bootstrap_local_exponents_se_matches_the_replica_noise():
    # independent log-normal replica noise s at every T': the slope between two
    # points has SE sqrt(2) s/sqrt(R)/ln(ratio); the bootstrap std must match
    # within its own sampling error (relative ~ 1/sqrt(2 R) for R replicas).
    rng = np.random.default_rng(7)
    T = np.array([0.01, 0.02])
    R, s = 400, 0.05
    V = 2.0 * T[:, None] ** 3 * np.exp(s * rng.standard_normal((2, R)))
    out = limits.bootstrap_local_exponents(T, V, V**2 * 1.5, n_boot=400, seed=2)
    expected = math.sqrt(2) * s / math.sqrt(R) / math.log(2.0)
    assert out["velocity_se"][0] == pytest.approx(expected, rel=4 / math.sqrt(2 * R) + 4 / math.sqrt(2 * 400))


# --------------------------------------------------------------------------
# small-force exponent per family and the predicted powers
# --------------------------------------------------------------------------
@pytest.mark.parametrize(
    "spec, k",
    [
        ({"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}, 1.0),
        ({"family": "mueth", "b": 1.0}, 3.0),
        ({"family": "exponential"}, 1.0),
        ({"family": "halfnormal"}, 1.0),
        ({"family": "uniform", "low": 0.0, "high": 2.0}, 1.0),
        ({"family": "gamma", "k": 2.0}, 2.0),
        ({"family": "gamma", "k": 0.5}, 0.5),
        ({"family": "exponential", "truncate": [None, 3.0]}, 1.0),
    ],
)
def test_small_force_exponent_per_family(spec, k):
    out = asymptotics.small_force_exponent(spec)
    assert out["k"] == k
    assert out["yield_T"] is None


@pytest.mark.parametrize(
    "spec",
    [
        {"family": "uniform", "low": 0.5, "high": 2.0},
        {"family": "exponential", "truncate": [0.1, None]},
        {"family": "constant"},
    ],
)
def test_positive_lower_support_is_a_yield_stress(spec):
    out = asymptotics.small_force_exponent(spec)
    assert out["k"] is None
    assert out["yield_T"] == make_distribution(spec).support[0] > 0


def test_the_yield_of_a_cut_off_is_where_no_node_can_start_a_slide():
    lower = make_distribution({"family": "mueth", "truncate": [0.5, None]})
    upper = make_distribution({"family": "mueth", "truncate": [None, 2.0]})
    default = make_distribution({"family": "mueth"})
    low, high = lower.support[0], upper.support[1]
    # P fluctuating: the lower end of P'; T fluctuating: 1 over the upper end of X
    assert asymptotics.predicted_yield(lower, "P") == low == pytest.approx(0.3725, abs=1e-4)
    assert asymptotics.predicted_yield(upper, "T") == 1 / high
    assert asymptotics.predicted_yield(lower, "T") == asymptotics.predicted_yield(upper, "P") == 0
    assert asymptotics.predicted_yield(default, "P") == asymptotics.predicted_yield(default, "T") == 0
    # Up to the yield no node can start a slide, just above it some can
    for d, fluctuating, yield_T in ((lower, "P", low), (upper, "T", 1 / high)):
        probability = asymptotics.trigger_probability(d, yield_T * np.array([0.5, 1 - 1e-9, 1 + 1e-6]), fluctuating)
        assert probability[0] == probability[1] == 0 < probability[2]
    # small_force_exponent reports the same yield (None where there is none), and then no k
    assert asymptotics.small_force_exponent(upper, "T")["yield_T"] == 1 / high
    assert asymptotics.small_force_exponent(upper, "T")["k"] is None
    assert asymptotics.small_force_exponent(lower, "T")["yield_T"] is None
    assert asymptotics.small_force_exponent(upper, "P")["yield_T"] is None


def test_tangential_fluctuations_have_no_small_force_exponent():
    assert asymptotics.small_force_exponent({"family": "exponential"}, "T")["k"] is None


@pytest.mark.parametrize(
    "k, n_v, n_t, events_v, events_t",
    [
        (1.0, 3.0, 4.0, "pair", "pair"),
        (2.0, 5.0, 6.0, "pair+single (log)", "pair"),
        (2.5, 5.5, 7.0, "single", "pair"),
        (3.0, 6.0, 8.0, "single", "pair+single (log)"),
        (4.0, 7.0, 9.0, "single", "single"),
    ],
)
def test_predicted_exponents(k, n_v, n_t, events_v, events_t):
    p = asymptotics.predicted_exponents(k)
    assert (p["velocity"], p["temperature"]) == (n_v, n_t)
    assert p["beta"] == pytest.approx(n_t / n_v, rel=1e-15)
    assert p["mu_power"] == pytest.approx(2 - n_t / n_v, rel=1e-15)
    assert (p["velocity_events"], p["temperature_events"]) == (events_v, events_t)


# --------------------------------------------------------------------------
# the limits law and its fitter
# --------------------------------------------------------------------------
def test_limits_law_coulomb_limit_is_exact():
    p = TRUE_LAW
    for nominal in (1e-3, 1e-6, 1e-9):
        T = 1.0 - nominal
        gap = 1.0 - T  # the gap the float T really has
        product = laws.velocity_limits_law(T, MU, p["K0"], p["K1"], p["gamma"], p["n"]) * gap
        # V'(1 - T')/mu = K(T') T'^n: K - K1 = (K0 - K1) gap^gamma, T'^n = 1 - n gap + ...
        bound = MU * (abs(p["K0"] - p["K1"]) * gap ** p["gamma"] + p["K1"] * p["n"] * gap)
        assert abs(product - MU * p["K1"]) <= bound * (1 + 1e-6)
    T = 1.0 - 1e-12
    assert laws.velocity_limits_law(T, MU, **p) * (1.0 - T) == pytest.approx(MU * p["K1"], rel=1e-9)


def test_limits_law_small_force_power_is_n():
    p = TRUE_LAW | {"n": 5.0}
    T = np.array([1e-7, 2e-7])
    _, slope = limits.local_exponents(T, laws.velocity_limits_law(T, MU, **p))
    # d ln V/d ln T' = n + O(T'): corrections of order 1e-6 here
    assert slope[0] == pytest.approx(5.0, abs=1e-5)
    assert laws.velocity_limits_law(1e-7, MU, **p) / (MU * p["K0"] * 1e-35) == pytest.approx(1.0, rel=1e-5)


def test_fit_limits_law_exact_data():
    p = TRUE_LAW
    V = laws.velocity_limits_law(T_GRID, MU, **p)
    fit = limits_law.fit_limits_law(T_GRID, V, 0.01 * V, mu=MU, K1=p["K1"], n=p["n"])
    assert fit["success"], fit["reason"]
    assert fit["K0"] == pytest.approx(p["K0"], rel=1e-6)
    assert fit["gamma"] == pytest.approx(p["gamma"], rel=1e-6)
    assert fit["chi2"] < 1e-12
    assert (fit["n_points"], fit["dof"], fit["K1"], fit["n"]) == (T_GRID.size, T_GRID.size - 2, p["K1"], p["n"])


def test_fit_limits_law_recovers_parameters_within_their_noise():
    p = TRUE_LAW
    V_true = laws.velocity_limits_law(T_GRID, MU, **p)
    se = 0.02 * V_true
    # covariance of (ln K0, ln gamma) from the Jacobian at the truth: the
    # tolerance is what noise of this SE implies, not a guess
    eps = 1e-6

    def model(lk0, lg):
        return laws.velocity_limits_law(T_GRID, MU, math.exp(lk0), p["K1"], math.exp(lg), p["n"]) / se

    l0 = (math.log(p["K0"]), math.log(p["gamma"]))
    J = np.column_stack(
        [
            (model(l0[0] + eps, l0[1]) - model(l0[0] - eps, l0[1])) / (2 * eps),
            (model(l0[0], l0[1] + eps) - model(l0[0], l0[1] - eps)) / (2 * eps),
        ]
    )
    sd = np.sqrt(np.diag(np.linalg.inv(J.T @ J)))
    rng = np.random.default_rng(20260101)
    for _ in range(5):
        V = V_true + se * rng.standard_normal(T_GRID.size)
        fit = limits_law.fit_limits_law(T_GRID, V, se, mu=MU, K1=p["K1"], n=p["n"])
        assert fit["success"], fit["reason"]
        assert abs(math.log(fit["K0"]) - l0[0]) < 4 * sd[0]
        assert abs(math.log(fit["gamma"]) - l0[1]) < 4 * sd[1]
        assert fit["chi2"] < chi2_dist.ppf(0.9999, fit["dof"])


def test_fit_limits_law_window_and_too_few_points():
    p = TRUE_LAW
    V = laws.velocity_limits_law(T_GRID, MU, **p)
    fit = limits_law.fit_limits_law(T_GRID, V, 0.01 * V, mu=MU, K1=p["K1"], n=p["n"], T_range=(0.2, 0.8))
    assert fit["n_points"] == int(((T_GRID >= 0.2) & (T_GRID <= 0.8)).sum())
    assert fit["K0"] == pytest.approx(p["K0"], rel=1e-5)
    few = limits_law.fit_limits_law(T_GRID[:2], V[:2], 0.01 * V[:2], mu=MU, K1=p["K1"], n=p["n"])
    assert not few["success"] and math.isnan(few["K0"])


# --------------------------------------------------------------------------
# eq1 at T' -> 1
# --------------------------------------------------------------------------
def test_eq1_limit_report():
    alpha, c1, variance = 0.28, 0.51, 0.63882
    report = limits.eq1_limit_report(alpha, c1, mu=MU, variance=variance, tau=1.0)
    assert report["alpha_c1"] == pytest.approx(alpha * c1, rel=1e-15)
    assert report["exact"] == pytest.approx(0.5 * MU * variance, rel=1e-15)
    assert report["ratio"] == pytest.approx(alpha * c1 / (0.5 * MU * variance), rel=1e-15)
    # eq1 itself tends to alpha c1: V'(1 - T') at 1 - T' = 1e-7, corrections O(1e-7/alpha)
    gap = 1e-7
    assert laws.velocity_force_law(1 - gap, alpha, c1) * gap == pytest.approx(alpha * c1, rel=1e-6)
    # the forced c1 honours the limit exactly
    forced = limits.eq1_limit_report(alpha, report["c1_forced"], mu=MU, variance=variance)
    assert forced["ratio"] == pytest.approx(1.0, rel=1e-14)


def test_compare_laws_flags_points_outside_the_window():
    p = TRUE_LAW
    V = laws.velocity_limits_law(T_GRID, MU, **p)
    out = limits.compare_laws(T_GRID, V, 0.01 * V, mu=MU, K1=p["K1"], n=p["n"], window=(0.2, 0.8))
    window = out["limits_law"]["window"]
    np.testing.assert_array_equal(window["outside"], (T_GRID < 0.2) | (T_GRID > 0.8))
    # exact data: the law extrapolates exactly, eq1 cannot have the T'^3 tail
    np.testing.assert_allclose(window["relative_error"], 0.0, atol=1e-6)
    assert abs(out["eq1"]["window"]["relative_error"][0]) > 0.1


# --------------------------------------------------------------------------
# one short simulation
# --------------------------------------------------------------------------
def test_simulated_velocity_exponent_near_three_for_exponential_forces():
    # exponential forces, k = 1: <V'> ~ mu T'^3 at small T'. Corrections are
    # O(T'^(1/2)) (the deceleration after a pair lasts ~ sqrt(T')): measured
    # in the small-force scan (16 x 4e6 intervals) the local exponent is
    # about 3.1 at T' = 0.012 and 3.14 at T' = 0.028, so 0.25 covers the bias here,
    # and 4 bootstrap SEs the noise (measured: 3.122 +- 0.009 with these
    # replicas, intervals and seed).
    spec = {"family": "exponential"}
    n_v = asymptotics.predicted_exponents(asymptotics.small_force_exponent(spec)["k"])["velocity"]
    assert n_v == 3.0
    ds = simulate([0.02, 0.04], mu=MU, distribution=spec, intervals=1_000_000, replicas=8, seed=11)
    out = limits.bootstrap_local_exponents(
        ds["T"].values, ds["velocity_mean"].values, ds["velocity_square_mean"].values, n_boot=200, seed=0
    )
    slope, se = out["velocity"][0], out["velocity_se"][0]
    assert se < 0.1
    assert abs(slope - n_v) < 0.25 + 4 * se
    # and clearly not the single-node power k + 3 = 4 or the pair power of k = 2 (5)
    assert slope < 3.5


def test_geometric_limits_law_limits_and_fit():
    p = TRUE_LAW
    T = 1.0 - 1e-9
    V = laws.velocity_limits_law(T, MU, p["K0"], p["K1"], p["gamma"], p["n"], "geometric")
    assert V * (1.0 - T) == pytest.approx(MU * p["K1"], rel=1e-7)
    assert laws.velocity_limits_law(1e-8, MU, p["K0"], p["K1"], p["gamma"], p["n"], "geometric") == pytest.approx(
        MU * p["K0"] * 1e-24, rel=1e-6
    )
    V = laws.velocity_limits_law(T_GRID, MU, p["K0"], p["K1"], p["gamma"], p["n"], "geometric")
    fit = limits_law.fit_limits_law(T_GRID, V, 0.01 * V, mu=MU, K1=p["K1"], n=p["n"], form="geometric")
    assert fit["success"], fit["reason"]
    assert (fit["K0"], fit["gamma"]) == (pytest.approx(p["K0"], rel=1e-6), pytest.approx(p["gamma"], rel=1e-6))


def test_extrapolate_to_zero_is_exact_for_a_sqrt_correction():
    T_mid = np.array([0.01, 0.02, 0.04, 0.08, 0.2])
    y = 3.0 + 0.7 * np.sqrt(T_mid)
    assert limits.extrapolate_to_zero(T_mid, y) == pytest.approx(3.0, rel=1e-12)
    both = limits.extrapolate_to_zero(T_mid, np.stack([y, 2 * y]))
    np.testing.assert_allclose(both, [3.0, 6.0], rtol=1e-12)
    assert np.isnan(limits.extrapolate_to_zero(T_mid[:2], y[:2]))


def test_sqrt_limits_law_limits_and_fit():
    p = TRUE_LAW
    T = 1.0 - 1e-9
    V = laws.velocity_limits_law(T, MU, p["K0"], p["K1"], p["gamma"], p["n"], "sqrt")
    assert V * (1.0 - T) == pytest.approx(MU * p["K1"], rel=1e-7)
    # K(T') = K0 - gamma (K0 - K1) T'^(1/2) + ...: the power n is unchanged at T' -> 0
    assert laws.velocity_limits_law(1e-12, MU, p["K0"], p["K1"], p["gamma"], p["n"], "sqrt") == pytest.approx(
        MU * p["K0"] * 1e-36, rel=1e-5
    )
    V = laws.velocity_limits_law(T_GRID, MU, p["K0"], p["K1"], p["gamma"], p["n"], "sqrt")
    fit = limits_law.fit_limits_law(T_GRID, V, 0.01 * V, mu=MU, K1=p["K1"], n=p["n"], form="sqrt")
    assert fit["success"], fit["reason"]
    assert (fit["K0"], fit["gamma"]) == (pytest.approx(p["K0"], rel=1e-6), pytest.approx(p["gamma"], rel=1e-6))


# --------------------------------------------------------------------------
# a whole (synthetic) run: report, dataset, figures
# --------------------------------------------------------------------------
def _synthetic_run(rng):
    """A run dataset of two curves whose replicas follow the linear limits law with 1 % noise."""
    import json

    import xarray as xr

    T = np.array([0.01, 0.02, 0.05, 0.1, 0.2, 0.4, 0.6, 0.8, 0.9])
    R = 8
    labels = {"mueth": {"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}, "gamma2": {"family": "gamma", "k": 2.0}}
    vm, vsq = [], []
    for spec in labels.values():
        d = make_distribution(spec)
        n = asymptotics.predicted_exponents(asymptotics.small_force_exponent(d)["k"])["velocity"]
        V = laws.velocity_limits_law(T, MU, 0.5, 0.5 * d.variance, 1.0, n)
        noisy = V[:, None] * (1 + 0.01 * rng.standard_normal((T.size, R)))
        vm.append(noisy)
        vsq.append(2.0 * noisy**2)
    ds = xr.Dataset(
        {
            "velocity_mean": (("distribution", "T", "replica"), np.array(vm)),
            "velocity_square_mean": (("distribution", "T", "replica"), np.array(vsq)),
        },
        coords={
            "distribution": list(labels),
            "T": T,
            "replica": np.arange(R),
            "distribution_spec": (
                "distribution",
                [json.dumps(make_distribution(s).spec, sort_keys=True) for s in labels.values()],
            ),
            "fluctuating": "P",
            "tau": 1.0,
            "mu": MU,
            "intervals": 1000,
            "burn_in": 10,
            "replicas": R,
            "seed": 0,
        },
    )
    return ds


def test_analyse_run_report_dataset_and_figures(tmp_path):
    import json

    from stickslip import netcdf, storage
    from stickslip.figures import scans, style

    ds = _synthetic_run(np.random.default_rng(3))
    result = limits.analyse_run(ds, {"window": [0.2, 0.8], "bootstrap": 50, "seed": 0})
    assert [c["small_force"]["k"] for c in result["curves"]] == [1.0, 2.0]
    # the linear limits law generated the data: its all-points fit must be acceptable
    for c in result["curves"]:
        fit = c["laws"]["limits_law"]["all"]
        assert fit["chi2_dof"] < chi2_dist.ppf(0.9999, fit["fit"]["dof"]) / fit["fit"]["dof"]
    text = limits_markdown(result)
    assert "## Local exponents: distribution=gamma2" in text
    out = limits_product.limits_dataset(result, {"name": "synthetic"})
    assert out.sizes == {"curve": 2, "T": 9, "pair": 8, "law": len(limits.LAW_FORMULAS), "fit_range": 2}
    for name, var in out.data_vars.items():
        assert var.attrs.get("long_name") and var.attrs.get("units") == "1", name
    netcdf.write_dataset(out, tmp_path / "limits.nc")
    assert netcdf.read_dataset(tmp_path / "limits.nc")["velocity_exponent"].dims == ("curve", "pair")
    storage.write_json(limits_product.to_json(result), tmp_path / "limits.json")
    back = json.loads((tmp_path / "limits.json").read_text())
    exponents = [
        {
            "label": c["label"],
            **{k: c["local_exponents"][k] for k in ("T_mid", "velocity", "velocity_se", "beta", "beta_se")},
            "predicted_velocity": c["predicted"]["velocity"],
            "predicted_beta": c["predicted"]["beta"],
        }
        for c in back["curves"]
    ]
    law_curves = [
        {
            "label": c["label"],
            "mu": MU,
            "T": c["pooled"]["T"],
            "V": c["pooled"]["V"],
            "V_se": c["pooled"]["V_se"],
            "laws": [
                {
                    "name": "eq1",
                    "form": None,
                    "params": {k: c["laws"]["eq1"]["window"]["fit"][k] for k in ("alpha", "c1")},
                    "z": c["laws"]["eq1"]["window"]["z"],
                },
                {
                    "name": "limits_law",
                    "form": "linear",
                    "params": {k: c["laws"]["limits_law"]["window"]["fit"][k] for k in ("K0", "K1", "gamma", "n")},
                    "z": c["laws"]["limits_law"]["window"]["z"],
                },
            ],
        }
        for c in back["curves"]
    ]
    paths = style.save_figure(scans.figure_local_exponents(exponents), tmp_path / "local_exponents")
    paths += style.save_figure(scans.figure_limits_law(law_curves, [0.2, 0.8]), tmp_path / "limits_law")
    assert all(p.stat().st_size > 1000 for p in paths)

    # The figures' inputs read from limits.nc are those of the analysis (JSON's null is NaN there).
    def floats(x):
        return np.asarray(x, dtype=float)

    nc_exponents, nc_laws, window = limits_product.figure_data(netcdf.read_dataset(tmp_path / "limits.nc"))
    assert window == [0.2, 0.8]
    for from_json, from_nc in zip(exponents, nc_exponents, strict=True):
        assert from_json["label"] == from_nc["label"]
        for key in ("T_mid", "velocity", "velocity_se", "beta", "beta_se", "predicted_velocity", "predicted_beta"):
            np.testing.assert_array_equal(floats(from_json[key]), floats(from_nc[key]))
    for from_json, from_nc in zip(law_curves, nc_laws, strict=True):
        assert [law["name"] for law in from_nc["laws"]] == list(limits.LAW_FORMULAS)
        np.testing.assert_array_equal(floats(from_json["V"]), from_nc["V"])
        for law in from_json["laws"]:
            (same,) = (other for other in from_nc["laws"] if other["name"] == law["name"])
            assert same["form"] == law["form"]
            np.testing.assert_array_equal(floats(same["z"]), floats(law["z"]))
            assert same["params"].keys() == law["params"].keys()
            np.testing.assert_array_equal(floats(list(same["params"].values())), floats(list(law["params"].values())))


def test_the_limits_are_the_same_to_the_bit_in_one_process_or_two(tmp_path):
    from stickslip import storage

    ds = _synthetic_run(np.random.default_rng(3))
    settings = {"window": [0.2, 0.8], "bootstrap": 50, "seed": 0}
    one, two = limits.analyse_run(ds, settings, workers=1), limits.analyse_run(ds, settings, workers=2)
    assert len(one["curves"]) == 2 and [c["label"] for c in two["curves"]] == [c["label"] for c in one["curves"]]
    storage.write_json(limits_product.to_json(one), tmp_path / "one.json")
    storage.write_json(limits_product.to_json(two), tmp_path / "two.json")
    assert (tmp_path / "one.json").read_bytes() == (tmp_path / "two.json").read_bytes()
    a, b = limits_product.limits_dataset(one, settings), limits_product.limits_dataset(two, settings)
    for name in [*a.data_vars, *a.coords]:
        # Numbers byte for byte (NaN and -0.0 as they are); labels (objects) by value.
        if a[name].dtype.kind == "O":
            assert a[name].values.tolist() == b[name].values.tolist(), name
        else:
            assert a[name].values.tobytes() == b[name].values.tobytes(), name


def _start_one_at_a_time(T, V, w, mu, K1, n, form):
    """The grid start of the limits law, each candidate evaluated alone (the reference the fit's start must equal)."""
    best = (math.inf, math.nan, math.nan)
    for gamma in np.geomspace(0.02, 50.0, 64):
        if form != "geometric":
            a = laws.velocity_limits_law(T, mu, 0.0, K1, gamma, n, form)
            b = laws.velocity_limits_law(T, mu, 1.0, K1, gamma, n, form) - a
            wb = w * b
            K0 = float(np.dot(wb, w * (V - a)) / np.dot(wb, wb))
            candidates = [K0] if K0 > 0 else []
        else:
            candidates = K1 * np.geomspace(1e-3, 1e3, 61)
        for K0 in candidates:
            chi2 = float(np.sum((w * (laws.velocity_limits_law(T, mu, K0, K1, gamma, n, form) - V)) ** 2))
            if chi2 < best[0]:
                best = (chi2, K0, gamma)
    return best[1], best[2]


@pytest.mark.parametrize("form", ["linear", "geometric", "sqrt"])
def test_the_limits_law_fit_starts_where_the_one_at_a_time_grid_does(form):
    p = TRUE_LAW
    rng = np.random.default_rng(11)
    V_true = laws.velocity_limits_law(T_GRID, MU, p["K0"], p["K1"], p["gamma"], p["n"], form)
    for _ in range(3):
        se = 0.05 * V_true
        V = V_true + se * rng.standard_normal(T_GRID.size)
        start = _start_one_at_a_time(T_GRID, V, 1.0 / se, MU, p["K1"], p["n"], form)
        own = limits_law.fit_limits_law(T_GRID, V, se, mu=MU, K1=p["K1"], n=p["n"], form=form)
        given = limits_law.fit_limits_law(T_GRID, V, se, mu=MU, K1=p["K1"], n=p["n"], form=form, start=start)
        assert own["success"] and own == given  # the same numbers to the bit: the same start


def test_percentiles_by_column_are_numpys_nan_aware_ones_to_the_bit():
    rng = np.random.default_rng(3)
    samples = rng.standard_normal((137, 9)) * np.geomspace(1e-3, 1e3, 9)
    samples[rng.random(samples.shape) < 0.02] = np.nan
    samples[:, 2] = np.nan  # a column without any number
    samples[:, 4] = rng.standard_normal(137)  # and one without NaN
    for q in (2.5, 50.0, 97.5):
        with np.errstate(all="ignore"), pytest.warns(RuntimeWarning, match="All-NaN slice"):
            expected = np.nanpercentile(samples, q, axis=0)
        with pytest.warns(RuntimeWarning, match="All-NaN slice"):
            got = limits.nanpercentile_by_column(samples, q)
        assert got.tobytes() == expected.tobytes()
    clean = samples[:, [4]]
    assert limits.nanpercentile_by_column(clean, 97.5).tobytes() == np.nanpercentile(clean, 97.5, axis=0).tobytes()
