"""Tests of stickslip.analysis.fitting: point fits, replica bootstrap, coverage.

Synthetic replicas mimic the simulation's error structure: every replica is a
whole curve whose log-error has a replica-level part common to all T' (a level
and a tilt along T', as common random numbers produce) plus independent point
noise. The level factor alone would be absorbed entirely by c1 (or c2, k), so
the tilt is what makes the correlation along T' matter for alpha and beta.
"""

from __future__ import annotations

import inspect
import json
import math

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import binom

from stickslip.analysis.fitting import bootstrap, eq1_eq2, least_squares, navier
from stickslip.analysis.fitting import product as fits_product
from stickslip.model import laws
from stickslip.simulation.pooling import pooled_statistics

TRUE_EQ1 = {"alpha": 0.28, "c1": 0.51}
TRUE_EQ2 = {"c2": 1.8, "beta": 1.5}
TRUE_NAVIER = {"slip_length": 0.2, "T_yield": 0.3}
T_GRID = np.linspace(0.05, 0.95, 20)


def lognormal_unit_mean(log_sd, z):
    """exp(s z - s^2/2): mean exactly 1, so replica means are unbiased for the truth."""
    return np.exp(log_sd * z - 0.5 * log_sd**2)


def synthetic(T, R, rng, *, law="eq1", level_sd=0.05, tilt_sd=0.08, point_sd=0.02):
    """Per-replica <V'>_r, <V'^2>_r (nT, R) with replica-correlated noise.

    V'_r(T') = V'_true(T') * f_r(T'), log f_r = a_r + b_r u(T') + e_{r,T'} with
    u in [-1, 1] across the grid; the same for theta'_r with independent draws.
    """
    T = np.asarray(T, dtype=float)
    if law == "eq1":
        V_true = laws.velocity_force_law(T, **TRUE_EQ1)
    else:
        V_true = laws.velocity_navier_modified(T, TRUE_NAVIER["slip_length"], TRUE_NAVIER["T_yield"])
    theta_true = laws.temperature_law(V_true, **TRUE_EQ2)
    u = (T - T.mean()) / (np.ptp(T) / 2)

    def factor():
        a = rng.standard_normal(R)[None, :]
        b = rng.standard_normal(R)[None, :]
        e = rng.standard_normal((T.size, R))
        var = level_sd**2 + (tilt_sd * u[:, None]) ** 2 + point_sd**2
        return np.exp(level_sd * a + tilt_sd * u[:, None] * b + point_sd * e - 0.5 * var)

    V = V_true[:, None] * factor()
    theta = theta_true[:, None] * factor()
    return V, theta + V**2


def in_ci(entry, truth):
    return entry["ci_low"] <= truth <= entry["ci_high"]


# --------------------------------------------------------------------------
# pooled statistics
# --------------------------------------------------------------------------
def test_pooled_statistics_matches_definitions():
    rng = np.random.default_rng(1)
    vm = rng.uniform(0.1, 1.0, size=(5, 7))
    vsq = vm**2 + rng.uniform(0.01, 0.1, size=(5, 7))
    p = pooled_statistics(vm, vsq)
    assert all(p[k].shape == (5,) for k in ("V", "V_se", "theta", "theta_se"))
    np.testing.assert_allclose(p["V"], vm.mean(axis=1))
    np.testing.assert_allclose(p["V_se"], vm.std(axis=1, ddof=1) / math.sqrt(7))
    np.testing.assert_allclose(p["theta"], vsq.mean(axis=1) - vm.mean(axis=1) ** 2)
    np.testing.assert_allclose(p["theta_se"], (vsq - vm**2).std(axis=1, ddof=1) / math.sqrt(7))


def test_pooled_statistics_single_replica_gives_nan_se():
    p = pooled_statistics(np.ones((3, 1)), 2 * np.ones((3, 1)))
    assert np.all(np.isnan(p["V_se"])) and np.all(np.isnan(p["theta_se"]))
    np.testing.assert_allclose(p["theta"], 1.0)


