"""An empirical distribution in the pipeline: named by its data's content, checked before any job.

Snakemake reruns a job when its parameters change (their repr), and a
distribution's spec is a parameter of every job that simulates it. The run
config holds a data-file spec as its content (sha256 and table, not the
file's name: stickslip.workflow.configuration), so a dry run after renaming the file
plans nothing, and after editing it plans exactly the points of that
distribution (and the run dataset that gathers them).
"""

from __future__ import annotations

import pytest
import yaml
from runs import built_once, copy_run, copy_workflow, jobs_planned, snakemake

from stickslip.forces.distributions import example_samples

T_VALUES = [0.2, 0.4, 0.6, 0.8]
TARGET = "results/tiny-e/dataset.nc"


def _scan(data_file: str) -> dict:
    return {
        "description": "Tiny scan for the tests: the Mueth density and an empirical one.",
        "grid": {
            "T": T_VALUES,
            "distribution": {"data": {"family": "empirical", "file": data_file}},
            "intervals": [20000],
            "burn_in": [100],
            "replicas": [3],
            "seed": [1],
        },
    }


def _write_scan(workdir, data_file):
    (workdir / "config/scans/tiny-e.yaml").write_text(yaml.safe_dump(_scan(data_file), sort_keys=False))


def _plan(workdir):
    return jobs_planned(workdir, "--config", "scan=tiny-e", "--cores", "1", TARGET)


def _build(workdir):
    copy_workflow(workdir)
    data = example_samples(2000, seed=5)
    (workdir / "config/data/forces.txt").write_text("".join(f"{float(v)!r}\n" for v in data))
    _write_scan(workdir, "config/data/forces.txt")
    snakemake(workdir, "--config", "scan=tiny-e", "--cores", "2", TARGET)


@pytest.fixture(scope="session")
def finished(tmp_path_factory):
    """The tiny-e scan run once: read only."""
    return built_once(tmp_path_factory, "empirical", _build)


@pytest.fixture
def workdir(finished, tmp_path):
    """A copy of the finished tiny-e scan for one test to change."""
    return copy_run(finished, tmp_path / "run")


def _points(workdir, family):
    root = workdir / "results/points"
    return {p: p.stat().st_mtime_ns for p in root.glob(f"{family}*/*/*.nc")}


def test_the_run_simulates_both_distributions(finished):
    assert len(_points(finished, "mueth")) == len(_points(finished, "empirical")) == len(T_VALUES)


def test_renaming_the_data_file_reruns_nothing_and_editing_it_reruns_exactly_its_points(workdir):
    (workdir / "config/data/forces.txt").rename(workdir / "config/data/renamed.txt")
    _write_scan(workdir, "config/data/renamed.txt")
    path = workdir / "config/data/renamed.txt"
    original = path.read_text()
    lines = original.splitlines()
    lines[0] = "0.5"
    path.write_text("\n".join(lines) + "\n")
    assert _plan(workdir) == {"simulate": 1, "points": len(T_VALUES), "aggregate": 1}
    # Renamed, and its samples back as they were (the file newer than every point): nothing to do, so the
    # finished run has nothing to do either.
    path.write_text(original)
    assert _plan(workdir) == {}


def test_bad_data_stops_the_run_before_any_job(workdir):
    (workdir / "config/data/forces.txt").write_text("1.0\n" * 50)
    result = snakemake(workdir, "-n", "--config", "scan=tiny-e", "--cores", "1", TARGET, check=False)
    assert result.returncode != 0
    output = result.stdout + result.stderr
    assert (
        "config/scans/tiny-e.yaml: grid.distribution.data.file = 'config/data/forces.txt': "
        "holds 50 samples; at least 100 are needed"
    ) in output, output[-3000:]
    assert "Job stats" not in output
