"""What running the pipeline costs besides the simulation: planning a scan, and starting a batch job.

``stickslip benchmark --plan`` times ``snakemake -n`` (the dry run that
builds the whole job graph) of synthetic scans of 10^3 and 10^4 points;
``stickslip benchmark --job`` times a batch job of scripts/simulate.py from
its process start to each of :data:`JOB_MARKS`: its imports, its first
integrated interval, and its exit. Both run the workflow of a checkout
(``--workflow``, by default the current directory) in a temporary copy, so
its ``results/`` are never touched, with this Python.

What it aims at: a dry run that stays short for a scan of 10^4 points, and a
batch job whose start, to its first interval, is small against the
simulation a local batch carries (:data:`stickslip.workflow.planning.LOCAL_BATCH_SECONDS`).
The measured figures are on the documentation's performance page.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ..workflow.planning import LOCAL_BATCH_SECONDS

#: What a copy of the workflow needs (as tests/conftest.py copies it).
WORKFLOW_PARTS = ("Snakefile", "rules", "scripts", "report", "config", "profiles")

#: T' values of every synthetic curve: 20 points per curve, the curves along mu.
PLAN_T = [round(0.05 * k, 2) for k in range(1, 20)] + [0.97]


def find_workflow(path) -> Path:
    """The workflow folder ``path`` (a checkout with its Snakefile), resolved; ValueError naming it otherwise."""
    folder = Path(path).resolve()
    missing = [part for part in WORKFLOW_PARTS if part != "report" and not (folder / part).exists()]
    if missing:
        raise ValueError(f"--workflow {path}: not a stickslip workflow folder (no {', '.join(missing)} there)")
    return folder


def copy_workflow(source: Path, destination: Path) -> Path:
    """Copy the parts of the workflow in ``source`` that a run needs into ``destination``."""
    destination.mkdir(parents=True, exist_ok=True)
    for part in WORKFLOW_PARTS:
        if (source / part).is_dir():
            shutil.copytree(source / part, destination / part, ignore=shutil.ignore_patterns("__pycache__"))
        elif (source / part).exists():
            shutil.copy2(source / part, destination / part)
    return destination


def synthetic_grid(n_points: int) -> dict:
    """The ``grid`` of a scan of ``n_points`` points: :data:`PLAN_T` times ``n_points / 20`` values of mu.

    Raises
    ------
    ValueError
        If ``n_points`` is not a positive multiple of ``len(PLAN_T)``.
    """
    per_curve = len(PLAN_T)
    if n_points < per_curve or n_points % per_curve:
        raise ValueError(f"points = {n_points}: must be a positive multiple of {per_curve} (T' values per curve)")
    mu = [round(0.1 + 0.001 * k, 4) for k in range(n_points // per_curve)]
    return {"T": PLAN_T, "mu": mu}


def workflow_environment(workflow: Path) -> dict:
    """The environment of this process, with the workflow's ``src`` first on PYTHONPATH when it has one."""
    env = dict(os.environ)
    if (workflow / "src").is_dir():
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(workflow / "src"), env.get("PYTHONPATH")]))
    return env


def job_table(output: str) -> dict[str, int]:
    """Rule name (and ``total``) -> job count, from the table Snakemake prints with ``--quiet rules``."""
    counts, lines = {}, output.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("job") and "count" in line:
            for row in lines[i + 2 :]:
                parts = row.split()
                if len(parts) != 2 or not parts[1].isdigit():
                    break
                counts[parts[0]] = int(parts[1])
            break
    return counts


def planned_points(console: str) -> int:
    """The points the plan line of a call's console says it simulates (0 if none)."""
    found = re.search(r"^stickslip: \d+ points, (\d+) to simulate in \d+ batch", console, re.MULTILINE)
    return int(found.group(1)) if found else 0