# --------------------------------------------------------------------------
# noise-free recovery
# --------------------------------------------------------------------------
def test_noise_free_point_estimates_recover_parameters():
    T = T_GRID
    V = laws.velocity_force_law(T, **TRUE_EQ1)
    V_se = 0.02 * V  # any positive weights: exact data has zero residual
    theta = laws.temperature_law(V, **TRUE_EQ2)
    for conv in ("velocity-weighted", "tangential-unweighted"):
        fit = eq1_eq2.fit_eq1(T, V, V_se, conv)
        assert fit["success"], fit
        for k, v in TRUE_EQ1.items():
            assert fit[k] == pytest.approx(v, rel=1e-6), (conv, k)
    for conv in ("temperature-weighted", "loglog-unweighted"):
        fit = eq1_eq2.fit_eq2(V, theta, 0.03 * theta, conv)
        assert fit["success"], fit
        for k, v in TRUE_EQ2.items():
            assert fit[k] == pytest.approx(v, rel=1e-6), (conv, k)

    Vn = laws.velocity_navier_modified(T, TRUE_NAVIER["slip_length"], TRUE_NAVIER["T_yield"])
    free = navier.fit_navier(T, Vn, 0.02 * np.maximum(Vn, 1e-3))
    assert free["convention"] == "navier-free-yield" and free["success"], free
    assert free["slip_length"] == pytest.approx(0.2, rel=1e-6)
    assert free["T_yield"] == pytest.approx(0.3, rel=1e-6)
    fixed = navier.fit_navier(T, Vn, 0.02 * np.maximum(Vn, 1e-3), T_yield=0.3)
    assert fixed["convention"] == "navier-fixed-yield" and fixed["success"], fixed
    assert fixed["slip_length"] == pytest.approx(0.2, rel=1e-10)
    assert fixed["n_points"] == int(np.sum(T > 0.3))


@settings(max_examples=25, deadline=None)
@given(alpha=st.floats(0.12, 1.5), c1=st.floats(0.05, 3.0))
def test_eq1_noise_free_recovery_over_parameter_space(alpha, c1):
    # the grid start must not depend on the paper's values
    V = laws.velocity_force_law(T_GRID, alpha, c1)
    fit = eq1_eq2.fit_eq1(T_GRID, V, 0.02 * V)
    assert fit["success"], fit
    assert fit["alpha"] == pytest.approx(alpha, rel=1e-6)
    assert fit["c1"] == pytest.approx(c1, rel=1e-6)


# --------------------------------------------------------------------------
# bootstrap CIs on noisy data (fixed seeds)
# --------------------------------------------------------------------------
# Resamples of the fixed-seed CI checks below, fewer than fit_all's default of 1000: at B = 250 an
# interval's ends are the 2.5 and 97.5 % points of the bootstrap law to within sqrt(p (1 - p) / B) ~ 0.01
# in probability, and boot_std is within 1/sqrt(2 (B - 1)) ~ 4.5 % of its value, far finer than the
# errors these checks look for (a constant outside its interval, an estimate 4 boot_std away). How
# often the intervals cover the truth is test_alpha_ci_coverage's and the multimodal coverage test's.
N_BOOT_CHECK = 250


def test_fit_all_draws_1000_resamples_by_default():
    assert inspect.signature(bootstrap.fit_all).parameters["n_boot"].default == 1000
    rng = np.random.default_rng(3)
    vm, vsq = synthetic(T_GRID, 4, rng)
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=None, seed=1, conventions=["loglog-unweighted"])
    # loglog-unweighted is solved in closed form: the default's 1000 refits cost little
    assert res["settings"]["n_boot"] == 1000 and res["constants"]["beta"]["n_boot_failed"] == 0


