"""Shared helpers: a copy of the workflow in a temporary folder, and running Snakemake in it."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

# Property tests explore new examples on every local run, but CI must not fail
# at random: there they draw the same examples every time (derandomize) and
# keep no example database between runs. Seeded numpy tests are deterministic
# everywhere. Select a profile by hand with --hypothesis-profile=NAME.
settings.register_profile(
    "ci", derandomize=True, database=None, print_blob=True, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", print_blob=True)
settings.load_profile("ci" if os.environ.get("CI", "").lower() in ("1", "true", "yes") else "dev")

REPO = Path(__file__).resolve().parents[1]
WORKFLOW_PARTS = ("Snakefile", "rules", "scripts", "report", "config", "profiles")


def copy_workflow(destination: Path, with_sources: bool = False) -> Path:
    """Copy the workflow (and optionally the package sources) into ``destination``.

    With ``with_sources`` the copy's ``src`` goes first on PYTHONPATH (see
    :func:`snakemake`), so a test can edit the package without touching the repo.
    """
    destination.mkdir(parents=True, exist_ok=True)
    for part in WORKFLOW_PARTS:
        source = REPO / part
        if source.is_dir():
            shutil.copytree(source, destination / part, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(source, destination / part)
    if with_sources:
        shutil.copytree(REPO / "src", destination / "src", ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    return destination


def snakemake(workdir: Path, *args: str, timeout: float = 600, check: bool = True) -> subprocess.CompletedProcess:
    """Run ``python -m snakemake ARGS`` in ``workdir`` and return the finished process."""
    env = dict(os.environ)
    if (workdir / "src").is_dir():
        env["PYTHONPATH"] = os.pathsep.join([str(workdir / "src"), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", *args],
        cwd=workdir,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{result.stdout[-5000:]}\n{result.stderr[-5000:]}")
    return result


def jobs_planned(workdir: Path, *args: str) -> dict[str, int]:
    """What a dry run would execute: rule name -> number of jobs (empty when nothing to do)."""
    return job_counts(snakemake(workdir, "-n", "--quiet", "rules", *args))


def jobs_run(workdir: Path, *args: str) -> dict[str, int]:
    """Run Snakemake (one core) and return what it executed: rule name -> number of jobs."""
    return job_counts(snakemake(workdir, "--quiet", "rules", "--cores", "1", *args))


def job_counts(out: subprocess.CompletedProcess) -> dict[str, int]:
    """The job table Snakemake prints with ``--quiet rules``: rule name -> number of jobs (no total)."""
    from stickslip.workflow_benchmark import job_table

    return {rule: n for rule, n in job_table(out.stdout + out.stderr).items() if rule != "total"}


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    """The workflow run once on config/test.yaml in a temporary folder."""
    workdir = copy_workflow(tmp_path_factory.mktemp("tiny"))
    snakemake(workdir, "--cores", "2", "--configfile", "config/test.yaml")
    return workdir
