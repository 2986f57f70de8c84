"""Stale products without Snakemake's metadata, damaged points, impossible work: what the pipeline finds."""

import json
import os
import subprocess

import numpy as np
import pytest
import yaml
from runs import REPO, copy_workflow, job_counts, jobs_planned, jobs_run, snakemake

from stickslip import cli
from stickslip.netcdf import read_dataset
from stickslip.products import integrity

DATASET = "results/test/dataset.nc"
FITS = "results/test/fits.json"
# One value: --configfile takes several, and would swallow the targets after it.
CONFIG = "--configfile=config/test.yaml"


def _config(**grid):
    config = yaml.safe_load((REPO / "config/test.yaml").read_text())
    config["grid"].update(grid)
    return config


def _workdir(tmp_path, config):
    workdir = copy_workflow(tmp_path)
    (workdir / "config/test.yaml").write_text(yaml.safe_dump(config))
    return workdir


def _points(workdir):
    return sorted((workdir / "results/points").rglob("T*.nc"))


@pytest.fixture
def verify(monkeypatch, capsys):
    """``stickslip verify OPTIONS`` in a folder, in this process: its exit status and what it printed."""

    def run(workdir, *options):
        monkeypatch.chdir(workdir)
        capsys.readouterr()
        status = cli.main(["verify", *options])
        return status, capsys.readouterr().out

    return run


def test_a_config_change_reruns_its_products_without_snakemakes_metadata_and_files_dated_ahead_break_nothing(
    tiny_run_copy,
):
    """Exactly the products of a changed part of the config rerun, with .snakemake/ gone; nothing else does.

    Neither damaged records every call sets (rewritten) nor files dated in
    2030 (a copy that kept times, a clock ahead) are a reason to rerun or
    fail. (What a dry run says of a changed stamp, writing nothing:
    test_robust_config_pipeline.py; going back to the earlier config rewrites
    the same stamps again: tests/unit/test_call_plan.py.)
    """
    run = tiny_run_copy
    future = 1_893_456_000  # 2030-01-01
    points = _points(run)
    config = _config()
    config["fit"]["T_max"] = 0.7  # the fit's settings only: the dataset stays
    (run / "config/test.yaml").write_text(yaml.safe_dump(config))
    subprocess.run(["rm", "-rf", str(run / ".snakemake")], check=True)
    # Damaged, the list of the points and a stamp of a rule not asked for: rewritten. The dataset was made of
    # the points the rewritten list holds, one of them dated ahead: no aggregate.
    (run / "results/test/points.txt").write_bytes(b"\xff\xfe not UTF-8\n")
    (run / "results/test/stamps/limits.json").write_bytes(b"\xff\xfe not UTF-8\n")
    os.utime(points[0], (future, future))
    ran = snakemake(run, "--quiet", "rules", CONFIG, DATASET, FITS, "--cores", "1")
    assert job_counts(ran) == {"fit": 1} and "stickslip: 4 points, all simulated already" in ran.stderr
    assert "not UTF-8" not in (run / "results/test/points.txt").read_text()
    assert "not UTF-8" not in (run / "results/test/stamps/limits.json").read_text()

    subprocess.run(["rm", "-rf", str(run / ".snakemake")], check=True)
    config = _config()
    config["description"] = "another description"  # part of the dataset's configuration
    (run / "config/test.yaml").write_text(yaml.safe_dump(config))
    assert jobs_run(run, CONFIG, DATASET, FITS) == {"aggregate": 1, "fit": 1}

    # Another point removed, the dataset and a stamp dated ahead: that point simulated, the dataset made
    # again, and the fit, which the stamp feeds, run after it, not refused as a clock skew.
    os.utime(run / DATASET, (future, future))
    os.utime(run / "results/test/stamps/fit.json", (future, future))
    points[1].unlink()
    ran = snakemake(run, "--quiet", "rules", CONFIG, DATASET, FITS, "--cores", "2")
    assert job_counts(ran) == {"simulate": 1, "points": 1, "aggregate": 1, "fit": 1}
    assert (run / DATASET).stat().st_mtime < future and points[1].exists()
    # Made again, nothing is planned again: neither the dataset dated ahead nor what the stamp dated ahead feeds.
    assert jobs_planned(run, CONFIG, DATASET, FITS) == {}


