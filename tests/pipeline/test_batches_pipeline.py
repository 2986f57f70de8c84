"""Batches through Snakemake: any cut of the points, on any number of cores, gives the tiny run's numbers."""

from __future__ import annotations

import numpy as np
import pytest
from runs import copy_workflow, job_counts, snakemake

from stickslip.netcdf import read_dataset

CONFIG = "--configfile=config/test.yaml"
DATASET = "results/test/dataset.nc"
N_POINTS = 4


@pytest.mark.parametrize(
    ("cores", "batch_seconds", "batches"),
    [("1", "20", 1), ("2", "1e-9", N_POINTS)],
    ids=["one-batch", "one-point-per-batch"],
)
def test_the_dataset_is_the_same_however_the_points_are_batched(
    tiny_simulation, tmp_path, cores, batch_seconds, batches
):
    # The tiny run itself was simulated in 2 batches of 2 points, on 2 cores.
    workdir = copy_workflow(tmp_path)
    # One value each for --config and --configfile, which take several and would swallow the target.
    args = ("--cores", cores, f"--config=batch_seconds={batch_seconds}", CONFIG, DATASET)
    # What the run executes is what it planned: the job table it prints before its first job.
    ran = job_counts(snakemake(workdir, "--quiet", "rules", *args))
    assert (ran["simulate"], ran["points"]) == (batches, N_POINTS)
    assert len(list((workdir / "results/logs/batches").glob("*.log"))) == batches
    expected, found = read_dataset(tiny_simulation / DATASET), read_dataset(workdir / DATASET)
    assert set(expected.data_vars) == set(found.data_vars)
    for name in expected.data_vars:
        assert np.array_equal(expected[name].values, found[name].values, equal_nan=True), name
