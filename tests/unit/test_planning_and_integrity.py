"""Planning and integrity in-process: the cost model, the budget, dry-run detection, point checksums.

What the same code does inside Snakemake (a refused plan, a damaged point found
before any job) is tested in tests/pipeline/test_stale_and_damaged.py.
"""

import os
from pathlib import Path

import pytest

from stickslip.forces.distributions import STREAMS
from stickslip.products import integrity
from stickslip.simulation.grid import Point
from stickslip.workflow import planning


def test_dry_run_detection():
    from stickslip.workflow.snakemake_call import dry_run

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
    # A paper point: its forces at its stream's rate, then the kernel for its one T'; Euler's steps per interval.
    n = 16 * 4_001_000
    forces, kernel = planning.FORCE_INTERVALS_PER_SECOND, planning.EXACT_KERNEL_INTERVALS_PER_SECOND
    assert planning.curve_cpu_seconds([_point()]) == pytest.approx(n / forces[1] + n / kernel)
    assert planning.curve_cpu_seconds([_point(stream=2)]) == pytest.approx(n / forces[2] + n / kernel)
    assert set(forces) == set(STREAMS)
    euler = planning.curve_cpu_seconds([_point(integrator="euler-0.01")])
    assert euler == pytest.approx(n / forces[1] + n * 100 / planning.EULER_STEPS_PER_SECOND)
    # A curve's T' together draw its forces once.
    curve = [_point(T=0.2), _point(T=0.5), _point(T=0.8)]
    assert planning.curve_cpu_seconds(curve) == pytest.approx(n / forces[1] + 3 * n / kernel)
    assert planning.curve_cpu_seconds(curve) == pytest.approx(
        planning.cpu_seconds(
            replicas=16, intervals=4_000_000, burn_in=1000, integrator="exact", tau=1.0, stream=1, n_T=3
        )
    )
    assert planning.time_limit_minutes(planning.curve_cpu_seconds([_point()])) == 2
    seconds = planning.curve_cpu_seconds([_point(intervals=10**10)])
    assert planning.time_limit_minutes(seconds) == pytest.approx(
        planning.TIME_LIMIT_FACTOR * (seconds + planning.BATCH_START_SECONDS) / 60, abs=1
    )
    assert seconds == pytest.approx(16 * (10**10 + 1000) * (1 / forces[1] + 1 / kernel))


def test_the_plan_counts_the_points_of_its_batches():
    small, large = _point(T=0.2), _point(T=0.4, replicas=32)
    plan = planning.plan(5, planning.batches([small, large, large], slots=2, batch_seconds=20.0))
    assert (plan.points, plan.to_simulate, plan.batches) == (5, 2, 2)
    assert plan.cpu_hours == pytest.approx(
        (planning.curve_cpu_seconds([small]) + planning.curve_cpu_seconds([large])) / 3600
    )
    assert plan.largest_job.endswith(", 1 point") and plan.largest_job.startswith("batch ")
    with pytest.raises(ValueError, match=r"max_cpu_hours = 0\.001"):
        planning.check_budget(plan, 0.001, "max_cpu_hours")
    planning.check_budget(plan, 1.0)


def _many(n, **values):
    return [_point(T=round(0.01 * (i + 1), 6), **values) for i in range(n)]


def _costs(points):
    """A curve's total estimated work, the share of it each point carries, and its forces alone."""
    total = planning.curve_cpu_seconds(points)
    kernel = planning.curve_cpu_seconds(points[:2]) - planning.curve_cpu_seconds(points[:1])
    return total, total / len(points), planning.curve_cpu_seconds([points[0]]) - kernel


