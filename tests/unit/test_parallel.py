"""Work spread over processes gives what one process gives, in order: the points a run's dataset reads."""

import numpy as np
import pytest
import xarray as xr

from stickslip.forces.distributions import DEFAULT_SPEC, make_distribution
from stickslip.parallel import map_ordered
from stickslip.products import integrity
from stickslip.products.points import simulate_batch
from stickslip.simulation.grid import Point, distribution_id

DISTRIBUTION = distribution_id(make_distribution(DEFAULT_SPEC))


def test_results_come_in_the_order_of_the_items_whatever_the_workers():
    items = list(range(7))
    for workers in (1, 2, 3, 10):
        assert map_ordered(np.sqrt, items, workers) == [np.sqrt(i) for i in items]
    assert map_ordered(np.sqrt, [], 2) == []


def test_an_error_in_a_worker_is_raised_here():
    with pytest.raises(ValueError, match="math domain error"):
        map_ordered(_log, [1.0, -1.0, 2.0], 2)


def _log(x):
    import math

    return math.log(x)


def test_points_read_over_two_processes_are_those_read_in_one(tmp_path):
    points = [Point(DISTRIBUTION, "P", "exact", 1.0, 0.6438, 1000, 20, 2, seed, T, stream=2)
              for seed in (1, 2) for T in (0.3, 0.6, 0.9)]  # fmt: skip
    paths = [str(tmp_path / point.path) for point in points]
    simulate_batch(paths, {DISTRIBUTION: DEFAULT_SPEC}, {}, threads=1, code="c", record=tmp_path / "r.json",
                   writer="t")  # fmt: skip
    one, two = (
        map_ordered(integrity.read_verified_point, paths, 1),
        map_ordered(integrity.read_verified_point, paths, 2),
    )
    assert [float(ds["T"].values[0]) for ds in two] == [point.T for point in points]
    for a, b in zip(one, two, strict=True):
        xr.testing.assert_identical(a, b)
        for name in [*a.data_vars, *a.coords]:
            assert a[name].values.tobytes() == b[name].values.tobytes(), name
    # A damaged point is named from the worker that read it.
    with open(paths[4], "r+b") as handle:
        handle.seek(-3, 2)
        handle.write(b"\x01")
    with pytest.raises(integrity.CorruptPoint, match="sha256 mismatch"):
        map_ordered(integrity.read_verified_point, paths, 2)
