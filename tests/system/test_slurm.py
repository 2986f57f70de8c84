"""The tiny pipeline through a real SLURM (the one .ci/slurm/setup.sh starts) matches a local run."""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess

import numpy as np
import pytest
import xarray as xr
from runs import TINY_SIMULATION, copy_workflow, snakemake

from stickslip.simulation.grid import Point
from stickslip.workflow.planning import curve_cpu_seconds

pytestmark = pytest.mark.slurm


def slurm_is_up() -> bool:
    if shutil.which("sinfo") is None or shutil.which("sbatch") is None:
        return False
    try:
        out = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return out.returncode == 0 and any(state.startswith(("idle", "mix", "alloc")) for state in out.stdout.split())


PLUGIN = "snakemake_executor_plugin_slurm"


def plugin_is_installed() -> bool:
    # The snakemake this test runs is sys.executable's, so is its plugin.
    return importlib.util.find_spec(PLUGIN) is not None


def _required() -> bool:
    # CI installs the plugin and starts SLURM before the tests: there either
    # missing is a failure; elsewhere the test is skipped, saying why.
    return bool(os.environ.get("STICKSLIP_REQUIRE_SLURM"))


@pytest.fixture(scope="module")
def slurm_plugin():
    if not plugin_is_installed():
        reason = (
            "snakemake-executor-plugin-slurm is not installed (the `cluster` extra: "
            "pip install -e '.[cluster]', or STICKSLIP_EXTRAS=cluster python3 scripts/in_venv.py pytest)"
        )
        if _required():
            pytest.fail(reason)
        pytest.skip(reason)


@pytest.fixture(scope="module")
def slurm(slurm_plugin):
    required = _required()
    if not slurm_is_up():
        if required:
            pytest.fail("SLURM is not up; .ci/slurm/setup.sh should have started it")
        pytest.skip("no local SLURM (start it with: bash .ci/slurm/setup.sh)")


def submitted_jobs(log: str) -> dict[str, str]:
    """SLURM job id -> the rule or group folder of its log, for every job the plugin submitted."""
    return dict(re.findall(r"submitted with SLURM jobid (\d+) \(log: .*?/slurm_logs/([^/]+)/", log))


#: Polling for the test: the profile's 10 s suit a real cluster, where jobs run
#: for minutes; here each job takes seconds, and every poll missed is a wait.
#: After a check that finds no job ended the plugin waits 10 s longer than
#: before (up to its cap), so checks come at t, 2t + 10, 3t + 30, ... after
#: the submission: t = 6 puts the second check after this test's jobs, whose
#: two Snakemake start-ups each (the batch script's and its job step's) are
#: most of their time, where t = 1 put it just before them.
FAST_POLLING = ("--slurm-init-seconds-before-status-checks", "6", "--seconds-between-status-checks", "1")


#: What the cluster run makes and the test compares with the local run: the
#: simulation's products (its points in SLURM jobs; the force tables and the
#: trace where Snakemake runs, localrules), as the local tiny run's first call made them.
COMPARED = TINY_SIMULATION


def test_pipeline_through_slurm_batches_the_points_and_matches_local_run(slurm, tiny_simulation, tmp_path):
    # The tiny run's 4 points, with 2 cluster jobs at once and batch_seconds
    # a little below half their estimated work: 2 batches
    # (stickslip.workflow.planning.batches), so 2 SLURM jobs of 2 points each, whose
    # cluster-side Snakemake reads its batch from the request the planning
    # call wrote; the products bit-identical to the local run's.
    n_points, slots = 4, 2
    points = [Point.from_path(path) for path in (tiny_simulation / "results/points").rglob("T*.nc")]
    assert len(points) == n_points
    batch_seconds = 0.9 * curve_cpu_seconds(points) / slots  # one curve
    workdir = copy_workflow(tmp_path)
    # The hard timeout turns a status poll that never ends into a failure.
    result = snakemake(
        workdir,
        "--profile",
        "profiles/slurm",
        "--jobs",
        str(slots),
        f"--config=batch_seconds={batch_seconds!r}",
        *FAST_POLLING,
        "--configfile=config/test.yaml",
        *COMPARED,
        timeout=900,
    )
    log = result.stdout + result.stderr
    assert f"{n_points} points, {n_points} to simulate in {slots} batches" in log
    jobs = submitted_jobs(log)
    assert jobs, log[-3000:]
    assert list(jobs.values()) == ["rule_simulate"] * slots, jobs
    logs = sorted((workdir / "results/logs/batches").glob("*.log"))
    assert len(logs) == slots and all(log.read_text().count(" INFO point ") == 2 for log in logs)
    with xr.open_dataset(workdir / "results/test/dataset.nc") as ds:
        assert ds.sizes["T"] == n_points  # one curve
    for name in COMPARED:
        with xr.open_dataset(tiny_simulation / name) as local, xr.open_dataset(workdir / name) as cluster:
            assert set(local.data_vars) == set(cluster.data_vars)
            for var in local.data_vars:
                np.testing.assert_array_equal(local[var].values, cluster[var].values, err_msg=f"{name}:{var}")


def test_a_cluster_call_plans_its_batches_for_the_cluster(slurm_plugin, tmp_path):
    # Snakemake parses the Snakefile before it sets up its executor; the plan
    # must still be the cluster's (the batch_seconds floor of 600 s, strict:
    # the tiny run's 4 points in one batch), in a dry run as in a run, and
    # the local one (a batch per core) without the profile.
    workdir = copy_workflow(tmp_path)
    for args, batches in (
        (("--profile", "profiles/slurm", "--jobs", "2"), "4 to simulate in 1 batch:"),
        (("--executor", "slurm", "--jobs", "2"), "4 to simulate in 1 batch:"),
        (("--cores", "2"), "4 to simulate in 2 batches:"),
    ):
        out = snakemake(workdir, "-n", *args, "--configfile=config/test.yaml")
        assert batches in out.stdout + out.stderr, args
