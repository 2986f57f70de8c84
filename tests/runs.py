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
import select
import shutil
import signal
import subprocess
import sys
import tempfile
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


#: The Snakemake report of the tiny run, and what its run printed (stdout, then stderr), beside its results.
TINY_REPORT = "report.html"
TINY_CONSOLE = "console.txt"


def build_tiny_run(workdir: Path) -> None:
    """The workflow run on config/test.yaml in ``workdir``, what it printed, and its report."""
    copy_workflow(workdir)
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
    """Run ``python -m snakemake ARGS`` in ``workdir`` and return the finished process.

    The call is forked from a process that has Snakemake and the Snakefile's
    third-party modules imported already (:class:`SnakemakeServer`), which
    saves most of what a call costs before its first job; it is otherwise
    the same process. Its script jobs are forked likewise, from a process
    that has what they import (:class:`JobServer`). ``STICKSLIP_TEST_FORK=0``,
    or coverage measuring this process, runs new interpreters instead.
    """
    env = dict(os.environ)
    if (workdir / "src").is_dir():
        env["PYTHONPATH"] = os.pathsep.join([str(workdir / "src"), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    command = [sys.executable, "-m", "snakemake", *args]
    if _forking():
        env["STICKSLIP_TEST_JOB_LAUNCHER"] = str(JobServer.shared().launcher)
        result = SnakemakeServer.shared().run(command, workdir, env, timeout)
    else:
        result = subprocess.run(command, cwd=workdir, env=env, capture_output=True, text=True, timeout=timeout)
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{result.stdout[-5000:]}\n{result.stderr[-5000:]}")
    return result


def _forking() -> bool:
    if os.environ.get("STICKSLIP_TEST_FORK", "1") == "0" or not hasattr(os, "fork"):
        return False
    # Coverage follows new interpreters (its subprocess patch), not forks of one started before it.
    coverage = sys.modules.get("coverage")
    return not (coverage is not None and coverage.Coverage.current() is not None)


class SnakemakeServer:
    """The process of tests/snakemake_server.py for this test process, and the calls forked from it."""

    _shared: SnakemakeServer | None = None
    #: CPU seconds of the calls forked so far (their own and their jobs'), which this process's rusage misses.
    cpu_seconds = 0.0

    def __init__(self) -> None:
        self.process = subprocess.Popen(
            [sys.executable, str(Path(__file__).with_name("snakemake_server.py"))],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            # Unbuffered: a line read is all that was taken from the pipe, so select() tells what is left.
            bufsize=0,
        )

    @classmethod
    def shared(cls) -> SnakemakeServer:
        if cls._shared is None or cls._shared.process.poll() is not None:
            cls._shared = cls()
        return cls._shared

    def _reply(self, timeout: float | None = None) -> dict:
        ready, _, _ = select.select([self.process.stdout], [], [], timeout)
        if not ready:
            raise TimeoutError
        line = self.process.stdout.readline()
        if not line:
            raise RuntimeError(f"the Snakemake server ended (exit code {self.process.wait()})")
        return json.loads(line)

    def run(self, command: list[str], workdir: Path, env: dict, timeout: float) -> subprocess.CompletedProcess:
        jobs_before = JobServer.shared().cpu_seconds()
        with tempfile.TemporaryDirectory(prefix="snakemake-call-") as folder:
            out, err = Path(folder) / "stdout", Path(folder) / "stderr"
            request = {"args": command[3:], "cwd": str(workdir), "env": env, "stdout": str(out), "stderr": str(err)}
            self.process.stdin.write(json.dumps(request).encode() + b"\n")
            pid = self._reply(timeout=timeout)["pid"]
            try:
                ended = self._reply(timeout=timeout)
            except TimeoutError:
                os.kill(pid, signal.SIGKILL)  # as subprocess.run does on a timeout
                self._reply()
                raise subprocess.TimeoutExpired(command, timeout, out.read_text(), err.read_text()) from None
            SnakemakeServer.cpu_seconds += ended["cpu_seconds"] + JobServer.shared().cpu_seconds() - jobs_before
            return subprocess.CompletedProcess(command, ended["returncode"], out.read_text(), err.read_text())


class JobServer:
    """The process of tests/job_server.py for this test process: the script jobs of the forked calls."""

    _shared: JobServer | None = None

    def __init__(self) -> None:
        # A short folder: a Unix socket's path has a limit of about a hundred bytes.
        self.folder = Path(tempfile.mkdtemp(prefix="sj-", dir="/tmp"))
        self.socket = self.folder / "jobs"
        self.launcher = self.folder / "jobs.launcher"
        self.process = subprocess.Popen(
            [sys.executable, str(Path(__file__).with_name("job_server.py")), str(self.socket)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
        )
        if self.process.stdout.readline() != b"ready\n":
            raise RuntimeError(f"the job server did not start (exit code {self.process.wait()})")

    @classmethod
    def shared(cls) -> JobServer:
        if cls._shared is None or cls._shared.process.poll() is not None:
            cls._shared = cls()
        return cls._shared

    def cpu_seconds(self) -> float:
        """CPU seconds of the jobs it has run so far."""
        try:
            return float((self.folder / "jobs.cpu").read_text())
        except FileNotFoundError:
            return 0.0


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