def test_fit_all_eq1_truth_within_bootstrap_ci():
    rng = np.random.default_rng(20240601)
    vm, vsq = synthetic(T_GRID, 30, rng)
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=laws.JOP_MU_S / 0.5, n_boot=N_BOOT_CHECK, seed=7)
    json.dumps(res)  # plain Python all the way down
    consts = res["constants"]
    assert set(consts) == {"alpha", "c1", "c2", "beta", "slip_length", "T_yield"}
    assert consts["alpha"]["convention"] == "velocity-weighted"
    assert set(consts["alpha"]["conventions"]) == {"velocity-weighted", "tangential-unweighted"}
    assert set(consts["slip_length"]["conventions"]) == {"navier-free-yield", "navier-fixed-yield"}
    assert res["settings"]["n_boot"] == N_BOOT_CHECK
    # primary of every constant: the truth inside the 95 % CI (a 5 % miss per
    # constant at a fixed seed is possible; the coverage test is the real check)
    for name, truth in {**TRUE_EQ1, **TRUE_EQ2}.items():
        entry = consts[name]
        assert entry["n_points"] == 20 and entry["n_boot_failed"] == 0
        assert in_ci(entry, truth), (name, entry)
        # every convention: within 4 bootstrap standard deviations (p ~ 6e-5)
        for conv, sub in entry["conventions"].items():
            assert abs(sub["estimate"] - truth) < 4 * sub["boot_std"], (name, conv, sub)
            assert sub["ci_low"] < sub["estimate"] < sub["ci_high"]


def test_fit_all_navier_truth_within_bootstrap_ci():
    rng = np.random.default_rng(11)
    vm, vsq = synthetic(T_GRID, 30, rng, law="navier")
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=TRUE_NAVIER["T_yield"], n_boot=N_BOOT_CHECK, seed=3)
    consts = res["constants"]
    n_above = int(np.sum(T_GRID > TRUE_NAVIER["T_yield"]))
    # V' = 0 exactly below T'_Y: those points are excluded from every fit
    for name in ("slip_length", "T_yield"):
        assert in_ci(consts[name], TRUE_NAVIER[name]), (name, consts[name])
        assert consts[name]["n_points"] == n_above
    fixed = consts["slip_length"]["conventions"]["navier-fixed-yield"]
    assert in_ci(fixed, TRUE_NAVIER["slip_length"]), fixed
    assert fixed["n_points"] == n_above
    for name, truth in TRUE_EQ2.items():
        assert in_ci(consts[name], truth), (name, consts[name])
        assert consts[name]["n_points"] == n_above


def test_bootstrap_resamples_whole_replicas():
    # each replica is an exact eq1 curve with its own c1: any mixture of whole
    # curves is again eq1 with alpha = 0.28, so the bootstrap spread of alpha
    # vanishes; resampling single points would mix curves and spread alpha.
    rng = np.random.default_rng(5)
    c1_r = TRUE_EQ1["c1"] * rng.lognormal(0.0, 0.1, size=12)
    vm = laws.velocity_force_law(T_GRID[:, None], TRUE_EQ1["alpha"], c1_r[None, :])
    vsq = vm**2 + laws.temperature_law(vm, **TRUE_EQ2)
    boot = bootstrap.bootstrap(T_GRID, vm, vsq, n_boot=50, seed=1, conventions=["velocity-weighted"])
    alphas = boot["estimates"]["velocity-weighted"]["alpha"]
    assert boot["n_failed"]["velocity-weighted"] == 0
    np.testing.assert_allclose(alphas, TRUE_EQ1["alpha"], rtol=1e-6)
    assert np.std(boot["estimates"]["velocity-weighted"]["c1"]) > 1e-3


def test_bootstrap_is_reproducible_from_seed():
    rng = np.random.default_rng(2)
    vm, vsq = synthetic(T_GRID, 10, rng)
    a = bootstrap.bootstrap(T_GRID, vm, vsq, n_boot=20, seed=4, conventions=["loglog-unweighted"])
    b = bootstrap.bootstrap(T_GRID, vm, vsq, n_boot=20, seed=4, conventions=["loglog-unweighted"])
    c = bootstrap.bootstrap(T_GRID, vm, vsq, n_boot=20, seed=5, conventions=["loglog-unweighted"])
    np.testing.assert_array_equal(
        a["estimates"]["loglog-unweighted"]["beta"], b["estimates"]["loglog-unweighted"]["beta"]
    )
    assert not np.array_equal(a["estimates"]["loglog-unweighted"]["beta"], c["estimates"]["loglog-unweighted"]["beta"])


N_COVERAGE = 50
MIN_COVERED = 40