def test_batches_keep_every_slot_busy_and_carry_at_least_the_batch_seconds():
    points = _many(90)  # 90 paper points of one curve
    total, share, forces = _costs(points)
    # Little work for the slots: one batch per slot, however short.
    few = planning.batches(points[:3], slots=2, batch_seconds=1e6)
    assert [len(batch.points) for batch in few] == [2, 1]
    # Never more batches than points.
    assert len(planning.batches(points[:3], slots=8, batch_seconds=1.0)) == 3
    # Plenty: slots * k batches, each at least batch_seconds, about equal.
    for slots, target in ((2, 20.0), (3, 20.0), (4, 60.0), (1, 1.0)):
        cut = planning.batches(points, slots=slots, batch_seconds=target)
        assert len(cut) % slots == 0 or len(cut) == len(points)
        assert min(batch.seconds for batch in cut) >= min(target, total / slots) - share
        assert max(b.seconds for b in cut) - min(b.seconds for b in cut) <= share * (1 + 1e-9)
        k = len(cut) // slots
        assert len(cut) == len(points) or (k + 1) * slots * target > total  # the largest such k
        # Every point once, each batch in path order, the batches one stretch after another.
        assert [p.path for batch in cut for p in batch.points] == sorted(p.path for p in points)
        # One curve cut in len(cut) pieces: each piece draws the curve's forces.
        assert sum(batch.seconds for batch in cut) == pytest.approx(total + (len(cut) - 1) * forces)


def test_batches_keep_the_points_of_a_curve_together():
    # Three curves of 30 T' (mu apart), cut in two and in four: a batch holds whole curves and parts at its ends.
    points = [point for mu in (0.5, 0.6, 0.7) for point in _many(30, mu=mu)]
    for count in (2, 4):
        cut = planning.batches(points, slots=count, batch_seconds=1e9)  # one batch a slot
        assert len(cut) == count
        pieces = [{p.mu for p in batch.points} for batch in cut]
        assert sum(len(piece) for piece in pieces) <= 3 + count - 1
        for batch in cut:
            by_mu = {mu: [p for p in batch.points if p.mu == mu] for mu in {p.mu for p in batch.points}}
            assert batch.seconds == pytest.approx(sum(planning.curve_cpu_seconds(c) for c in by_mu.values()))


def test_on_a_cluster_no_batch_is_below_the_batch_seconds_unless_all_the_work_is():
    points = _many(90)
    total, _, _ = _costs(points)
    # Work for 9 batches, 100 slots: locally 90 batches of one point, on a cluster 9.
    target = total / 9
    assert len(planning.batches(points, slots=100, batch_seconds=target)) == 90
    strict = planning.batches(points, slots=100, batch_seconds=target * 0.999, strict=True)
    assert len(strict) == 9 and min(batch.seconds for batch in strict) >= target * 0.999
    # Less work than one batch: one.
    assert len(planning.batches(points[:3], slots=4, batch_seconds=1e6, strict=True)) == 1
    # Enough for every slot: the same batches either way.
    names = [b.name for b in planning.batches(points, slots=2, batch_seconds=20.0)]
    assert names == [b.name for b in planning.batches(points, slots=2, batch_seconds=20.0, strict=True)]


def test_batch_names_depend_on_their_points_and_the_code_only():
    points = _many(10)
    cut = planning.batches(points, slots=2, batch_seconds=1.0, code="abc")
    assert [batch.name for batch in cut] == [
        batch.name
        for batch in planning.batches(list(reversed(points)) + points[:3], slots=2, batch_seconds=1.0, code="abc")
    ]
    assert [batch.name.split("-")[0] for batch in cut] == [f"{i}of{len(cut)}" for i in range(1, len(cut) + 1)]
    other = planning.batches(points, slots=2, batch_seconds=1.0, code="abd")
    assert not {b.name for b in cut} & {b.name for b in other}
    assert planning.batches([], slots=2, batch_seconds=1.0) == []


