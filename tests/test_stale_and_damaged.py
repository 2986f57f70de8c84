"""Issue 9, section 7: stale products without Snakemake's metadata, damaged points, impossible work."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import REPO, copy_workflow, jobs_planned, jobs_run, snakemake

from stickslip import integrity, planning
from stickslip.forces import STREAMS
from stickslip.grid import Point
from stickslip.io import read_dataset

DATASET = "results/test/dataset.nc"
FITS = "results/test/fits.json"
# One value: --configfile takes several, and would swallow the targets after it.
CONFIG = "--configfile=config/small.yaml"


def _config(**grid):
    config = yaml.safe_load((REPO / "config/test.yaml").read_text())
    config["grid"].update(grid)
    return config


def _workdir(tmp_path, config):
    workdir = copy_workflow(tmp_path)
    (workdir / "config/small.yaml").write_text(yaml.safe_dump(config))
    return workdir


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    """Dataset and fits of the tiny run, made once in a copy of the workflow."""
    workdir = _workdir(tmp_path_factory.mktemp("finished"), _config())
    snakemake(workdir, DATASET, FITS, "--cores", "2", CONFIG)
    return workdir


@pytest.fixture
def small_run(finished_run, tmp_path):
    """A copy of the finished run for one test to damage, modification times and Snakemake's records kept."""
    return Path(shutil.copytree(finished_run, tmp_path / "run", symlinks=True))


def _points(workdir):
    return sorted((workdir / "results/points").rglob("T*.nc"))


def _python_m_stickslip(workdir, *args):
    return subprocess.run([sys.executable, "-m", "stickslip", *args], cwd=workdir, capture_output=True, text=True)


def test_a_config_change_reruns_its_products_without_snakemakes_metadata(small_run):
    run = small_run
    subprocess.run(["rm", "-rf", str(run / ".snakemake")], check=True)
    assert jobs_planned(run, CONFIG, DATASET, FITS) == {}

    config = _config()
    config["fit"]["T_max"] = 0.7  # the fit's settings only: the dataset stays
    (run / "config/small.yaml").write_text(yaml.safe_dump(config))
    # A dry run changes nothing, and says what a real run will rerun.
    stamps = {path: path.stat().st_mtime_ns for path in (run / "results/test/stamps").rglob("*.json")}
    dry = snakemake(run, "-n", CONFIG, DATASET, FITS)
    assert "results/test/stamps/fit.json would change" in dry.stderr
    assert {path: path.stat().st_mtime_ns for path in stamps} == stamps
    assert jobs_run(run, CONFIG, DATASET, FITS) == {"fit": 1}
    subprocess.run(["rm", "-rf", str(run / ".snakemake")], check=True)

    config["description"] = "another description"  # part of the dataset's configuration
    (run / "config/small.yaml").write_text(yaml.safe_dump(config))
    assert jobs_run(run, CONFIG, DATASET, FITS) == {"aggregate": 1, "fit": 1}
    assert jobs_planned(run, CONFIG, DATASET, FITS) == {}


def test_returning_to_an_earlier_config_reruns_too(small_run):
    run = small_run
    original = (run / "config/small.yaml").read_text()
    config = _config()
    config["fit"]["T_max"] = 0.7
    (run / "config/small.yaml").write_text(yaml.safe_dump(config))
    snakemake(run, FITS, "--cores", "1", CONFIG)
    subprocess.run(["rm", "-rf", str(run / ".snakemake")], check=True)
    (run / "config/small.yaml").write_text(original)
    # fits.json now describes T_max = 0.7; the earlier config's stamp must not look up to date.
    assert jobs_run(run, CONFIG, FITS) == {"fit": 1}


def test_dry_run_detection():
    from stickslip.provenance import dry_run

    for argv in (["-n"], ["-np"], ["--dry-run"], ["--dryrun"], ["--cores", "2", "-qn"]):
        assert dry_run(argv), argv
    for argv in ([], ["--cores", "2"], ["-p"], ["--configfile", "config/n.yaml"], ["-c2"]):
        assert not dry_run(argv), argv


def test_a_truncated_point_is_named_before_any_job_and_verify_removes_it(small_run):
    run = small_run
    point = _points(run)[0]
    before = read_dataset(run / DATASET)
    stat = point.stat()
    with open(point, "r+b") as handle:
        handle.truncate(stat.st_size // 2)
    os.utime(point, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # so that only the size tells

    result = snakemake(run, "-n", DATASET, CONFIG, check=False)
    message = result.stdout + result.stderr
    assert result.returncode != 0
    assert str(point.relative_to(run)) in message and "stickslip verify --remove" in message
    assert (run / DATASET).exists()  # the good dataset is kept

    verify = _python_m_stickslip(run, "verify")
    assert verify.returncode == 1 and str(point.relative_to(run)) in verify.stdout
    removed = _python_m_stickslip(run, "verify", "--remove")
    assert removed.returncode == 0 and not point.exists() and not integrity.checksum_path(point).exists()
    assert _python_m_stickslip(run, "verify").returncode == 0

    # The next run that needs the point re-simulates exactly it, to the same numbers.
    assert jobs_planned(run, CONFIG, DATASET, "--forcerun", "aggregate") == {
        "aggregate": 1,
        "simulate": 1,
    }
    snakemake(run, DATASET, "--cores", "2", CONFIG, "--forcerun", "aggregate")
    after = read_dataset(run / DATASET)
    for name in before.data_vars:
        assert np.array_equal(before[name].values, after[name].values, equal_nan=True), name


def test_damage_of_the_same_size_is_found_where_points_are_read(small_run):
    run = small_run
    point = _points(run)[1]
    stat = point.stat()
    data = bytearray(point.read_bytes())
    data[len(data) // 2] ^= 0xFF
    point.write_bytes(bytes(data))
    os.utime(point, ns=(stat.st_atime_ns, stat.st_mtime_ns))

    assert jobs_planned(run, CONFIG, DATASET) == {}  # the size check passes
    verify = _python_m_stickslip(run, "verify")
    assert verify.returncode == 1 and "sha256 mismatch" in verify.stdout
    result = snakemake(run, DATASET, "--cores", "1", CONFIG, "--forcerun", "aggregate", check=False)
    assert result.returncode != 0
    message = result.stdout + result.stderr
    assert (
        "CorruptPoint" in message and str(point.relative_to(run)) in message and "stickslip verify --remove" in message
    )


def test_impossible_work_is_refused_before_any_job_and_can_be_confirmed(tmp_path):
    workdir = _workdir(tmp_path, _config(intervals=[10**13]))
    result = snakemake(workdir, "-n", CONFIG, check=False)
    message = result.stdout + result.stderr
    assert result.returncode != 0
    assert "max_cpu_hours = 48" in message and "--config max_cpu_hours=" in message and "days" in message
    assert not (workdir / "results").exists()

    confirmed = snakemake(workdir, "-n", CONFIG, "--config", "max_cpu_hours=1e9")
    assert "4 points, 4 to simulate" in confirmed.stderr


def test_the_plan_is_printed_at_the_start_of_every_call(small_run):
    out = snakemake(small_run, "-n", DATASET, CONFIG)
    assert "stickslip: 4 points, all simulated already" in out.stderr


# -- in-process ------------------------------------------------------------------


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