def test_alpha_ci_coverage():
    """95 % CI of alpha (primary convention) covers the truth at the nominal rate.

    50 independent seeded datasets (R = 30 replicas), B = 200 each. If the
    coverage were 0.95 the number covering is Binomial(50, 0.95) and
    P(X < 40) = binom.cdf(39, 50, 0.95) ~ 3e-5, so a correct interval passes;
    a 1-sigma interval (coverage 0.68) fails with probability 0.96. With this
    noise model, resampling single points instead of whole replicas gave a
    measured coverage of 0.57 over 100 datasets (whole replicas: 0.95), which
    fails here with probability > 0.999.
    """
    assert binom.cdf(MIN_COVERED - 1, N_COVERAGE, 0.95) < 1e-4
    assert binom.sf(MIN_COVERED - 1, N_COVERAGE, 0.68) < 0.05
    assert binom.sf(MIN_COVERED - 1, N_COVERAGE, 0.57) < 1e-3
    covered = 0
    for i in range(N_COVERAGE):
        rng = np.random.default_rng(10_000 + i)
        vm, vsq = synthetic(T_GRID, 30, rng)
        res = bootstrap.fit_all(
            T_GRID, vm, vsq, T_yield_fixed=None, n_boot=200, seed=i, conventions=["velocity-weighted"]
        )
        entry = res["constants"]["alpha"]
        assert entry["n_boot_failed"] == 0
        covered += in_ci(entry, TRUE_EQ1["alpha"])
    assert covered >= MIN_COVERED, f"alpha CI covered truth in {covered}/{N_COVERAGE}"


# --------------------------------------------------------------------------
# exclusions and degenerate cases
# --------------------------------------------------------------------------
def test_non_positive_and_nan_points_are_excluded():
    T = T_GRID.copy()
    V = laws.velocity_force_law(T, **TRUE_EQ1)
    theta = laws.temperature_law(V, **TRUE_EQ2)
    V_se, theta_se = 0.02 * V, 0.03 * theta
    V[0] = 0.0  # never slid
    V[1] = np.nan
    theta[2] = -1e-3  # pooled variance can round below zero
    V_se[3] = 0.0  # identical replicas: no weight
    theta_se[4] = np.inf
    fit = eq1_eq2.fit_eq1(T, V, V_se)
    assert fit["n_points"] == 17 and fit["n_input"] == 20
    assert fit["alpha"] == pytest.approx(TRUE_EQ1["alpha"], rel=1e-6)
    assert eq1_eq2.fit_eq1(T, V, None, "tangential-unweighted")["n_points"] == 18
    w = eq1_eq2.fit_eq2(V, theta, theta_se)
    assert w["n_points"] == 16 and w["beta"] == pytest.approx(1.5, rel=1e-6)
    u = eq1_eq2.fit_eq2(V, theta, None, "loglog-unweighted")
    assert u["n_points"] == 17 and u["beta"] == pytest.approx(1.5, rel=1e-6)


def test_fit_all_with_nan_and_zero_replica_data_does_not_crash():
    rng = np.random.default_rng(3)
    vm, vsq = synthetic(T_GRID, 8, rng)
    vm[0, :] = 0.0
    vsq[0, :] = 0.0
    vm[1, 2] = np.nan
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=0.5, n_boot=30, seed=0)
    for name in ("alpha", "c1", "c2", "beta"):
        for sub in res["constants"][name]["conventions"].values():
            assert sub["n_points"] == 18 and sub["success"]
            assert np.isfinite(sub["ci_low"])


def test_navier_fixed_yield_with_too_few_points_is_nan():
    V = laws.velocity_force_law(T_GRID, **TRUE_EQ1)
    fit = navier.fit_navier(T_GRID, V, 0.02 * V, T_yield=0.94)
    assert not fit["success"] and math.isnan(fit["slip_length"])
    assert fit["n_points"] == 1 and "above T_yield" in fit["reason"]
    assert fit["T_yield"] == 0.94

    rng = np.random.default_rng(0)
    vm, vsq = synthetic(T_GRID, 10, rng)
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=0.99, n_boot=20)
    sub = res["constants"]["slip_length"]["conventions"]["navier-fixed-yield"]
    assert not sub["success"] and sub["n_points"] == 0 and sub["reason"]
    assert all(math.isnan(sub[k]) for k in ("estimate", "ci_low", "ci_high", "boot_std"))
    assert res["constants"]["slip_length"]["success"]  # the free-yield primary is unaffected
    json.dumps(res)

    none = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=None, n_boot=0)
    sub = none["constants"]["slip_length"]["conventions"]["navier-fixed-yield"]
    assert not sub["success"] and "no fixed T_yield" in sub["reason"]


