"""The tiny pipeline through a real SLURM (the one .ci/slurm/setup.sh starts) matches a local run."""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess

import numpy as np
import pytest
import xarray as xr

from conftest import copy_workflow, snakemake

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