@pytest.mark.parametrize("value", ["long", 0, -5, float("nan"), float("inf"), False])
def test_batch_seconds_must_be_a_positive_number(value):
    with pytest.raises(ValueError, match=f"call config: batch_seconds = {value!r}"):
        planning.batch_seconds({"batch_seconds": value}, True, "call config")
    assert planning.batch_seconds({}, True) == planning.LOCAL_BATCH_SECONDS
    assert planning.batch_seconds({}, False) == planning.CLUSTER_BATCH_SECONDS
    assert planning.batch_seconds({"batch_seconds": 5}, False) == 5.0


def test_points_to_simulate_are_the_missing_and_those_other_code_wrote(tmp_path):
    paths = {name: tmp_path / f"{name}.nc" for name in ("done", "missing", "no_checksum", "old_code", "unrecorded")}
    for name, path in paths.items():
        if name != "missing":
            path.write_bytes(name.encode() * 100)
    integrity.write_checksum(paths["done"], "now")
    integrity.write_checksum(paths["old_code"], "before")
    integrity.write_checksum(paths["unrecorded"])  # written before points recorded their code
    assert integrity.recorded(paths["done"]).code == "now" and integrity.recorded(paths["unrecorded"]).code is None
    found = integrity.to_simulate(paths.values(), "now")
    assert sorted(path.name for path in found) == ["missing.nc", "no_checksum.nc", "old_code.nc", "unrecorded.nc"]
    # A truncated point is refused, by name, whatever its code.
    paths["done"].write_bytes(b"x")
    with pytest.raises(integrity.CorruptPoint, match=r"done\.nc: 1 bytes, but 400 were written"):
        integrity.to_simulate(paths.values(), "now")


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
    integrity.write_checksum(point, "0123abcd")
    assert integrity.checksum_path(point).read_text().splitlines()[2].endswith("  T0.5.nc")
    assert integrity.damage(point) is None and integrity.recorded(point).code == "0123abcd"
    point.write_bytes(bytes(range(256)) * 10 + b"\0")
    assert "bytes, but" in integrity.damage(point, full=False)
    point.write_bytes(bytes(reversed(range(256))) * 10)
    assert integrity.damage(point, full=False) is None and "sha256 mismatch" in integrity.damage(point)
    with pytest.raises(integrity.CorruptPoint, match=r"T0\.5\.nc"):
        integrity.verify_point(point)
    integrity.checksum_path(point).write_text("garbage")
    assert "checksum file" in integrity.damage(point)


def _dataset_of(points, path):
    """A run dataset that records being made of ``points`` (as the aggregate job writes it)."""
    import netCDF4

    with netCDF4.Dataset(path, "w") as nc:
        nc.setncattr(integrity.POINTS_ATTRIBUTE, integrity.points_digest(points))