def test_single_replica_has_no_bootstrap_and_no_crash():
    vm, vsq = synthetic(T_GRID, 1, np.random.default_rng(0))
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=0.3, n_boot=10)
    assert not res["constants"]["alpha"]["success"]  # weighted: no V_se
    unweighted = res["constants"]["alpha"]["conventions"]["tangential-unweighted"]
    assert unweighted["success"] and math.isnan(unweighted["ci_low"])


def test_T_range_restricts_every_fit():
    rng = np.random.default_rng(8)
    vm, vsq = synthetic(T_GRID, 10, rng)
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=0.3, T_range=(0.2, 0.8), n_boot=0)
    n_in = int(np.sum((T_GRID >= 0.2) & (T_GRID <= 0.8)))
    for conv, fit in res["fits"].items():
        expect = int(np.sum((T_GRID >= 0.3) & (T_GRID <= 0.8))) if conv == "navier-fixed-yield" else n_in
        assert fit["n_points"] == expect, conv
    assert res["settings"]["T_range"] == [0.2, 0.8]


def test_unknown_convention_and_bad_shapes_raise():
    with pytest.raises(ValueError):
        eq1_eq2.fit_eq1(T_GRID, T_GRID, T_GRID, "nope")
    with pytest.raises(ValueError):
        bootstrap.fit_all(T_GRID, np.ones((3, 2)), np.ones((3, 2)), T_yield_fixed=None)
    with pytest.raises(ValueError):
        bootstrap.fit_all(T_GRID, np.ones((20, 2)), np.ones((20, 2)), T_yield_fixed=None, conventions=["nope"])


# --------------------------------------------------------------------------
# xarray form
# --------------------------------------------------------------------------
def test_curve_fit_dataset(tmp_path):
    rng = np.random.default_rng(9)
    vm, vsq = synthetic(T_GRID, 10, rng)
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=0.3, n_boot=30, seed=1)
    ds = fits_product.curve_fit_dataset(res)
    assert ds["estimate"].dims == ("constant", "convention")
    assert list(ds["convention"].values) == list(least_squares.CONVENTIONS)
    for name in list(ds.data_vars) + list(ds.coords):
        assert "long_name" in ds[name].attrs and "units" in ds[name].attrs, name
    for name, entry in res["constants"].items():
        primary = entry["convention"]
        assert ds["primary_convention"].sel(constant=name).item() == primary
        assert bool(ds["is_primary"].sel(constant=name, convention=primary))
        for conv, sub in entry["conventions"].items():
            cell = ds.sel(constant=name, convention=conv)
            assert bool(cell["applicable"])
            np.testing.assert_equal(cell["estimate"].item(), sub["estimate"])
            np.testing.assert_equal(cell["ci_high"].item(), sub["ci_high"])
            assert cell["n_points"].item() == sub["n_points"]
    assert not bool(ds["applicable"].sel(constant="alpha", convention="loglog-unweighted"))
    assert np.isnan(ds["estimate"].sel(constant="alpha", convention="loglog-unweighted"))
    path = tmp_path / "fits.nc"
    ds.to_netcdf(path)
    with xr.open_dataset(path) as back:
        np.testing.assert_array_equal(back["estimate"].values, ds["estimate"].values)


