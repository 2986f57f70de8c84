"""The wall law exported for continuum solvers (stickslip.analysis.wall_law.law, rule wall_law).

Unit tests use short seeded simulations of five curves, one per behaviour
below the first simulated T' (small-force power, no slip below the yield of
a cut-off with P and with T fluctuating, interpolation from rest with T
fluctuating) and one whose Coulomb limit is not at T' = 1 (the "as written"
normalisation).
The product of the rule, read from the tiny pipeline run, is tested in
tests/pipeline/test_wall_law_product.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from hypothesis import example, given, settings
from hypothesis import strategies as st

from stickslip.analysis.wall_law.law import WallLaw
from stickslip.analysis.wall_law.product import exact_limits
from stickslip.model import laws
from stickslip.netcdf import write_dataset
from stickslip.simulation.pooling import pooled_statistics
from stickslip.simulation.replicas import simulate

EPS = np.finfo(float).eps
MUETH = {"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}
T_GRID = np.array([0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95])
CASES = {
    "power": (MUETH, "P"),
    "no_slip": (MUETH | {"truncate": [0.2, None]}, "P"),
    "no_slip_T": (MUETH | {"truncate": [None, 2.0]}, "T"),
    "from_rest": (MUETH, "T"),
    "as_written": (MUETH | {"normalisation": "as-written"}, "P"),
}
MODES = {
    "power": "small_force_power",
    "no_slip": "no_slip",
    "no_slip_T": "no_slip",
    "from_rest": "interpolated_below_data",
    "as_written": "small_force_power",
}


def _law(name):
    spec, fluctuating = CASES[name]
    ds = simulate(
        T_GRID, mu=0.6438, distribution=spec, intervals=20_000, burn_in=100, replicas=4, seed=3, fluctuating=fluctuating
    )
    pooled = pooled_statistics(ds["velocity_mean"].values, ds["velocity_square_mean"].values)
    limits_ = exact_limits(spec, mu=0.6438, tau=1.0, fluctuating=fluctuating)
    return WallLaw.from_curve(T_GRID, pooled["V"], pooled["theta"], limits_, curve=name), pooled


@pytest.fixture(scope="module")
def curves():
    return {name: _law(name) for name in CASES}


def _inverse_tolerance(law, V):
    """|slip_velocity(tangential_force(V)) - V| allowed.

    The bisection leaves T' within a few ulps of the exact inverse, so V' is
    off by its change over those ulps: relative 4 eps n, with n = d ln V'/d ln T'
    the local exponent (at most 5, the small-force powers here, or
    T'/(T'_C - T') <= 500 for the V' <= 100 tested); plus the rounding of the
    cubic, a few eps of the largest value of its segment (absolute, at most
    the last simulated V'). 64 eps (n + 1) V' + 16 eps V'_N covers both with
    a margin of 4.
    """
    T = law.tangential_force(V)
    n = np.maximum(5.0, T / (law.coulomb_T - T))
    return 64 * EPS * (n + 1) * V + 16 * EPS * law.nodes["velocity"][-1]


# --------------------------------------------------------------------------
# the law on the simulated points and its monotonicity
# --------------------------------------------------------------------------
@pytest.mark.parametrize("name", CASES)
def test_the_law_passes_through_every_simulated_point(curves, name):
    law, pooled = curves[name]
    assert law.mode == MODES[name]
    np.testing.assert_array_equal(law.slip_velocity(T_GRID), pooled["V"])
    sliding = pooled["V"] > 0
    np.testing.assert_array_equal(law.temperature(pooled["V"][sliding]), pooled["theta"][sliding])
    np.testing.assert_array_equal(law.tangential_force(pooled["V"][sliding]), T_GRID[sliding])


@pytest.mark.parametrize("name", CASES)
def test_every_callable_is_monotone(curves, name):
    law, pooled = curves[name]
    T = np.linspace(0.0, law.T_max, 20_001)[:-1]
    V = law.slip_velocity(T)
    assert np.all(np.diff(V) >= 0)
    assert np.all(np.diff(V[V > 0]) > 0)  # strictly where it slides: the inverse is a function there
    V_grid = np.concatenate(([0.0], np.geomspace(1e-12, 1e3, 20_000)))
    assert np.all(np.diff(law.tangential_force(V_grid)) >= 0)
    # PCHIP keeps the data's monotonicity: theta'(V') is monotone when the simulated theta' is
    assert np.all(np.diff(pooled["theta"]) >= 0)
    assert np.all(np.diff(law.temperature(V_grid)) >= 0)


@pytest.mark.parametrize("name", CASES)
@settings(max_examples=200, deadline=None)
@given(V=st.floats(min_value=0.0, max_value=100.0))
def test_the_inverse_of_the_inverse(curves, name, V):
    law, _ = curves[name]
    back = law.slip_velocity(law.tangential_force(V))
    assert abs(back - V) <= _inverse_tolerance(law, np.float64(V))


@pytest.mark.parametrize("name", CASES)
@settings(max_examples=200, deadline=None)
# Below 1e-6 of the range the small-force power T'^3 (or ^5) underflows towards 0 and V' = 0 stops
# meaning no slip; that region is tested on its own (test_small_force_power_below_the_first_point).
@given(fraction=st.just(0.0) | st.floats(min_value=1e-6, max_value=0.999))
@example(fraction=3.272181606561546e-06)  # five ulps off on the small-force power: within its bound
def test_tangential_force_of_slip_velocity_is_the_force_where_it_slides(curves, name, fraction):
    law, _ = curves[name]
    T = fraction * law.T_max
    V = law.slip_velocity(T)
    if V == 0:
        # no slip: the largest T' of the no-slip interval, which contains T
        T_back = law.tangential_force(0.0)
        assert T_back >= T and law.slip_velocity(T_back) == 0
    elif law.mode == "small_force_power" and T < law.nodes["T"][0]:
        # Below the first node both ways are closed forms, V' = V'_1 r^n and T' = T'_1 (V'/V'_1)^(1/n)
        # with r = T'/T'_1: T' comes back within u (4 + 4/n + |ln r|), u = eps/2. One u each for r,
        # T'_1 r and the rounded 1/n times ln of what it raises (n ln r, over n); two for each power,
        # and the forward power's, product's and the quotient's errors come back divided by n.
        T_back = law.tangential_force(V)
        n, r = law.velocity_exponent, T / law.nodes["T"][0]
        assert abs(T_back - T) <= (4 + 4 / n + abs(np.log(r))) * (EPS / 2) * T
    else:
        # Where it slides V' is strictly increasing, by a relative eps or more per ulp of T' (its local
        # exponent d ln V'/d ln T' is >= 1 everywhere): bisection on the same evaluation finds T' again
        # to within the ulps that rounding of V' hides.
        T_back = law.tangential_force(V)
        assert abs(T_back - T) <= 4 * np.spacing(T)


def test_array_shapes_are_kept(curves):
    law, _ = curves["power"]
    T = np.array([[0.1, 0.2, 0.3], [0.4, 0.5, 0.99]])
    assert law.slip_velocity(T).shape == (2, 3)
    assert law.tangential_force(law.slip_velocity(T)).shape == (2, 3)
    assert law.temperature(law.slip_velocity(T)).shape == (2, 3)
    assert np.ndim(law.slip_velocity(0.5)) == 0 and isinstance(law.slip_velocity(0.5), np.floating)


# --------------------------------------------------------------------------
# outside the simulated T': the exact limits
# --------------------------------------------------------------------------
@pytest.mark.parametrize("name", CASES)
def test_coulomb_limit_beyond_the_last_point(curves, name):
    law, _pooled = curves[name]
    spec, _fluctuating = CASES[name]
    gap = np.array([1e-3, 1e-6, 1e-9]) * law.coulomb_T
    T = law.coulomb_T - gap
    gap = law.coulomb_T - T  # the gap the law sees (T' rounds it: 1e-7 relative at 1e-9)
    V = law.slip_velocity(T)
    # V'(T'_C - T') = C + b (T'_C - T'): the exact limit C, approached linearly
    b = law._offset_V
    np.testing.assert_allclose(V * gap, law.coulomb_constant + b * gap, rtol=1e-9)
    if name != "as_written":
        assert law.coulomb_T == 1.0
        assert law.coulomb_constant == laws.coulomb_limit(0.6438, law_distribution_variance(spec), 1.0)
    theta = law.temperature(V)
    np.testing.assert_allclose(theta / V**2, 1 + law._offset_theta / V, rtol=1e-12)
    assert abs(theta[-1] / V[-1] ** 2 - 1) < 1e-6  # theta' -> V'^2
    assert set(law.region(T).tolist()) == {"coulomb_asymptote"}


def law_distribution_variance(spec):
    from stickslip.forces.distributions import make_distribution

    return make_distribution(spec).variance


def test_as_written_forces_have_their_coulomb_limit_at_their_mean(curves):
    from stickslip.forces.distributions import make_distribution

    law, _ = curves["as_written"]
    m = make_distribution(CASES["as_written"][0]).mean
    assert law.coulomb_T == m < 1 and law.T_max == m
    # The same law as the unit-mean one at T'/m and mu m: its limit rescales to mu tau sigma^2/2 (sigma^2 as written)
    unit = exact_limits(MUETH, mu=0.6438 * m, tau=1.0, fluctuating="P")
    assert math.isclose(law.coulomb_constant, unit["coulomb_constant"] * m, rel_tol=1e-12)
    with pytest.raises(
        ValueError, match=r"slip_velocity: T = 0\.98 .*outside \[0, 0\.977.*Coulomb limit of this curve"
    ):
        law.slip_velocity(0.98)


def test_small_force_power_below_the_first_point(curves):
    law, pooled = curves["power"]
    assert law.velocity_exponent == 3.0 and math.isclose(law.beta_exponent, 4 / 3)  # k = 1: pairs of small nodes
    T = np.array([0.01, 0.02, 0.04])
    V = law.slip_velocity(T)
    np.testing.assert_allclose(V, pooled["V"][0] * (T / T_GRID[0]) ** 3, rtol=1e-14)
    np.testing.assert_allclose(law.temperature(V), pooled["theta"][0] * (V / pooled["V"][0]) ** (4 / 3), rtol=1e-12)
    assert law.slip_velocity(0.0) == 0 and law.tangential_force(0.0) == 0
    assert set(law.region(T).tolist()) == {"small_force_power"}


@pytest.mark.parametrize("name", ["no_slip", "no_slip_T"])
def test_no_slip_below_the_yield_of_a_cut_off(curves, name):
    from stickslip.forces.distributions import make_distribution

    law, pooled = curves[name]
    spec, fluctuating = CASES[name]
    low, high = make_distribution(spec).support
    # P fluctuating: no slide while T' <= P'_min; T fluctuating: while T' X_max <= 1
    yield_T = low if fluctuating == "P" else 1 / high
    assert law.yield_T == yield_T and 0.15 < yield_T < 0.45
    T = np.linspace(0.0, yield_T, 101)
    assert np.all(law.slip_velocity(T) == 0) and np.all(law.temperature(np.zeros(3)) == 0)
    assert law.slip_velocity(np.nextafter(yield_T, 1.0) + 1e-3) > 0
    assert law.tangential_force(0.0) == yield_T  # the force the wall holds before it slips
    assert set(law.region(T).tolist()) == {"no_slip"}
    assert np.all(pooled["V"][T_GRID <= yield_T] == 0)  # and the simulation agrees
    assert np.any(pooled["V"][T_GRID <= yield_T + 0.1] > 0)  # which slides soon above it


def test_interpolation_from_rest_when_no_small_force_law_is_known(curves):
    law, pooled = curves["from_rest"]
    assert law.yield_T is None and law.velocity_exponent is None
    T = np.linspace(0.0, T_GRID[0], 51)
    V = law.slip_velocity(T)
    assert V[0] == 0 and np.all((V >= 0) & (V <= pooled["V"][0]))
    assert set(law.region(T[:-1]).tolist()) == {"interpolated_below_data"}


# --------------------------------------------------------------------------
# bad arguments
# --------------------------------------------------------------------------
@pytest.mark.parametrize(
    "T, message",
    [
        (
            1.0,
            r"slip_velocity: T = 1\.0 \(element 0 of 1\) is outside \[0, 1\): "
            r"T' >= 1 is at or beyond the Coulomb limit",
        ),
        (1.2, r"T = 1\.2 \(element 0 of 1\) is outside \[0, 1\)"),
        # Negative forces have their own message, not the Coulomb limit's (tests/unit/test_wall_law_contract.py).
        (-0.1, r"T = -0\.1 \(element 0 of 1\) is negative: the law is odd"),
        ([0.2, float("nan")], r"slip_velocity: T = nan \(element 1 of 2\): not a number"),
        ([[0.2, 0.3], [0.4, 1.5]], r"T = 1\.5 \(element 3 of 4\)"),
    ],
)
def test_bad_tangential_forces_are_refused_by_name(curves, T, message):
    law, _ = curves["power"]
    with pytest.raises(ValueError, match=message):
        law.slip_velocity(T)
    with pytest.raises(ValueError, match=message.replace("slip_velocity", "region")):
        law.region(T)


@pytest.mark.parametrize(
    "V, message",
    [
        (-1e-3, r"V = -0\.001 \(element 0 of 1\) is negative"),
        (float("inf"), r"V = inf \(element 0 of 1\): V' must be finite"),
        ([0.1, float("nan")], r"V = nan \(element 1 of 2\): not a number"),
    ],
)
@pytest.mark.parametrize("method", ["tangential_force", "temperature"])
def test_bad_velocities_are_refused_by_name(curves, V, message, method):
    law, _ = curves["power"]
    with pytest.raises(ValueError, match=f"{method}: {message}"):
        getattr(law, method)(V)


def test_a_curve_that_is_not_monotone_is_refused(curves):
    limits_ = exact_limits(MUETH, mu=0.6438, tau=1.0, fluctuating="P")
    with pytest.raises(ValueError, match=r"curve 'x'.*<V'> decreases from 0\.2 at T' = 0\.5 to 0\.1 at T' = 0\.6"):
        WallLaw.from_curve([0.4, 0.5, 0.6], [0.05, 0.2, 0.1], [0.01, 0.05, 0.04], limits_, curve="x")
    with pytest.raises(ValueError, match=r"<V'> > 0 at 1 simulated T'"):
        WallLaw.from_curve([0.4, 0.5], [0.0, 0.2], [0.0, 0.05], limits_, curve="x")
    with pytest.raises(ValueError, match=r"simulated T' = 1\.0 is at or beyond the Coulomb limit"):
        WallLaw.from_curve([0.5, 1.0], [0.1, 0.2], [0.01, 0.05], limits_, curve="x")


def test_missing_and_foreign_files_are_named(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"wall law file '.*nonesuch\.nc' does not exist"):
        WallLaw.from_file(tmp_path / "nonesuch.nc")
    table = tmp_path / "wall_law.csv"
    table.write_text("curve,T\n")
    with pytest.raises(ValueError, match=r"wall_law\.csv': expected the NetCDF product"):
        WallLaw.from_file(table)
    other = tmp_path / "other.nc"
    write_dataset(xr.Dataset({"x": ("a", [1.0], {"long_name": "x", "units": "1"})}, attrs={"title": "t"}), other)
    with pytest.raises(ValueError, match=r"other\.nc' is not a wall-law product"):
        WallLaw.from_file(other)
    garbage = tmp_path / "garbage.nc"
    garbage.write_text("not NetCDF")
    with pytest.raises(ValueError, match=r"garbage\.nc' cannot be read as NetCDF"):
        WallLaw.from_file(garbage)
