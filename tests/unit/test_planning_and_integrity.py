"""Planning and integrity in-process: the cost model, the budget, dry-run detection, point checksums.

What the same code does inside Snakemake (a refused plan, a damaged point found
before any job) is tested in tests/pipeline/test_stale_and_damaged.py.
"""

import pytest

from stickslip import integrity, planning
from stickslip.forces import STREAMS
from stickslip.grid import Point


def test_dry_run_detection():
    from stickslip.provenance import dry_run

    for argv in (["-n"], ["-np"], ["--dry-run"], ["--dryrun"], ["--cores", "2", "-qn"]):
        assert dry_run(argv), argv
    for argv in ([], ["--cores", "2"], ["-p"], ["--configfile", "config/n.yaml"], ["-c2"]):
        assert not dry_run(argv), argv


def _point(**values):
    base = dict(
        distribution="d",
        fluctuating="P",
        integrator="exact",
        tau=1.0,
        mu=0.6,
        intervals=4_000_000,
        burn_in=1000,
        replicas=16,
        seed=1,
        T=0.5,
    )
    return Point(**(base | values))


def test_cost_model():
    # A paper point at the measured rate of its stream, and Euler's steps per interval.
    rates = planning.EXACT_INTERVALS_PER_SECOND
    assert planning.point_cpu_seconds(_point()) == pytest.approx(16 * 4_001_000 / rates[1])
    assert planning.point_cpu_seconds(_point(stream=2)) == pytest.approx(16 * 4_001_000 / rates[2])
    assert set(rates) == set(STREAMS)
    euler = planning.point_cpu_seconds(_point(integrator="euler-0.01"))
    assert euler == pytest.approx(16 * 4_001_000 * 100 / planning.EULER_STEPS_PER_SECOND)
    assert planning.time_limit_minutes(_point()) == 2
    assert planning.time_limit_minutes(_point(intervals=10**10)) == pytest.approx(
        planning.TIME_LIMIT_FACTOR * 16 * (10**10 + 1000) / rates[1] / 60, abs=1
    )


def test_plan_counts_only_points_without_a_file(tmp_path):
    done, todo = _point(T=0.2), _point(T=0.4, replicas=32)
    (tmp_path / done.path).parent.mkdir(parents=True)
    (tmp_path / done.path).write_bytes(b"x")
    plan = planning.plan([done, todo, todo], tmp_path)
    assert (plan.points, plan.to_simulate) == (2, 1)
    assert plan.cpu_hours == pytest.approx(planning.point_cpu_seconds(todo) / 3600)
    assert plan.largest_job.endswith(todo.path)
    with pytest.raises(ValueError, match=r"max_cpu_hours = 0\.001"):
        planning.check_budget(plan, 0.001, "max_cpu_hours")
    planning.check_budget(plan, 1.0)


@pytest.mark.parametrize("value", ["many", 0, -1, float("nan"), float("inf"), True])
def test_max_cpu_hours_must_be_a_positive_number(value):
    with pytest.raises(ValueError, match=f"call config: max_cpu_hours = {value!r}"):
        planning.max_cpu_hours({"max_cpu_hours": value}, "call config")
    assert planning.max_cpu_hours({}) == planning.DEFAULT_MAX_CPU_HOURS


def test_checksums_find_truncation_and_flips(tmp_path):
    point = tmp_path / "T0.5.nc"
    point.write_bytes(bytes(range(256)) * 10)
    integrity.write_checksum(point)
    assert integrity.damage(point) is None
    assert integrity.checksum_path(point).read_text().splitlines()[1].endswith("  T0.5.nc")  # sha256sum -c format
    point.write_bytes(bytes(range(256)) * 10 + b"\0")
    assert "bytes, but" in integrity.damage(point, full=False)
    point.write_bytes(bytes(reversed(range(256))) * 10)
    assert integrity.damage(point, full=False) is None and "sha256 mismatch" in integrity.damage(point)
    with pytest.raises(integrity.CorruptPoint, match=r"T0\.5\.nc"):
        integrity.verify_point(point)
    integrity.checksum_path(point).write_text("garbage")
    assert "checksum file" in integrity.damage(point)