def test_the_points_record_holds_the_points_checksums_and_its_date_says_whether_the_dataset_is_made_of_them(tmp_path):
    import time

    points = [tmp_path / f"T0.{k}.nc" for k in (1, 2, 3)]
    for k, point in enumerate(points):
        point.write_bytes(b"point %d" % k)
        integrity.write_checksum(point, "code")
    missing, finished = integrity.point_states(points, "code")
    assert missing == [] and list(finished) == [str(point) for point in points]
    record, dataset = tmp_path / "run/points.txt", tmp_path / "run/dataset.nc"

    # No dataset yet: a new record, dated now, for the dataset to be made.
    before = time.time_ns()
    assert integrity.write_points_record(finished, record, dataset)
    assert record.read_text().splitlines() == [f"{finished[str(p)]}  {p}" for p in points]
    assert record.stat().st_mtime_ns >= before - 10_000_000  # the file system's clock ticks coarser than ns
    inode = record.stat().st_ino

    # A point dated in the future (a copy that kept times, a clock ahead): nothing changes.
    os.utime(points[0], ns=(4_102_444_800 * 10**9,) * 2)  # 2100
    stat = record.stat()
    assert integrity.write_points_record(finished, record, dataset)
    assert (record.stat().st_mtime_ns, record.stat().st_ino) == (stat.st_mtime_ns, inode)

    # The dataset made of exactly these points, before the record changed (the call that simulated
    # the last of them): the new record is dated no later than the dataset, which is not made again.
    _dataset_of(points, dataset)
    os.utime(dataset, ns=(10**18, 10**18))
    fewer = dict(list(finished.items())[1:])
    assert integrity.write_points_record(fewer, record, dataset, pending=True)  # the first point is simulated
    assert record.stat().st_mtime_ns > dataset.stat().st_mtime_ns  # the dataset waits for it
    assert integrity.write_points_record(finished, record, dataset)
    assert record.stat().st_mtime_ns == dataset.stat().st_mtime_ns

    # A point's bytes changed (another valid point put in its place): the dataset is not made of them.
    points[1].write_bytes(b"another point")
    integrity.write_checksum(points[1], "code")
    _, changed = integrity.point_states(points, "code")
    assert integrity.write_points_record(changed, record, dataset)
    assert record.stat().st_mtime_ns > dataset.stat().st_mtime_ns

    # A dataset dated in the future that must be made again is dated back, so that it looks older.
    os.utime(dataset, ns=(4_102_444_800 * 10**9,) * 2)
    assert integrity.write_points_record(fewer, record, dataset)
    assert dataset.stat().st_mtime_ns < record.stat().st_mtime_ns <= time.time_ns()

    # An unchanged record dated in the future is dated now.
    os.utime(record, ns=(4_102_444_800 * 10**9,) * 2)
    assert integrity.write_points_record(fewer, record, dataset)
    assert record.stat().st_mtime_ns <= time.time_ns()

    # No finished point: nothing for a dataset to wait for, and no stale list left.
    assert not integrity.write_points_record({}, record, dataset)
    assert not record.exists()
    assert not integrity.write_points_record({}, record, dataset)


def test_a_damaged_points_record_is_rewritten(tmp_path):
    point = tmp_path / "T0.5.nc"
    point.write_bytes(b"point")
    integrity.write_checksum(point, "code")
    record = tmp_path / "points.txt"
    record.write_bytes(b"\xff\xfe not UTF-8\n")  # every call sets this file: a damaged one is rewritten
    assert integrity.write_points_record(integrity.point_states([point], "code")[1], record, tmp_path / "dataset.nc")
    assert record.read_text() == f"{integrity.recorded(point).sha256}  {point}\n"


def test_a_batch_request_names_the_call_that_planned_it():
    point = Point(
        distribution="d", fluctuating="P", integrator="exact", tau=1.0, mu=0.6, T=0.4,
        intervals=100, burn_in=10, replicas=2, seed=1, stream=2,
    )  # fmt: skip
    (batch,) = planning.batches([point], slots=1, batch_seconds=1.0)
    first, again = planning.request(batch, planning.call_id()), planning.request(batch, planning.call_id())
    # The same points planned again make another request: Snakemake must not take it for the last one.
    assert first["points"] == again["points"] == [f"results/{point.path}"] and first != again


def test_verify_lists_each_runs_missing_points(tmp_path, capsys):
    import yaml

    from stickslip.cli import main
    from stickslip.workflow.configuration import check_runs, merge_override

    results, config_dir = tmp_path / "results", Path(__file__).parents[2] / "config"
    paper, test = (yaml.safe_load((config_dir / name).read_text()) for name in ("config.yaml", "test.yaml"))
    config, grid = check_runs(merge_override(paper, test), config_dir, config_dir / "schema.yaml")["test"]
    (results / "test").mkdir(parents=True)
    (results / "test/config.yaml").write_text(yaml.safe_dump(config))  # as rule resolved_config writes it
    points = [results / point.path for point in grid.points()]
    for point in points[1:]:
        point.parent.mkdir(parents=True, exist_ok=True)
        point.write_bytes(b"x")
        integrity.checksum_path(point).write_text("x")
    integrity.checksum_path(points[2]).unlink()  # a write that never finished: missing too

    (results / "notes").mkdir()
    (results / "notes/config.yaml").write_text("grid: [not, a, run]\n")  # passed over
    assert integrity.missing_points(results) == [("test", points[0]), ("test", points[2])]
    capsys.readouterr()
    assert main(["verify", str(results)]) == 1
    out = capsys.readouterr().out
    assert f"{points[0]}: missing (a point of run test)" in out and "2 points of the runs" in out


