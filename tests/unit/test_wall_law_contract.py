"""The wall law as someone else's solver calls it: what goes in, what comes out, and where it is smooth.

The contract of the callables of :class:`stickslip.WallLaw`: real numbers
in, the same shape out (a DataArray keeps its coordinates, a Series its
index); TypeError for what is not real numbers, ValueError naming the value
for a real number outside the law. The inverse is exact; the law is C1 but at
the junctions :attr:`WallLaw.slope_jumps` names. Curves are found by the
labels a user can guess.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from stickslip import WallLaw
from stickslip.analysis.wall_law.product import CONSTANT_NAMES, exact_limits
from stickslip.netcdf import write_dataset
from stickslip.products.integrity import write_checksum

MUETH = {"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}
CUT = {"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5, "truncate": [0.3, None]}


def _curve(T, alpha=0.3, c1=0.5, T_yield=0.0):
    """A smooth monotone <V'>(T') of the eq1 form (0 up to T_yield), and theta' = 1.8 V'^1.5."""
    T = np.asarray(T, dtype=float)
    x = np.clip((T - T_yield) / (1 - T_yield), 0.0, None) ** (1 / alpha)
    V = c1 * x / (1 - x)
    return T, V, 1.8 * V**1.5


def _law(T=None, spec=MUETH, **kw):
    T = np.linspace(0.1, 0.9, 9) if T is None else T
    limits_ = exact_limits(spec, mu=0.6438, tau=1.0, fluctuating="P")
    return WallLaw.from_curve(*_curve(T, **kw), limits_, curve="test")


@pytest.fixture(scope="module")
def law():
    return _law()


METHODS = ("slip_velocity", "tangential_force", "temperature")


# ---------------------------------------------------------------------------
# Numbers in, numbers out, of the input's shape and kind
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_numbers_in_numbers_out_of_the_same_shape(law, method):
    f = getattr(law, method)
    x = np.array([[0.05, 0.2, 0.4], [0.6, 0.8, 0.95]])
    out = f(x)
    assert isinstance(out, np.ndarray) and out.shape == x.shape and out.dtype == np.float64
    for scalar in (0.4, np.float32(0.4), np.float64(0.4), 0, np.int64(0)):
        value = f(scalar)
        assert isinstance(value, float) and np.ndim(value) == 0, type(value)
    assert f(0.4) == f(np.float64(0.4)) == f([0.4])[0] == out[0, 2]
    assert f([]).shape == (0,) and f(np.zeros((2, 0))).shape == (2, 0)
    np.testing.assert_array_equal(f(np.array([0, 0])), f([0.0, 0.0]))  # integers are numbers too
    np.testing.assert_array_equal(f(x.tolist()), out)


@pytest.mark.parametrize("method", METHODS)
def test_a_dataarray_keeps_its_coordinates_and_a_series_its_index(law, method):
    f = getattr(law, method)
    values = np.array([[0.1, 0.3], [0.5, 0.7]])
    da = xr.DataArray(
        values,
        dims=("face", "time"),
        coords={"face": ["north", "south"], "time": [0.0, 1.5], "wall": "top"},
        attrs={"units": "Pa"},
        name="shear",
    )
    out = f(da)
    assert isinstance(out, xr.DataArray) and out.dims == da.dims
    for name, coord in da.coords.items():
        assert out.coords[name].equals(coord), name
    np.testing.assert_array_equal(out.values, f(values))
    assert out.name == method.replace("temperature", "wall_temperature") and out.attrs["units"] == "1"
    assert "units" in da.attrs and da.attrs["units"] == "Pa"  # the input is left as it was
    series = pd.Series([0.1, 0.5], index=pd.Index(["a", "b"], name="face"))
    out = f(series)
    assert isinstance(out, pd.Series) and out.index.equals(series.index)
    np.testing.assert_array_equal(out.to_numpy(), f(series.to_numpy()))
    frame = pd.DataFrame({"north": [0.1, 0.2], "south": [0.3, 0.4]}, index=[10, 20])
    out = f(frame)
    assert isinstance(out, pd.DataFrame) and out.index.equals(frame.index) and out.columns.equals(frame.columns)
    np.testing.assert_array_equal(out.to_numpy(), f(frame.to_numpy()))


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(
    "value, message",
    [
        (None, r"= None: must be real numbers, got NoneType"),
        ("0.5", r"= '0\.5': must be real numbers, got str"),
        (b"0.5", r"= b'0\.5': must be real numbers, got bytes"),
        (True, r"= True: must be real numbers, got bool"),
        (np.array([True, False]), r"holds booleans \(bool\): must be real numbers"),
        (0.5 + 0j, r"holds complex numbers \(complex128\): must be real numbers"),
        (np.array(["0.5"]), r"holds strings"),
        ([0.2, None], r"= None \(element 1 of 2\): must be a real number, got NoneType"),
        ([0.2, "0.3"], r"holds strings"),
        (np.array([0.2, "x"], dtype=object), r"= 'x' \(element 1 of 2\): must be a real number, got str"),
        (np.ma.masked_array([0.2, 0.3], mask=[False, True]), r"is a masked array; .*filled\(\.\.\.\).*compressed"),
    ],
)
def test_what_is_not_a_real_number_is_a_type_error_naming_it(law, method, value, message):
    with pytest.raises(TypeError, match=rf"^{method}: [TV] ?{message}"):
        getattr(law, method)(value)


@pytest.mark.parametrize(
    "method, value, message",
    [
        ("slip_velocity", -0.1, r"T = -0\.1 \(element 0 of 1\) is negative: the law is odd: a reversed shear -T'"),
        ("slip_velocity", [0.2, -1e-300], r"T = -1e-300 \(element 1 of 2\) is negative"),
        ("tangential_force", -0.1, r"V = -0\.1 \(element 0 of 1\) is negative: the law is odd: a reversed slip -V'"),
        ("temperature", -0.1, r"V = -0\.1 \(element 0 of 1\) is negative: theta' depends on the slip's magnitude"),
        ("slip_velocity", -np.inf, r"T = -inf \(element 0 of 1\) is negative"),
        ("slip_velocity", 1.0, r"T = 1\.0 \(element 0 of 1\) is outside \[0, 1\): T' >= 1 is at or beyond the Coulomb"),
        ("tangential_force", np.inf, r"V = inf \(element 0 of 1\): V' must be finite"),
        ("temperature", [0.1, np.nan], r"V = nan \(element 1 of 2\): not a number"),
    ],
)
def test_a_real_number_outside_the_law_is_a_value_error_with_its_own_reason(law, method, value, message):
    with pytest.raises(ValueError, match=rf"^{method}: {message}") as error:
        getattr(law, method)(value)
    if np.all(np.asarray(value) <= 0):
        assert "Coulomb" not in str(error.value)


# ---------------------------------------------------------------------------
# The inverse is exact
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "build",
    [
        lambda: _law(),  # small-force power below the data
        lambda: _law(T=[0.05, 0.3, 0.6, 0.95]),  # coarse, up to the steep Coulomb end
        lambda: _law(T=np.linspace(0.4, 0.9, 6), spec=CUT, T_yield=0.3),  # no slip below the yield
    ],
    ids=["power", "coarse", "yield"],
)
def test_the_inverse_is_exact_both_ways(build):
    law = build()
    T = np.random.default_rng(7).uniform(0.0, 0.999, 20_000)
    T = np.concatenate((T, law.nodes["T"], [0.0, 0.999]))
    V = law.slip_velocity(T)
    back = law.tangential_force(V)
    # Forward of the inverse: V itself, to rounding, that of V' and that of T' times the slope.
    h = 1e-7
    up, down = np.minimum(back + h, 0.9999), np.maximum(back - h, 0.0)
    slope = (law.slip_velocity(up) - law.slip_velocity(down)) / (up - down)
    allowed = 8 * np.finfo(float).eps * (V + back * slope)
    assert np.all(np.abs(law.slip_velocity(back) - V) <= allowed)
    # Inverse of the forward: T itself where the law slides (a no-slip T' maps to the largest T' of its interval).
    sliding = V > 0
    np.testing.assert_allclose(back[sliding], T[sliding], rtol=1e-12, atol=0)
    if law.yield_T is not None:
        assert np.all(back[~sliding] == law.yield_T)
    # The simulated points exactly, and the inverse monotone.
    np.testing.assert_array_equal(
        law.tangential_force(law.nodes["velocity"][law.nodes["velocity"] > 0]),
        law.nodes["T"][law.nodes["velocity"] > 0],
    )
    order = np.argsort(V)
    assert np.all(np.diff(back[order]) >= 0)


# ---------------------------------------------------------------------------
# C1 but where it says
# ---------------------------------------------------------------------------


def _one_sided_slopes(f, x, h=1e-7):
    """Second-order one-sided differences of f at x: (left, right)."""
    left = (3 * f(x) - 4 * f(x - h) + f(x - 2 * h)) / (2 * h)
    right = (-3 * f(x) + 4 * f(x + h) - f(x + 2 * h)) / (2 * h)
    return left, right


def test_the_law_is_c1_but_at_the_junctions_it_names():
    smooth, steep = _law(), _law(T=[0.05, 0.3, 0.6, 0.9])
    assert smooth.slope_jumps == []
    # The coarse curve's last segment cannot take the Coulomb asymptote's slope at T' = 0.9.
    jumps = {(j["function"], j["at"]): j for j in steep.slope_jumps}
    assert ("slip_velocity", 0.9) in jumps
    for law in (smooth, steep):
        named = {(j["function"], j["at"]) for j in law.slope_jumps}
        T_nodes = law.nodes["T"]
        for T in T_nodes:
            left, right = _one_sided_slopes(law.slip_velocity, T)
            if ("slip_velocity", float(T)) in named:
                j = jumps[("slip_velocity", float(T))]
                assert left == pytest.approx(j["left"], rel=1e-4) and right == pytest.approx(j["right"], rel=1e-4)
                assert abs(right / left - 1) > 0.01
            else:
                assert left == pytest.approx(right, rel=1e-4), (law, T)
        for V in law.nodes["velocity"]:
            left, right = _one_sided_slopes(law.temperature, V)
            if ("temperature", float(V)) not in named:
                assert left == pytest.approx(right, rel=1e-4), (law, V)


# ---------------------------------------------------------------------------
# Curves by the labels a user can guess
# ---------------------------------------------------------------------------


def product_file(path, labels, distributions):
    """A wall-law product of len(labels) curves (the same law), written as the pipeline writes it.

    With its checksum beside it, as the pipeline writes it too: opening it compares bytes, where a copy
    without one is read by a child process first (tests/unit/test_robust_wall_law_file.py tests that path).
    """
    T, V, theta = _curve(np.linspace(0.1, 0.9, 9))
    limits_ = exact_limits(MUETH, mu=0.6438, tau=1.0, fluctuating="P")
    n, c = len(labels), len(CONSTANT_NAMES)

    def per_curve(value):
        return ("curve", np.array([value] * n))

    one = {"units": "1"}
    ds = xr.Dataset(
        {
            "velocity": (("curve", "T"), np.tile(V, (n, 1)), one),
            "temperature": (("curve", "T"), np.tile(theta, (n, 1)), one),
            **{
                f"constant_{k}": (("curve", "constant"), np.full((n, c), 0.5), one)
                for k in ("estimate", "ci_low", "ci_high")
            },
            "constant_convention": (("curve", "constant"), np.full((n, c), "velocity-weighted")),
            "coulomb_T": (*per_curve(limits_["coulomb_T"]), one),
            "coulomb_constant": (*per_curve(limits_["coulomb_constant"]), one),
            "yield_T": (*per_curve(np.nan), one),
            "small_force_velocity_exponent": (*per_curve(limits_["velocity_exponent"]), one),
            "small_force_beta": (*per_curve(limits_["beta_exponent"]), one),
        },
        coords={
            "curve": ("curve", np.array(labels)),
            "T": ("T", T, one),
            "constant": ("constant", np.array(CONSTANT_NAMES)),
            "mu": (*per_curve(0.6438), one),
            "tau": (*per_curve(1.0), one),
            "fluctuating": per_curve("P"),
            "integrator": per_curve("exact"),
            "distribution": ("curve", np.array(distributions)),
            "distribution_id": ("curve", np.array([f"id-{d}" for d in distributions])),
            "distribution_spec": per_curve(json.dumps(MUETH, sort_keys=True)),
        },
        attrs={"title": "a wall-law product", "estimator": "time"},
    )
    write_dataset(ds, path)
    write_checksum(path)
    return path


def test_a_curve_is_found_by_its_label_its_value_or_its_distribution(tmp_path):
    path = product_file(tmp_path / "wall_law.nc", ["distribution=mine", "distribution=mueth"], ["mine", "mueth"])
    assert WallLaw.from_file(path, curve="distribution=mine").curve == "distribution=mine"
    law = WallLaw.from_file(path, curve="mine")
    assert law.curve == "distribution=mine" and law.metadata["distribution_id"] == "id-mine"
    assert law.slip_velocity(0.5) == _law().slip_velocity(0.5)
    with pytest.raises(ValueError, match=r"curve = 'other' is not in .*: choose one of 'distribution=mine', "):
        WallLaw.from_file(path, curve="other")
    with pytest.raises(TypeError, match=r"curve = 3: must be a curve label \(str\)"):
        WallLaw.from_file(path, curve=3)
    # Two axes: a part names the curve when no other has it, else the match is named.
    two = product_file(
        tmp_path / "two.nc",
        ["distribution=mine, mu=0.45", "distribution=mine, mu=0.6", "distribution=mueth, mu=0.45"],
        ["mine", "mine", "mueth"],
    )
    assert WallLaw.from_file(two, curve="mu=0.6").curve == "distribution=mine, mu=0.6"
    assert WallLaw.from_file(two, curve="mine, mu=0.45").curve == "distribution=mine, mu=0.45"
    with pytest.raises(ValueError, match=r"curve = 'mine' names 2 curves of .*: choose one of 'distribution=mine, mu"):
        WallLaw.from_file(two, curve="mine")