def test_no_interval_when_many_bootstrap_fits_fail():
    # Percentiles of the few survivors of many failed refits would be biased.
    fit = {"convention": "velocity-weighted", "alpha": 0.3, "n_points": 10, "success": True, "reason": ""}
    samples = np.random.default_rng(0).normal(0.3, 0.01, 100)
    mostly_failed = np.where(np.arange(100) < 50, np.nan, samples)
    entry = bootstrap._summary(fit, "alpha", mostly_failed, 100)
    assert entry["n_boot_failed"] == 50 and np.isnan(entry["ci_low"]) and np.isnan(entry["ci_high"])
    few_failed = np.where(np.arange(100) < 5, np.nan, samples)
    entry = bootstrap._summary(fit, "alpha", few_failed, 100)
    assert entry["n_boot_failed"] == 5 and entry["ci_low"] < 0.3 < entry["ci_high"]


# --------------------------------------------------------------------------
# the free-yield Navier fit: several local minima
# --------------------------------------------------------------------------
def test_navier_profile_is_the_objective_at_its_best_k():
    rng = np.random.default_rng(8)
    T = T_GRID
    V = laws.velocity_force_law(T, **TRUE_EQ1) * rng.lognormal(0.0, 0.05, T.size)
    w = 1.0 / (0.03 * V)
    grid = np.array([-0.5, 0.0, 0.2, 0.41, 0.9])
    k, chi2 = navier.navier_profile(T, V, w, grid)
    for i, ty in enumerate(grid):
        g = laws.velocity_navier_modified(T, 1.0, ty)
        best = np.sum(w**2 * g * V) / np.sum(w**2 * g * g)
        assert k[i] == pytest.approx(best, rel=1e-12)
        # the minimum over k: any other k does worse
        for other in (0.99 * best, 1.01 * best):
            assert np.sum((w * (other * g - V)) ** 2) > chi2[i]
        assert chi2[i] == pytest.approx(np.sum((w * (best * g - V)) ** 2), rel=1e-9)
    # above every point the model is 0: no k fits
    k_top, chi2_top = navier.navier_profile(T, V, w, [0.97])
    assert np.isnan(k_top[0]) and np.isinf(chi2_top[0])


def test_navier_starts_of_many_curves_are_each_curves_own_scan():
    rng = np.random.default_rng(9)
    vm, vsq = synthetic(T_GRID, 12, rng)
    pooled = pooled_statistics(vm[:, rng.integers(0, 12, size=(7, 12))], vsq[:, rng.integers(0, 12, size=(7, 12))])
    starts = navier.navier_starts(T_GRID, pooled["V"].T, pooled["V_se"].T, (0.1, 0.9))
    assert starts.shape == (7, 2)
    for b in range(7):
        mask = least_squares.velocity_points(T_GRID, pooled["V"][:, b], pooled["V_se"][:, b], (0.1, 0.9))
        Tm, Vm, wm = T_GRID[mask], pooled["V"][mask, b], 1.0 / pooled["V_se"][mask, b]
        grid = navier.navier_yield_grid(Tm.max())
        k, chi2 = navier.navier_profile(Tm, Vm, wm, grid)
        i = int(np.argmin(chi2))
        np.testing.assert_allclose(starts[b], (k[i], grid[i]), rtol=1e-12)


def misspecified_curve(seed, R=30):
    """Replicas of an eq1 curve: the Navier law does not hold, and its fit has several minima."""
    return synthetic(T_GRID, R, np.random.default_rng(seed))


def pseudo_true_navier():
    """The free-yield Navier fit to the noise-free eq1 curve, weighted by the synthetic noise's own SE.

    What the fit estimates when its law does not hold: the relative SE of a
    replica mean is the factor's log-SD, sqrt(level^2 + (tilt u)^2 + point^2).
    """
    V = laws.velocity_force_law(T_GRID, **TRUE_EQ1)
    u = (T_GRID - T_GRID.mean()) / (np.ptp(T_GRID) / 2)
    relative = np.sqrt(0.05**2 + (0.08 * u) ** 2 + 0.02**2)
    fit = navier.fit_navier(T_GRID, V, V * relative)
    assert fit["success"]
    return fit