def test_a_damaged_config_stamp_is_rewritten(tmp_path):
    from stickslip.workflow.stamps import refresh_config_stamp

    stamp = tmp_path / "stamps/fit.json"
    stamp.parent.mkdir()
    stamp.write_bytes(b"\xff\xfe{}")
    assert refresh_config_stamp({"bootstrap": 50}, stamp)
    assert not refresh_config_stamp({"bootstrap": 50}, stamp)


def _grid(**axes):
    from stickslip.simulation.grid import RunGrid

    grid = {
        "distribution": {"mueth": {"family": "mueth"}, "exp": {"family": "exponential"}},
        "fluctuating": ["P", "both"],
        "integrator": ["exact", "euler-0.01"],
        "tau": [1.0, 0.001],
        "mu": [0.5, 0.6, 0.7],
        "intervals": [1000, 3000],
        "burn_in": [10, 20],
        "replicas": [2, 4],
        "seed": [1],
        "T": [0.1, 0.5, 0.9],
    }
    return RunGrid({"name": "g", "grid": grid | axes, "stream": 2})


def test_a_grids_points_and_cost_are_counted_from_its_axes_as_listing_them_would():
    from stickslip.simulation.grid import by_curve

    grid = _grid()
    points = grid.points()
    assert planning.grid_points(grid) == len(points) == 2 * 2 * 2 * 2 * 3 * 2 * 2 * 2 * 3
    listed = sum(planning.curve_cpu_seconds(curve) for curve in by_curve(points))
    assert planning.grid_cpu_seconds(grid) == pytest.approx(listed, rel=1e-12)


def test_a_grid_too_large_to_plan_is_refused_at_once_with_the_cost_of_simulating_it():
    import time

    mu = [round(0.1 + 1e-6 * k, 7) for k in range(10_000)]
    T = [round(0.01 + 0.0098 * k, 4) for k in range(100)]
    grid = _grid(
        mu=mu, T=T, distribution={"mueth": {"family": "mueth"}}, fluctuating=["P"], integrator=["exact"],
        tau=[1.0], intervals=[1000], burn_in=[10], replicas=[4],
    )  # fmt: skip
    assert planning.grid_points(grid) == 10**6
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"call config: 1000000 points \(run g: 1000000 points\), more than") as error:
        planning.check_grid_sizes({"g": grid}, slots=2, batch_seconds=20.0, strict=False, source="call config")
    assert time.perf_counter() - start < 1.0
    seconds = planning.grid_cpu_seconds(grid)
    count = planning.batch_count(seconds, 10**6, slots=2, batch_seconds=20.0)
    hours = (seconds + count * planning.BATCH_START_SECONDS) / 3600
    assert f"({hours:.3g} CPU-hours" in str(error.value)
    # The batches counted are those the plan line would count: batches() cuts as many.
    small = _grid()
    for slots, strict in ((2, False), (64, False), (2, True)):
        batches = planning.batches(small.points(), slots=slots, batch_seconds=20.0, strict=strict)
        seconds = planning.grid_cpu_seconds(small)
        counted = planning.batch_count(seconds, len(small.points()), slots=slots, batch_seconds=20.0, strict=strict)
        assert len(batches) == counted
    planning.check_grid_sizes({"g": small}, slots=2, batch_seconds=20.0, strict=False)  # small enough: passes


