"""The tiny pipeline through a real SLURM (the one .ci/slurm/setup.sh starts) matches a local run."""

from __future__ import annotations

import importlib.util
import math
import os
import re
import shutil
import subprocess

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import REPO, copy_workflow, snakemake

pytestmark = [pytest.mark.slow, pytest.mark.slurm]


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


@pytest.fixture(scope="module")
def slurm():
    # CI installs the plugin and starts SLURM before the tests: there either
    # missing is a failure; elsewhere the test is skipped, saying why.
    required = bool(os.environ.get("STICKSLIP_REQUIRE_SLURM"))
    if not plugin_is_installed():
        reason = (
            "snakemake-executor-plugin-slurm is not installed (the `cluster` extra: "
            "pip install -e '.[cluster]', or STICKSLIP_EXTRAS=cluster python3 scripts/in_venv.py pytest)"
        )
        if required:
            pytest.fail(reason)
        pytest.skip(reason)
    if not slurm_is_up():
        if required:
            pytest.fail("SLURM is not up; .ci/slurm/setup.sh should have started it")
        pytest.skip("no local SLURM (start it with: bash .ci/slurm/setup.sh)")


def submitted_jobs(log: str) -> dict[str, str]:
    """SLURM job id -> the rule or group folder of its log, for every job the plugin submitted."""
    return dict(re.findall(r"submitted with SLURM jobid (\d+) \(log: .*?/slurm_logs/([^/]+)/", log))


def points_per_group_job() -> int:
    """group-components of the group "points" in profiles/slurm (the profile's own figure, not a copy)."""
    profile = yaml.safe_load((REPO / "profiles/slurm/config.yaml").read_text())
    assert "simulate=points" in profile["groups"]
    (size,) = [int(entry.split("=")[1]) for entry in profile["group-components"] if entry.startswith("points=")]
    return size


def test_pipeline_through_slurm_matches_local_run(slurm, tiny_run, tmp_path):
    workdir = copy_workflow(tmp_path)
    # The hard timeout turns a status poll that never ends into a failure.
    result = snakemake(workdir, "--profile", "profiles/slurm", "--configfile", "config/test.yaml", timeout=900)
    log = result.stdout + result.stderr
    assert "SLURM jobid" in log or "slurm" in log.lower()
    submitted = [line for line in log.splitlines() if "SLURM jobid" in line or "SLURM run ID" in line]
    assert submitted, log[-3000:]
    for name in ("results/test/dataset.nc", "results/test/trace.nc", "results/test/forces/mueth.nc"):
        with xr.open_dataset(tiny_run / name) as local, xr.open_dataset(workdir / name) as cluster:
            assert set(local.data_vars) == set(cluster.data_vars)
            for var in local.data_vars:
                np.testing.assert_array_equal(local[var].values, cluster[var].values, err_msg=f"{name}:{var}")
    for figure in ("fig3_velocity_temperature", "fig4_boundary_conditions"):
        assert (workdir / f"results/test/figures/{figure}.png").stat().st_size > 0


def test_points_are_grouped_into_few_slurm_jobs(slurm, tmp_path):
    # 2 x 6 points: without groups 12 SLURM jobs, one per point; grouped,
    # ceil(12 / group-components), and bit-identical to a local run.
    size = points_per_group_job()
    grid = {
        "T": [0.1, 0.25, 0.4, 0.55, 0.7, 0.85],
        "mu": [0.3, 1.2],
        "intervals": [3000],
        "burn_in": [50],
        "replicas": [2],
        "seed": [5],
    }
    n_points = len(grid["T"]) * len(grid["mu"])
    local = copy_workflow(tmp_path / "local")
    cluster = copy_workflow(tmp_path / "cluster")
    for workdir in (local, cluster):
        (workdir / "config/grouped.yaml").write_text(yaml.safe_dump({"grid": grid}))
    target = "results/test/dataset.nc"
    configs = ("--configfile", "config/test.yaml", "config/grouped.yaml")
    snakemake(local, target, "--cores", "2", *configs)
    result = snakemake(cluster, target, "--profile", "profiles/slurm", *configs, timeout=900)
    jobs = submitted_jobs(result.stdout + result.stderr)
    assert len(jobs) == math.ceil(n_points / size), jobs
    assert len(jobs) < n_points
    assert set(jobs.values()) == {"group_points_simulate"}, jobs
    with xr.open_dataset(local / target) as a, xr.open_dataset(cluster / target) as b:
        assert a.sizes["T"] * a.sizes["mu"] == n_points
        assert set(a.data_vars) == set(b.data_vars)
        for var in a.data_vars:
            np.testing.assert_array_equal(a[var].values, b[var].values, err_msg=var)
