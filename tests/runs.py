"""Running the workflow from the tests: copies of it, Snakemake in them, and runs built once per session.

A run that several tests read is built once per test session, whatever the
number of pytest-xdist workers (:func:`built_once`): the first worker to ask
builds it under a file lock, the others wait and reuse it. Such a run is read
only; a test that changes a run works on its own copy (:func:`copy_run`).
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import kernels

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
        copy_sources(destination)
    return destination


def snakemake_config(*patches) -> dict:
    """config/config.yaml with ``patches`` merged by Snakemake's own rule (its ``configfile:`` and ``--configfile``)."""
    import copy

    import yaml
    from snakemake.utils import update_config

    config = yaml.safe_load((REPO / "config/config.yaml").read_text())
    for patch in patches:
        update_config(config, copy.deepcopy(patch))
    return config


def copy_sources(workdir: Path) -> None:
    """The package's sources into ``workdir/src``: the same bytes, so code digests (and plans) do not change."""
    shutil.copytree(REPO / "src", workdir / "src", ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))


def copy_run(run: Path, destination: Path) -> Path:
    """A copy of a finished run, modification times and Snakemake's records kept, for one test to change."""
    return Path(shutil.copytree(run, destination, symlinks=True))


def built_once(tmp_path_factory, name: str, build: Callable[[Path], None]) -> Path:
    """The folder ``name``, filled by ``build(folder)`` once per test session, shared by every xdist worker.

    A build that failed is not marked done, so the next worker to ask tries
    again (and fails the same way, with its own message).
    """
    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent  # the session's folder, above each worker's own
    folder, done = root / name, root / f"{name}.done"
    kernels.wait_for_kernels()  # so that the build's jobs load the kernels instead of compiling them
    with open(root / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not done.exists():
            if folder.exists():
                shutil.rmtree(folder)  # what a failed build left
            build(folder)
            done.touch()
    return folder


#: The Snakemake report of the tiny run, and what each of its two calls printed (stdout, then stderr), beside
#: its results: the call that simulates, then the one that makes the rest.
TINY_REPORT = "report.html"
TINY_SIMULATION_CONSOLE = "console-simulation.txt"
TINY_CONSOLE = "console.txt"

#: The simulation's products of the tiny run: its points (in batches), the force table and the trace, and the
#: run dataset they make. The SLURM test compares its cluster run with these.
TINY_SIMULATION = ("results/test/dataset.nc", "results/test/trace.nc", "results/test/forces/mueth.nc")


def build_tiny_simulation(workdir: Path) -> None:
    """The workflow run on config/test.yaml in ``workdir`` up to :data:`TINY_SIMULATION`, and what it printed."""
    copy_workflow(workdir)
    ran = snakemake(workdir, "--cores", "2", "--configfile=config/test.yaml", *TINY_SIMULATION)
    (workdir / TINY_SIMULATION_CONSOLE).write_text(ran.stdout + ran.stderr)


def build_tiny_run(tiny_simulation: Path, workdir: Path) -> None:
    """A copy of :func:`build_tiny_simulation`'s run in ``workdir`` run to its end, what it printed, and its report.

    Two calls, as a user who first simulates and then asks for the rest
    makes them (each a test's setup of its own: no test past the suite's
    time limit); the second finds the points, the tables and the dataset
    done, as any call after the first does.
    """
    copy_run(tiny_simulation, workdir)
    # Every product, and the scan summary (not a product of a one-curve run) that the CF test checks.
    ran = snakemake(workdir, "--cores", "2", "--configfile=config/test.yaml", "all", "results/test/summary.nc")
    (workdir / TINY_CONSOLE).write_text(ran.stdout + ran.stderr)
    snakemake(workdir, "--configfile=config/test.yaml", "--report", TINY_REPORT)


#: A description that would be markup in the report if it reached it as text: a script block closed, an image
#: that runs code.
ATTACK = "</script><img src=x onerror=alert(2)>"


def with_description(run: Path, description: str) -> None:
    """Set the description of config/test.yaml in the copy ``run`` (the line as YAML, quoted)."""
    path = run / "config/test.yaml"
    lines = path.read_text().splitlines()
    (index,) = [i for i, line in enumerate(lines) if line.startswith("description:")]
    lines[index] = f"description: {json.dumps(description)}"
    path.write_text("\n".join(lines) + "\n")


def build_hostile_report(tiny_run: Path, workdir: Path) -> None:
    """A copy of the tiny run in ``workdir`` with :data:`ATTACK` as its description, config.yaml rebuilt, its report.

    Changing the description reruns aggregate and all that reads the run
    dataset (it records the description), but Snakemake's report needs none
    of it: it takes the parameters of each item's job from the workflow as it
    now is. So only resolved_config reruns (its config.yaml then holds the
    text too).
    """
    copy_run(tiny_run, workdir)
    with_description(workdir, ATTACK)
    ran = snakemake(
        workdir, "results/test/config.yaml", "--quiet", "rules", "--cores", "1", "--configfile", "config/test.yaml"
    )
    assert "resolved_config" in ran.stdout + ran.stderr
    snakemake(workdir, "--configfile", "config/test.yaml", "--report", TINY_REPORT)


def snakemake(workdir: Path, *args: str, timeout: float = 600, check: bool = True) -> subprocess.CompletedProcess:
    """Run ``python -m snakemake ARGS`` in ``workdir``, as a user runs it, and return the finished process.

    A new interpreter, whose script jobs are new interpreters too (Snakemake
    starts them): what a test sees is what a user's call does. A workflow
    copy with its own ``src`` (:func:`copy_workflow`) has it first on
    PYTHONPATH, for the call and its jobs.
    """
    env = dict(os.environ)
    if (workdir / "src").is_dir():
        env["PYTHONPATH"] = os.pathsep.join([str(workdir / "src"), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    command = [sys.executable, "-m", "snakemake", *args]
    result = subprocess.run(command, cwd=workdir, env=env, capture_output=True, text=True, timeout=timeout)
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
    """The job table Snakemake prints with ``--quiet rules``: rule name -> number of jobs (no total).

    ``simulate`` counts batches; the points they simulate are under
    ``"points"``, as the plan line says them (absent when there are none).
    """
    from stickslip.benchmarks.pipeline import job_table

    counts = {rule: n for rule, n in job_table(out.stdout + out.stderr).items() if rule != "total"}
    from stickslip.benchmarks.pipeline import planned_points

    points = planned_points(out.stdout + out.stderr)
    return counts | ({"points": points} if points else {})
