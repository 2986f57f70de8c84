"""Batches through Snakemake: any cut of the points gives the tiny run's numbers; a stale point is found from its own files."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from runs import copy_sources, copy_workflow, job_counts, jobs_planned, snakemake

from stickslip.netcdf import read_dataset

CONFIG = "--configfile=config/test.yaml"
DATASET = "results/test/dataset.nc"
N_POINTS = 4


@pytest.mark.parametrize(
    ("cores", "batch_seconds", "batches"),
    [("1", "20", 1), ("2", "1e-9", N_POINTS)],
    ids=["one-batch", "one-point-per-batch"],
)
def test_the_dataset_is_the_same_however_the_points_are_batched(tiny_run, tmp_path, cores, batch_seconds, batches):
    # The tiny run itself was simulated in 2 batches of 2 points, on 2 cores.
    workdir = copy_workflow(tmp_path)
    # One value each for --config and --configfile, which take several and would swallow the target.
    args = ("--cores", cores, f"--config=batch_seconds={batch_seconds}", CONFIG, DATASET)
    # What the run executes is what it planned: the job table it prints before its first job.
    ran = job_counts(snakemake(workdir, "--quiet", "rules", *args))
    assert (ran["simulate"], ran["points"]) == (batches, N_POINTS)
    assert len(list((workdir / "results/logs/batches").glob("*.log"))) == batches
    expected, found = read_dataset(tiny_run / DATASET), read_dataset(workdir / DATASET)
    assert set(expected.data_vars) == set(found.data_vars)
    for name in expected.data_vars:
        assert np.array_equal(expected[name].values, found[name].values, equal_nan=True), name


def test_a_point_of_older_simulation_code_is_found_without_snakemakes_metadata(tiny_run_copy):
    run = tiny_run_copy
    copy_sources(run)
    shutil.rmtree(run / ".snakemake")
    assert jobs_planned(run, CONFIG, DATASET) == {}
    kernel = run / "src/stickslip/model/dynamics.py"
    original = kernel.read_text()
    kernel.write_text(original + "\n# an edit of the kernel's module\n")
    planned = jobs_planned(run, CONFIG, DATASET)
    assert planned["points"] == N_POINTS and planned["aggregate"] == 1, planned
    # A figure's code is not the simulation's: its edit simulates nothing.
    kernel.write_text(original)
    figures = run / "src/stickslip/figures/style.py"
    figures.write_text(figures.read_text() + "\n# an edit of the figures' module\n")
    assert "points" not in jobs_planned(run, CONFIG, "all")