def test_a_truncated_point_is_named_before_any_job_verify_removes_it_and_it_is_simulated_again_each_time(
    tiny_run_copy, verify
):
    """A damaged point is named before any job; removed, whether once or again, it is simulated, every time.

    The batch that simulates it has the same points each time; Snakemake must
    not take its request for one it has already seen. Truncated and removed
    by ``stickslip verify --remove`` the first time, the second time it is
    deleted.
    """
    run = tiny_run_copy
    point = _points(run)[0]
    before, original = read_dataset(run / DATASET), read_dataset(point)
    stat = point.stat()
    with open(point, "r+b") as handle:
        handle.truncate(stat.st_size // 2)
    os.utime(point, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # so that only the size tells

    result = snakemake(run, "-n", DATASET, CONFIG, check=False)
    message = result.stdout + result.stderr
    assert result.returncode != 0
    assert str(point.relative_to(run)) in message and "stickslip verify --remove" in message
    assert (run / DATASET).exists()  # the good dataset is kept

    status, printed = verify(run)
    assert status == 1 and str(point.relative_to(run)) in printed
    status, _ = verify(run, "--remove")
    assert status == 0 and not point.exists() and not integrity.checksum_path(point).exists()
    for removal in ("verify --remove", "delete"):
        if removal == "delete":
            point.unlink()
            integrity.checksum_path(point).unlink()
        status, printed = verify(run)
        assert status == 1 and f"{point.relative_to(run)}: missing (a point of run test)" in printed, removal

        # The next run that needs the point re-simulates exactly it, to the same numbers (what the run
        # executes is what it planned: the job table it prints before its first job).
        ran = snakemake(run, "--quiet", "rules", CONFIG, DATASET, "--cores", "2")
        assert job_counts(ran) == {"simulate": 1, "points": 1, "aggregate": 1}, (removal, ran.stderr[-3000:])
        again, after = read_dataset(point), read_dataset(run / DATASET)
        for name in original.data_vars:
            assert np.array_equal(original[name].values, again[name].values, equal_nan=True), (removal, name)
        for name in before.data_vars:
            assert np.array_equal(before[name].values, after[name].values, equal_nan=True), (removal, name)
        assert verify(run)[0] == 0


def test_damage_of_the_same_size_is_found_where_points_are_read(tiny_run_copy, verify):
    run = tiny_run_copy
    point = _points(run)[1]
    stat = point.stat()
    data = bytearray(point.read_bytes())
    data[len(data) // 2] ^= 0xFF
    point.write_bytes(bytes(data))
    os.utime(point, ns=(stat.st_atime_ns, stat.st_mtime_ns))

    status, printed = verify(run)
    assert status == 1 and "sha256 mismatch" in printed
    result = snakemake(run, DATASET, "--cores", "1", CONFIG, "--forcerun", "aggregate", check=False)
    assert result.returncode != 0
    # The size check passes: the job table printed before the first job simulates nothing, aggregate alone runs.
    assert job_counts(result) == {"aggregate": 1}
    message = result.stdout + result.stderr
    assert (
        "CorruptPoint" in message and str(point.relative_to(run)) in message and "stickslip verify --remove" in message
    )
    # What the user sees of the failed job: its rule, its log, and the log's error (show-failed-logs).
    assert "Error in rule aggregate:" in message and "log: results/logs/test/aggregate.log" in message
    assert "CRITICAL CorruptPoint" in message
    # Removed by verify as a truncated point is (which is then simulated again: the test above).
    status, printed = verify(run, "--remove")
    assert status == 0 and not point.exists() and not integrity.checksum_path(point).exists(), printed


def test_impossible_work_is_refused_before_any_job_and_can_be_confirmed(tmp_path):
    workdir = _workdir(tmp_path, _config(intervals=[10**13]))
    result = snakemake(workdir, "-n", CONFIG, check=False)
    message = result.stdout + result.stderr
    assert result.returncode != 0
    assert "max_cpu_hours = 48" in message and "--config max_cpu_hours=" in message and "days" in message
    assert not (workdir / "results").exists()

    confirmed = snakemake(workdir, "-n", "--quiet", "rules", CONFIG, "--config", "max_cpu_hours=1e9")
    assert "4 points, 4 to simulate" in confirmed.stderr
    # The plan line counts the jobs Snakemake's table lists (with --until: the next test), and a dry run on a
    # fresh checkout writes nothing (no stamp, no table, no batch request).
    _assert_plan_line_counts_the_table(confirmed)
    assert not (workdir / "results").exists()


def _assert_plan_line_counts_the_table(out):
    import re

    from stickslip.benchmarks.pipeline import job_table

    console = out.stdout + out.stderr
    (jobs,) = re.findall(r"^stickslip: .* for (\d+) jobs", console, re.MULTILINE)
    assert int(jobs) == job_table(console)["total"], console[-3000:]


def test_grids_too_large_to_plan_are_refused(tmp_path):
    # (Damaged files every call sets are rewritten: test_a_config_change_reruns_its_products_....)
    run = copy_workflow(tmp_path)
    # A YAML alias bomb (10^9 T'), and a grid of 10^6 points: refused, naming them, before any point is listed.
    lines = ["name: bomb", "x0: &a0 [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]"]
    lines += [f"x{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 9)]
    (run / "bomb.yaml").write_text("\n".join([*lines, "grid:", "  T: *a8"]) + "\n")
    refused = snakemake(run, "-n", "--configfile=bomb.yaml", check=False, timeout=120)
    # (x6, the first key of the file beyond the limit, is named: a bomb itself.)
    assert refused.returncode != 0 and "x6 holds 10000000 values, more than the" in refused.stdout + refused.stderr
    big = _config(mu=[round(0.1 + 1e-5 * k, 6) for k in range(10_000)], T=[round(0.005 * k, 3) for k in range(1, 101)])
    (run / "big.yaml").write_text(yaml.safe_dump(big | {"name": "big"}))
    refused = snakemake(run, "-n", "--configfile=big.yaml", check=False, timeout=120)
    message = refused.stdout + refused.stderr
    assert refused.returncode != 0 and "1000000 points (run big: 1000000 points), more than the 100000" in message
    assert "CPU-hours" in message and not (run / "results/big").exists()


def test_every_product_knows_the_code_that_made_it_without_snakemakes_metadata(tiny_run_copy):
    """A code change reruns what depends on it with .snakemake/ gone (or results/ copied to a fresh checkout).

    A point records its simulation code: an edit of the kernels' module plans
    every point again; an edit of the comparison's report and of the
    summary's checks reruns exactly the rules whose scripts read them, among
    the run's products, and simulates nothing. (Which scripts read which
    module: tests/unit/test_code_digest.py; an edit of the figures' module,
    through Snakemake: test_scans.py.)
    """
    import shutil

    from runs import copy_sources

    from stickslip.code_digests import code_digest

    run = tiny_run_copy
    copy_sources(run)
    shutil.rmtree(run / ".snakemake")
    kernel = run / "src/stickslip/model/dynamics.py"
    original = kernel.read_text()
    kernel.write_text(original + "\n# an edit of the kernel's module\n")
    planned = jobs_planned(run, CONFIG, DATASET)
    assert planned["points"] == 4 and planned["aggregate"] == 1, planned
    kernel.write_text(original)

    scripts = sorted((run / "scripts").glob("*.py"))
    before = {script.stem: code_digest(script, run / "src/stickslip") for script in scripts}
    # The comparison's report, read by a cheap job whose products no other job reads (no figure drawn again
    # for nothing), and the summary's checks, read by a job that is not among this run's products.
    for module in ("reports/comparison", "analysis/checks/summary"):
        edited = run / f"src/stickslip/{module}.py"
        edited.write_text(edited.read_text() + "\n# an edit\n")
    changed = {script.stem for script in scripts if code_digest(script, run / "src/stickslip") != before[script.stem]}
    assert {"compare", "summary"} <= changed and "fit" not in changed and "simulate" not in changed

    ran = job_counts(snakemake(run, "--quiet", "rules", CONFIG, "--cores", "2"))
    # Exactly the rules whose code changed (rule and script share their names), among the run's products:
    # no point ("points" absent), the kernel's module being back as it was.
    assert set(ran) - {"all"} == changed & {
        "figures",
        "limits",
        "wall_law",
        "compare",
        "fit",
        "aggregate",
        "flows",
        "flows_figures",
        "phases",
    }
    stamp = json.loads((run / "results/test/stamps/code/compare.json").read_text())
    assert stamp == {
        "script": "scripts/compare.py",
        "code": code_digest(run / "scripts/compare.py", run / "src/stickslip"),
    }
    assert jobs_planned(run, CONFIG) == {}


def test_the_plan_line_counts_the_jobs_snakemakes_table_lists_until_a_rule(tmp_path):
    # (Without --until: test_impossible_work_is_refused_before_any_job_and_can_be_confirmed.)
    workdir = copy_workflow(tmp_path)
    _assert_plan_line_counts_the_table(snakemake(workdir, "-n", "--quiet", "rules", CONFIG, "--until", "aggregate"))
    # A dry run on a fresh checkout writes nothing (no stamp, no table, no batch request).
    assert not (workdir / "results").exists()
