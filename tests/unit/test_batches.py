"""A batch of points in-process: every cut of the points into batches gives the same numbers, and what a batch writes."""

import json

import numpy as np
import pytest

from stickslip.forces.distributions import DEFAULT_SPEC, make_distribution
from stickslip.netcdf import read_dataset
from stickslip.products import integrity
from stickslip.products.points import simulate_batch, simulate_curve
from stickslip.simulation.grid import Point, distribution_id

DISTRIBUTION = distribution_id(make_distribution(DEFAULT_SPEC))
SPECS = {DISTRIBUTION: DEFAULT_SPEC}
POINTS = [
    Point(DISTRIBUTION, fluctuating, "exact", 1.0, 0.6438, 2000, 50, 3, 7, T, stream=2)
    for fluctuating in ("P", "T")
    for T in (0.3, 0.7)
]


def _simulate(results, cut, threads=1):
    """Simulate POINTS under ``results`` in the batches ``cut`` (lists of indices, in the order given)."""
    paths = [results / point.path for point in POINTS]
    for n, indices in enumerate(cut):
        batch = [str(paths[i]) for i in indices]
        simulate_batch(batch, SPECS, {}, threads=threads, code="code", record=results / f"b{n}.json", writer="test")
    return paths


def test_every_cut_into_batches_gives_the_same_points(tmp_path):
    # One batch simulates each curve's two T' together on shared forces; the singles simulate each T' alone.
    reference = _simulate(tmp_path / "one", [[0, 1, 2, 3]])
    for name, cut, threads in (
        ("singles", [[3], [1], [0], [2]], 1),
        ("pairs", [[2, 0], [3, 1]], 2),
        ("reversed", [[3, 2, 1, 0]], 1),
    ):
        for expected, found in zip(reference, _simulate(tmp_path / name, cut, threads), strict=True):
            a, b = read_dataset(expected), read_dataset(found)
            assert set(a.data_vars) == set(b.data_vars) and set(a.coords) == set(b.coords)
            for var in [*a.data_vars, *a.coords]:
                assert np.array_equal(a[var].values, b[var].values, equal_nan=True), (name, found, var)
                assert a[var].attrs == b[var].attrs and a[var].dims == b[var].dims, (name, found, var)
            a.attrs.pop("history"), b.attrs.pop("history")  # when it was written
            assert a.attrs == b.attrs, (name, found)


def test_a_batch_writes_each_point_with_its_checksum_and_code_then_its_record(tmp_path):
    paths = _simulate(tmp_path, [[1, 0]])
    for path, point in zip(paths, POINTS[:2], strict=False):
        assert integrity.damage(path) is None  # its checksum, and the parameters its name says
        assert integrity.recorded(path).code == "code"
        assert read_dataset(path)["T"].values.tolist() == [point.T]
    record = json.loads((tmp_path / "b0.json").read_text())
    assert record["code"] == "code"
    assert record["points"] == [
        {"path": str(path), "sha256": integrity.recorded(path).sha256} for path in (paths[1], paths[0])
    ]
    assert not (tmp_path / POINTS[2].path).exists()


def test_a_batch_refuses_what_it_cannot_simulate_before_any_point(tmp_path):
    good = str(tmp_path / POINTS[0].path)
    with pytest.raises(ValueError, match="not a point path"):
        simulate_batch(
            [good, str(tmp_path / "T0.5.nc")], SPECS, {}, threads=1, code="c", record=tmp_path / "r.json", writer="t"
        )
    with pytest.raises(ValueError, match=f"no spec for the distribution\\(s\\) {DISTRIBUTION}"):
        simulate_batch([good], {}, {}, threads=1, code="c", record=tmp_path / "r.json", writer="t")
    assert not (tmp_path / POINTS[0].path).exists() and not (tmp_path / "r.json").exists()


def test_a_curve_is_simulated_together_only_when_its_points_differ_in_T_alone(tmp_path):
    mixed = [POINTS[0], POINTS[2]]  # P and T fluctuating: two curves
    with pytest.raises(ValueError, match="are not one curve"):
        simulate_curve(
            mixed, [tmp_path / p.path for p in mixed], make_distribution(DEFAULT_SPEC), threads=1, code="c", writer="t"
        )
    assert not list(tmp_path.rglob("*.nc"))
    assert POINTS[0].curve == POINTS[1].curve != POINTS[2].curve