def time_plan(workflow, n_points: int, extra_args=(), simulated: bool = False) -> dict:
    """Time ``snakemake -n`` of a synthetic scan of ``n_points`` points in a copy of ``workflow``.

    The scan is ``config/test.yaml`` (the tiny run's settings) with the grid
    of :func:`synthetic_grid`, so that the job graph holds the batches of
    ``n_points`` points and one run's analysis jobs.

    Parameters
    ----------
    workflow : path
        The workflow folder (:func:`find_workflow`).
    n_points : int
        Points of the scan, a multiple of 20.
    extra_args : sequence of str
        More Snakemake arguments (e.g. ``("--profile", "profiles/slurm")``).
    simulated : bool
        First simulate the scan's points and build its dataset (untimed), then
        time the dry run of that dataset, up to date: what re-planning a
        finished scan costs. The plan must then have nothing to simulate.

    Returns
    -------
    dict
        ``seconds`` (wall time of the whole ``snakemake`` process, s),
        ``cpu_seconds`` (its user and system time, s: what other work on the
        machine does not inflate), ``max_rss_mb`` (its peak resident memory,
        MB), ``jobs`` (rule -> planned job count; ``simulate`` counts
        batches) and ``points`` (the points they simulate).

    Raises
    ------
    RuntimeError
        If Snakemake fails or does not plan to simulate ``n_points`` points.
    """
    import yaml

    workflow = find_workflow(workflow)
    grid = synthetic_grid(n_points)
    with tempfile.TemporaryDirectory(prefix="stickslip-plan-") as tmp:
        copy = copy_workflow(workflow, Path(tmp))
        (copy / "config/plan.yaml").write_text(yaml.safe_dump({"grid": grid}))
        configs = ["--configfile", "config/test.yaml", "config/plan.yaml"]
        target = ["--until", "aggregate"] if simulated else []
        if simulated:
            build = [sys.executable, "-m", "snakemake", "--quiet", "all", *configs, *target, *extra_args]
            subprocess.run(
                build, cwd=copy, env=workflow_environment(workflow), capture_output=True, text=True, check=True
            )
        command = [sys.executable, "-m", "snakemake", "-n", "--quiet", "rules", "--cores", "1",
                   *configs, *target, *extra_args]  # fmt: skip
        result, seconds, usage = _run_measured(command, copy, workflow_environment(workflow))
    output = result.stdout + result.stderr
    jobs, points = job_table(output), planned_points(output)
    if result.returncode != 0 or points != (0 if simulated else n_points):
        raise RuntimeError(
            f"snakemake -n of {n_points} points{' simulated' if simulated else ''} planned {points} points to simulate "
            f"(exit status {result.returncode}):\n{output[-3000:]}"
        )
    return {
        "seconds": seconds,
        "cpu_seconds": usage.ru_utime + usage.ru_stime,
        # Linux gives ru_maxrss in kB.
        "max_rss_mb": usage.ru_maxrss / 1024,
        "jobs": jobs,
        "points": points,
    }


def _run_measured(command, cwd, env):
    """Run ``command`` to its end: its completed process, wall seconds, and the resource usage of it alone."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        start = time.perf_counter()
        process = subprocess.Popen(command, cwd=cwd, env=env, stdout=out, stderr=err, text=True)
        # The usage of this child and its own children only (not of earlier calls), as it ends.
        _, status, usage = os.wait4(process.pid, 0)
        seconds = time.perf_counter() - start
        process.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0), err.seek(0)
        return subprocess.CompletedProcess(command, process.returncode, out.read(), err.read()), seconds, usage


#: The child of :func:`job_start`: Snakemake's script preamble (its imports and
#: the ``snakemake`` object), then scripts/simulate.py on a batch of one point.
#: Marks are taken by wrapping modules as the script imports them, so that
#: nothing is imported before the script imports it: "numba imported" when
#: numba is loaded (numpy with it), "imports done" at the first call of
#: ``simulate_dict``, "first interval" at the first kernel call; "written"
#: is taken when the script returns.
_JOB_CHILD = r"""
import sys, time
t_start = float(sys.argv[1])
import importlib.abc, importlib.machinery, json, runpy, types
marks = {}
def mark(name):
    marks.setdefault(name, time.time() - t_start)
def timed(function, name):
    def wrapper(*args, **kwargs):
        mark(name)
        return function(*args, **kwargs)
    return wrapper
def wrap_numba(module):
    mark("numba imported")
def wrap_points(module):
    module.simulate_dict = timed(module.simulate_dict, "imports done")
def wrap_dynamics(module):
    for kernel in ("advance", "advance_euler"):
        setattr(module, kernel, timed(getattr(module, kernel), "first interval"))