def test_free_yield_resamples_reach_the_other_minima():
    # Started at the point estimate, every resample stayed in its minimum
    # (other_minimum_fraction 0); from its own global scan, 15 % of them fall
    # in the second minimum, which the interval then reaches.
    vm, vsq = misspecified_curve(1, R=16)
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=None, n_boot=300, seed=0, conventions=["navier-free-yield"])
    found = res["minima"]["navier-free-yield"]
    assert len(found["minima"]) >= 2
    assert found["minima"][0]["chi2"] < found["minima"][1]["chi2"]
    estimate = res["constants"]["slip_length"]
    assert found["minima"][found["estimate_minimum"]]["slip_length"] == pytest.approx(estimate["estimate"], rel=1e-6)
    assert found["other_minimum_fraction"] > (1 - least_squares.CI_LEVEL) / 2
    assert found["multimodal"]
    second = found["minima"][1]["slip_length"]
    assert estimate["ci_low"] <= second <= estimate["ci_high"]
    assert sum(m["fraction"] for m in found["minima"]) == pytest.approx(1.0)


def test_a_law_with_one_minimum_is_not_multimodal():
    rng = np.random.default_rng(11)
    vm, vsq = synthetic(T_GRID, 30, rng, law="navier")
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=None, n_boot=100, seed=3, conventions=["navier-free-yield"])
    found = res["minima"]["navier-free-yield"]
    assert not found["multimodal"]
    assert found["other_minimum_fraction"] < (1 - least_squares.CI_LEVEL) / 2


N_NAVIER_COVERAGE = 100
MIN_NAVIER_COVERED = 88


def test_slip_length_ci_coverage_where_the_fit_is_multimodal():
    """95 % CI of the free-yield k covers what the fit estimates, at the nominal rate, on multimodal fits.

    100 seeded eq1 datasets (R = 30), B = 100 each; the Navier law does not
    hold, so the "truth" is the fit to the noise-free curve
    (:func:`pseudo_true_navier`). Covering X ~ Binomial(100, 0.95) gives
    P(X < 88) = binom.cdf(87, 100, 0.95) ~ 1.5e-3. Resamples started at the
    point estimate stay in its minimum and covered 80 % (48 of 60 datasets
    at B = 200): Binomial(100, 0.80) reaches 88 with probability 0.025.
    """
    assert binom.cdf(MIN_NAVIER_COVERED - 1, N_NAVIER_COVERAGE, 0.95) < 2e-3
    assert binom.sf(MIN_NAVIER_COVERED - 1, N_NAVIER_COVERAGE, 0.80) < 0.05
    truth = pseudo_true_navier()["slip_length"]
    covered = multimodal = 0
    for i in range(N_NAVIER_COVERAGE):
        vm, vsq = misspecified_curve(10_000 + i)
        res = bootstrap.fit_all(
            T_GRID, vm, vsq, T_yield_fixed=None, n_boot=100, seed=i, conventions=["navier-free-yield"]
        )
        covered += in_ci(res["constants"]["slip_length"], truth)
        multimodal += res["minima"]["navier-free-yield"]["multimodal"]
    # the test is about multimodal fits: most of these are
    assert multimodal > N_NAVIER_COVERAGE / 2
    assert covered >= MIN_NAVIER_COVERED, f"slip-length CI covered {covered}/{N_NAVIER_COVERAGE}"