def test_the_budget_refusal_gives_the_cpu_hours_of_the_plan_line():
    plan = planning.Plan(points=10, to_simulate=10, cpu_hours=47.9, batches=400, largest_job_hours=0.2,
                         largest_job="batch x", other_jobs=12)  # fmt: skip
    line = planning.describe(plan)
    assert f"({plan.total_cpu_hours:.3g} CPU-hours" in line and plan.total_cpu_hours > 48
    with pytest.raises(ValueError, match=f"about {plan.total_cpu_hours:.3g} CPU-hours"):
        planning.check_budget(plan, 48.0)


def test_a_yaml_alias_bomb_is_refused_at_once_naming_its_key(tmp_path):
    import time

    import yaml

    from stickslip.workflow.configuration import ConfigError, check_run

    lines = ["name: bomb", "x0: &a0 [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]"]
    lines += [f"x{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 9)]
    config = yaml.safe_load("\n".join([*lines, "grid:", "  T: *a8"]))
    del config["x0"], config["x1"], config["x2"], config["x3"], config["x4"], config["x5"], config["x6"]
    del config["x7"], config["x8"]
    start = time.perf_counter()
    schema = Path(__file__).parents[2] / "config/schema.yaml"
    with pytest.raises(ConfigError, match=r"bomb\.yaml: grid\.T holds 1000000000 values"):
        check_run(config, schema, "bomb.yaml")
    assert time.perf_counter() - start < 1.0
    assert planning.config_values({"grid": {"T": [0.1] * 10}}) is None


def test_the_schema_and_the_guide_give_the_limit_of_points_a_call_plans():
    import yaml

    root = Path(__file__).parents[2]
    schema = yaml.safe_load((root / "config/schema.yaml").read_text())
    assert f"more than {planning.MAX_PLANNED_POINTS} points" in schema["properties"]["max_cpu_hours"]["description"]
    guide = " ".join((root / "docs/guide/reproducing.md").read_text().split())
    assert f"more than {planning.MAX_PLANNED_POINTS:,} points".replace(",", " ") in guide


def test_the_executor_comes_from_the_command_line_and_the_profiles(tmp_path, monkeypatch):
    from stickslip.workflow.snakemake_call import executes_locally, executor_of

    root = Path(__file__).parents[2]
    monkeypatch.chdir(tmp_path)
    default = str(root / "profiles/default")
    slurm = str(root / "profiles/slurm")
    assert executor_of([], {}, default) is None and executes_locally([], {}, default)
    assert executor_of(["--profile", slurm, "--jobs", "2", "-n"], {}, default) == "slurm"
    assert not executes_locally([f"--profile={slurm}", "--config", "batch_seconds=5"], {}, default)
    assert executor_of(["--profile", slurm, "--executor", "local"], {}, default) == "local"
    assert executor_of(["-e", "slurm", "--cores", "2"], {}, default) == "slurm"
    assert executor_of([], {"SNAKEMAKE_PROFILE": slurm}, default) == "slurm"
    # A workflow profile overrides the global one; "none" uses none.
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine/config.yaml").write_text("executor: local\njobs: 3\n")
    assert executor_of(["--profile", slurm, "--workflow-profile", "mine"], {}, default) == "local"
    assert executor_of(["--profile", slurm, "--workflow-profile", "none"], {}, default) == "slurm"
    assert executes_locally(["--profile", "mine"], {}, default)


def test_a_config_stamp_dated_in_the_future_is_dated_now_unless_in_a_dry_run(tmp_path):
    import time

    from stickslip.workflow.stamps import refresh_config_stamps

    stamp = str(tmp_path / "fit.json")
    assert refresh_config_stamps({stamp: {"bootstrap": 50}}, lock_dir=None) == []
    future = 4_102_444_800 * 10**9  # 2100
    os.utime(stamp, ns=(future, future))
    refresh_config_stamps({stamp: {"bootstrap": 50}}, dry_run=True, lock_dir=None)
    assert os.stat(stamp).st_mtime_ns == future  # a dry run changes nothing
    refresh_config_stamps({stamp: {"bootstrap": 50}}, lock_dir=None)
    assert os.stat(stamp).st_mtime_ns <= time.time_ns()