WRAP = {"numba": wrap_numba, "stickslip.products.points": wrap_points, "stickslip.model.dynamics": wrap_dynamics}
class _Hook(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name not in WRAP:
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        load = spec.loader.exec_module
        def exec_module(module):
            load(module)
            WRAP[name](module)
        spec.loader.exec_module = exec_module
        return spec
sys.meta_path.insert(0, _Hook())
import pickle
from snakemake.logging import logger
from snakemake.iocontainers import Snakemake
marks["snakemake preamble"] = time.time() - t_start
points, specs, record, threads = json.loads(sys.argv[3])
snakemake = types.SimpleNamespace(
    wildcards=types.SimpleNamespace(batch="benchmark"), input=types.SimpleNamespace(tables=[]),
    params=types.SimpleNamespace(points=points, specs=specs, code="benchmark"),
    log=[record + ".log"], output=types.SimpleNamespace(record=record), rule="simulate", threads=threads,
)
runpy.run_path(sys.argv[2], init_globals={"snakemake": snakemake}, run_name="__main__")
marks["written"] = time.time() - t_start
print(json.dumps(marks), flush=True)
"""


#: The marks of :func:`job_start`, in the order a batch job passes them.
JOB_MARKS = ("snakemake preamble", "numba imported", "imports done", "first interval", "written", "exit")


def job_start(workflow, repeat: int = 5, intervals: int = 1000, replicas: int = 2) -> list[dict]:
    """Time a batch job of scripts/simulate.py with one point, as Snakemake starts it, ``repeat`` times.

    The point is tiny (``replicas`` x ``intervals`` of the default
    distribution), so that its times are the job's fixed costs. One run
    first, untimed, fills numba's cache.

    Returns
    -------
    list of dict
        Per run, seconds since the process was started (``subprocess.Popen``),
        at each of :data:`JOB_MARKS`: ``snakemake preamble`` (Snakemake's
        imports done), ``numba imported`` (numpy and numba, as the
        package's kernels import them), ``imports done`` (the script calls
        ``simulate_dict``), ``first interval`` (the first kernel call: after
        numba's target set-up, the cached kernels' loading and stream 2's
        tables), ``written`` (the file written) and ``exit`` (the process
        gone).
    """
    from ..forces.distributions import DEFAULT_SPEC, make_distribution
    from ..simulation.grid import Point, distribution_id

    workflow = find_workflow(workflow)
    point = Point(distribution_id(make_distribution(DEFAULT_SPEC)), "P", "exact", 1.0, 0.6438, intervals, 0,
                  replicas, 1, 0.5)  # fmt: skip
    runs = []
    with tempfile.TemporaryDirectory(prefix="stickslip-job-") as tmp:
        path = Path(tmp) / "results" / point.path
        path.parent.mkdir(parents=True)
        argument = json.dumps([[str(path)], {point.distribution: DEFAULT_SPEC}, str(Path(tmp) / "batch.json"), 1])
        for i in range(repeat + 1):
            start = time.time()
            result = subprocess.run(
                [sys.executable, "-c", _JOB_CHILD, repr(start), str(workflow / "scripts/simulate.py"), argument],
                env=workflow_environment(workflow), capture_output=True, text=True,
            )  # fmt: skip
            exit_seconds = time.time() - start
            if result.returncode != 0:
                raise RuntimeError(f"the batch job failed (exit status {result.returncode}):\n{result.stderr[-3000:]}")
            if i > 0:
                runs.append(json.loads(result.stdout.splitlines()[-1]) | {"exit": exit_seconds})
    return runs


def run_plan(workflow, sizes) -> None:
    """Print the seconds of ``snakemake -n`` for a 20-point scan (start-up) and each size in ``sizes``."""
    for n_points in sizes:  # every size refused before the first (slow) run
        synthetic_grid(n_points)
    print(f"snakemake -n of synthetic scans ({sys.executable} -m snakemake, workflow {find_workflow(workflow)})")
    print(f"  {'points':>6s} {'wall s':>8s} {'CPU s':>7s} {'peak MB':>8s}")
    start = time_plan(workflow, len(PLAN_T))
    print(f"  {len(PLAN_T):>6d} {_plan_figures(start)}   (start-up: imports, config, one curve)")
    for n_points in (n for n in sizes if n > len(PLAN_T)):
        found = time_plan(workflow, n_points)
        per_point = (found["cpu_seconds"] - start["cpu_seconds"]) / (n_points - len(PLAN_T)) * 1e3
        goal = {10_000: "   (goal <= 10 s)", 100_000: "   (goal <= 10 s, <= 1000 MB)"}.get(n_points, "")
        print(f"  {n_points:>6d} {_plan_figures(found)}   {per_point:6.3f} CPU ms per point beyond start-up{goal}")


def _plan_figures(found: dict) -> str:
    return f"{found['seconds']:8.1f} {found['cpu_seconds']:7.1f} {found['max_rss_mb']:8.0f}"


#: The calls :func:`pipeline` times: the default call (the paper's run and the
#: reconciliation its comparison names), and the paper's run alone.
PIPELINES = {"default": [], "paper": ["--configfile", "config/paper-alone.yaml"]}


def pipeline(workflow, name: str = "default") -> dict:
    """Run one of :data:`PIPELINES` from an empty ``results/`` in a copy of ``workflow``, and measure it.

    Returns
    -------
    dict
        ``seconds`` (wall time of the ``snakemake`` process), ``cpu_seconds``
        (user + system time of it and all its jobs), ``benchmark_cpu_seconds``
        (the sum of ``cpu_time`` over ``results/benchmarks/``, as Snakemake
        samples it), ``jobs`` (rule -> jobs run), ``max_relative_se`` (the
        largest relative standard error of <V'> over the runs' datasets).
    """
    import csv
    import resource

    import numpy as np
    import yaml

    from ..netcdf import read_dataset

    workflow = find_workflow(workflow)
    with tempfile.TemporaryDirectory(prefix="stickslip-pipeline-") as tmp:
        copy = copy_workflow(workflow, Path(tmp))
        # The paper's run (its name), without the reconciliation its comparison names.
        paper_alone = {"name": "paper", "compare": {"reconciliation": None}}
        (copy / "config/paper-alone.yaml").write_text(yaml.safe_dump(paper_alone))
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        result = subprocess.run(
            [sys.executable, "-m", "snakemake", "--quiet", "rules", *PIPELINES[name]],
            cwd=copy, env=workflow_environment(workflow), capture_output=True, text=True,
        )  # fmt: skip
        seconds = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if result.returncode != 0:
            raise RuntimeError(f"snakemake ({name}) failed:\n{(result.stdout + result.stderr)[-3000:]}")
        sampled = 0.0
        for path in (copy / "results/benchmarks").rglob("*.tsv"):
            with open(path) as handle:
                sampled += float(next(csv.DictReader(handle, delimiter="\t"))["cpu_time"])
        worst = 0.0
        for path in (copy / "results").glob("*/dataset.nc"):
            ds = read_dataset(path)
            worst = max(worst, float(np.nanmax(ds["velocity_mean_se"] / np.abs(ds["velocity_mean_pooled"]))))
    return {
        "seconds": seconds,
        "cpu_seconds": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
        "benchmark_cpu_seconds": sampled,
        "jobs": job_table(result.stdout + result.stderr),
        "max_relative_se": worst,
    }


def run_pipeline(workflow, names) -> None:
    """Print the figures of :func:`pipeline` for each call in ``names``."""
    print(f"snakemake from an empty results/, all cores (workflow {find_workflow(workflow)})")
    print(f"  {'call':<8s} {'wall s':>7s} {'CPU s':>7s} {'sampled':>8s} {'jobs':>5s} {'batches':>8s} {'max SE':>7s}")
    for name in names:
        found = pipeline(workflow, name)
        jobs = found["jobs"]
        print(
            f"  {name:<8s} {found['seconds']:7.1f} {found['cpu_seconds']:7.1f} {found['benchmark_cpu_seconds']:8.1f} "
            f"{jobs.get('total', 0):5d} {jobs.get('simulate', 0):8d} {100 * found['max_relative_se']:6.2f}%"
        )


def run_replan(workflow, sizes) -> None:
    """Print the seconds of ``snakemake -n`` of the dataset of each synthetic scan in ``sizes``, simulated first."""
    for n_points in sizes:
        synthetic_grid(n_points)
    print(f"snakemake -n of simulated synthetic scans, up to their dataset (workflow {find_workflow(workflow)})")
    print(f"  {'points':>6s} {'wall s':>8s} {'CPU s':>7s} {'peak MB':>8s}")
    for n_points in sizes:
        found = time_plan(workflow, n_points, simulated=True)
        goal = "   (goal <= 5 s)" if n_points == 10_000 else ""
        print(f"  {n_points:>6d} {_plan_figures(found)}{goal}")


def run_job(workflow, repeat: int) -> None:
    """Print the times of :func:`job_start`: the best and the median of ``repeat`` runs."""
    runs = job_start(workflow, repeat)
    print(
        f"a batch job of scripts/simulate.py (one point), {repeat} runs (numba cache warm); seconds since the process started"
    )
    print(f"  {'':<20s} {'best':>7s} {'median':>7s}")
    for mark in JOB_MARKS:
        values = [run[mark] for run in runs]
        goal = f"   (goal: small against a local batch's {LOCAL_BATCH_SECONDS:g} s)" if mark == "first interval" else ""
        print(f"  {mark:<20s} {min(values):7.2f} {statistics.median(values):7.2f}{goal}")