def test_fits_nc_holds_the_slip_length_the_minima_and_the_grid_range(tmp_path):
    from stickslip.analysis.fitting import grid_dependence

    rng = np.random.default_rng(9)
    vm, vsq = synthetic(T_GRID, 10, rng)
    res = bootstrap.fit_all(T_GRID, vm, vsq, T_yield_fixed=0.3, n_boot=60, seed=1)
    res["grid_dependence"] = grid_dependence.grid_dependence(T_GRID, vm, vsq, T_yield_fixed=0.3)
    ds = fits_product.curve_fit_dataset(res)
    ds = ds.assign(fits_product.slip_length_variables(ds, 0.25))
    for name in list(ds.data_vars) + list(ds.coords):
        assert "long_name" in ds[name].attrs and "units" in ds[name].attrs, name
    for convention in ("navier-free-yield", "navier-fixed-yield"):
        k = ds["estimate"].sel(constant="slip_length", convention=convention).item()
        # lambda/d = k/(I0 sqrt(pi/6)) at the project's <P> = sigma_n d^2
        expected = k / (0.25 * math.sqrt(math.pi / 6))
        assert ds["lambda_over_d"].sel(convention=convention).item() == pytest.approx(expected, rel=1e-15)
    assert np.isnan(ds["lambda_over_d"].sel(convention="velocity-weighted"))
    assert ds["I0"].item() == 0.25
    assert fits_product.I0_of({}) == laws.JOP_I0 == 0.279 and fits_product.I0_of({"I0": 0.5}) == 0.5
    found = res["minima"]["navier-free-yield"]
    assert ds["n_local_minima"].sel(convention="navier-free-yield").item() == len(found["minima"])
    assert ds["n_local_minima"].sel(convention="velocity-weighted").item() == 0
    assert bool(ds["multimodal"].sel(convention="navier-free-yield")) == found["multimodal"]
    np.testing.assert_array_equal(ds["navier_minimum_slip_length"], [m["slip_length"] for m in found["minima"]])
    # The sub-grids: every 2nd, 3rd and 4th of 20 T' from each offset, 9 of them.
    assert len(res["grid_dependence"]["grids"]) == 9
    span = res["grid_dependence"]["range"]["alpha"]["velocity-weighted"]
    assert ds["subgrid_min"].sel(constant="alpha", convention="velocity-weighted").item() == span["min"]
    assert span["min"] <= span["max"] and span["n"] == 9
    # each sub-grid is refitted for real: its estimate is the fit on those points alone
    index = grid_dependence.sub_grids(T_GRID.size)[0]
    alone = bootstrap.fit_all(T_GRID[index], vm[index], vsq[index], T_yield_fixed=0.3, n_boot=0)
    assert span["min"] <= alone["constants"]["alpha"]["estimate"] <= span["max"]
    path = tmp_path / "fits.nc"
    ds.to_netcdf(path)


def test_the_slip_length_is_k_over_I0_times_the_inertial_factor_and_refuses_bad_values():
    # sqrt(pi/6) = 0.7236 at A = d^2: lambda/d = 4.95 k with glass beads, not k/I0 = 3.58 k
    assert laws.slip_length_over_d(0.2) == pytest.approx(0.2 / (0.279 * 0.72360125455), rel=1e-10)
    assert laws.slip_length_over_d(1.0) == pytest.approx(4.953, abs=5e-4)
    np.testing.assert_allclose(
        laws.slip_length_over_d(np.array([0.1, 0.2]), 0.5, 2.0), np.array([0.2, 0.4]) / math.sqrt(math.pi / 12)
    )
    with pytest.raises(ValueError, match="I0"):
        laws.slip_length_over_d(0.2, 0.0)
    with pytest.raises(ValueError, match="contact_area_over_d2"):
        laws.slip_length_over_d(0.2, 0.279, 0.0)


@pytest.mark.parametrize("area_over_d2", [1.0, 0.5, math.pi / 6, 2.0])
def test_navier_slip_with_lambda_over_d_reproduces_the_papers_law_under_mu_of_I(area_over_d2):
    # Navier V = lambda gamma_dot in SI, gamma_dot from Jop et al.'s pressure-based mu(I) at the wall's
    # stress ratio, converted to the paper's V' with <P> = sigma A, m = rho_s pi d^3/6: the paper's law in k.
    mu, I0 = 0.6438, laws.JOP_I0
    d, rho, sigma = 1.3e-3, 2450.0, 820.0
    A, m = area_over_d2 * d**2, rho * math.pi * d**3 / 6
    T = np.linspace(0.62, 0.99, 12)
    x = mu * T
    inertial = I0 * (x - laws.JOP_MU_S) / (laws.JOP_MU_2 - x)  # mu(I) solved for I
    np.testing.assert_allclose(laws.mu_of_I(inertial), x, rtol=1e-12)
    gamma_dot = inertial * math.sqrt(sigma / rho) / d
    k = 0.2
    V = laws.slip_length_over_d(k, I0, area_over_d2) * d * gamma_dot
    V_paper = V * np.sqrt(m / (sigma * A * d))
    paper = laws.velocity_navier_mu_of_I(T, k, laws.JOP_MU_S / mu, laws.JOP_MU_2 / mu)
    np.testing.assert_allclose(V_paper, paper, rtol=1e-12)
