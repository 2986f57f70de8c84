"""What a run will cost, before it starts, and how its points are cut into batches.

The pipeline prints this at the start of every call and refuses a call whose
points still to simulate would take more than ``max_cpu_hours`` (a config
key), so that a typo such as ``intervals: [10000000000000]`` stops at once
instead of starting weeks of jobs. The rates are measured ones
(``stickslip benchmark``), so the figures are estimates for a machine like
the one they were measured on.

The point is the unit of identity and caching (one file each); the *batch*
is the unit of scheduling: one job, one process, many points, so that a
process's start (interpreter, imports, numba's cached compile) is paid once
per batch. :func:`batches` sizes them by the estimated work.
"""

from __future__ import annotations

import bisect
import hashlib
import itertools
import math
import uuid
from dataclasses import dataclass
from pathlib import Path

from ..model.integrators import parse_integrator
from ..simulation.grid import by_curve

#: Intervals per second on one core of the exact kernel integrating one T',
#: its replicas side by side, and of drawing the forces, by force stream.
#: A batch draws a curve's forces once and integrates each of its T' over
#: them (stickslip.products.points), so a curve of n T' costs the forces once
#: and the kernel n times. Measured by `stickslip benchmark` (the kernel
#: alone, 16 replicas; the forces alone) and rounded down, so that the
#: estimates and time limits err long; each curve's seconds and rate are in
#: its batch's log, results/logs/batches/.
EXACT_KERNEL_INTERVALS_PER_SECOND = 5.0e7
FORCE_INTERVALS_PER_SECOND = {1: 1.4e7, 2: 7.0e7}
#: Forward-Euler steps per second on one core (the reconciliation's points).
EULER_STEPS_PER_SECOND = 2.0e8
#: CPU-seconds of a job besides its simulation: the interpreter's start, the
#: imports, the reading and writing; a batch's start (`stickslip benchmark
#: --job`), and the mean of the other jobs (force tables, dataset, fits,
#: comparison, figures, summary, limits, wall law), as the ``cpu_time`` of
#: results/benchmarks/ gives them.
BATCH_START_SECONDS = 2.5
OTHER_JOB_SECONDS = 1.7
#: Estimated seconds of simulation a batch carries at least, where nothing
#: sets ``batch_seconds``: with a local executor, a minute, for a batch's
#: start (an interpreter, the imports, the compiled kernels loaded) to be a
#: few per cent of it; a call with less work than one such batch per core
#: still has one batch per core, and an interrupted batch loses only the
#: curve it was on, so larger batches cost nothing else. On a cluster (any
#: other executor), the ten minutes and more that administrators expect of a job.
LOCAL_BATCH_SECONDS = 60.0
CLUSTER_BATCH_SECONDS = 600.0
#: The SLURM time limit is this many times the estimate: a node may be twice
#: as slow as the machine the rates were measured on, and then a margin of three.
TIME_LIMIT_FACTOR = 6


def cpu_seconds(
    *, replicas: int, intervals: int, burn_in: int, integrator: str, tau: float, stream: int, n_T: int = 1
) -> float:
    """Estimated CPU-seconds of simulating ``n_T`` values of T' of one curve together on one core.

    The replicas' forces are drawn once, and each T' is integrated over them;
    burn-in included.
    """
    n = replicas * (intervals + burn_in)
    dt = parse_integrator(integrator)
    per_T = n / EXACT_KERNEL_INTERVALS_PER_SECOND if dt is None else n * max(1.0, tau / dt) / EULER_STEPS_PER_SECOND
    return n / FORCE_INTERVALS_PER_SECOND[stream] + n_T * per_T


def curve_cpu_seconds(points) -> float:
    """Estimated CPU-seconds of simulating ``points``, all of one curve (they differ in T' only), together."""
    first = points[0]
    return cpu_seconds(
        replicas=first.replicas,
        intervals=first.intervals,
        burn_in=first.burn_in,
        integrator=first.integrator,
        tau=first.tau,
        stream=first.stream,
        n_T=len(points),
    )


@dataclass(frozen=True)
class Batch:
    """Points simulated by one job, curve by curve.

    Attributes
    ----------
    name : str
        ``<prefix><index>of<count>-<digest>``: its place among the batches
        it was cut with, and 12 hex digits of the sha256 of its point paths
        and the simulation's code digest (two calls that simulate the same
        points with the same code name their batch alike).
    points : tuple of Point
        Its points, in the order it simulates them.
    seconds : float
        Estimated CPU-seconds of their simulation (:func:`curve_cpu_seconds` of each of its curves).
    """

    name: str
    points: tuple
    seconds: float


def batches(
    points, *, slots: int, batch_seconds: float, strict: bool = False, code: str = "", prefix: str = ""
) -> list[Batch]:
    """Cut the points to simulate into batches of about equal estimated work, keeping curves together.

    The rule: ``slots * k`` batches, ``k`` the largest integer that leaves
    each batch at least ``batch_seconds`` of estimated simulation, and never
    more batches than points. When there is less work than ``slots`` batches
    of ``batch_seconds`` (``k = 0``), ``slots`` batches all the same, so that
    every slot (core) has one; with ``strict`` (a cluster, where
    ``batch_seconds`` is the least a job should carry), as many batches as
    hold ``batch_seconds`` each instead, at least one. The work is that of
    each curve simulated whole (:func:`curve_cpu_seconds`), and the points,
    in path order (curve after curve, T' within each), are cut into that many
    consecutive stretches of about equal work: a batch holds whole curves and
    at most a part of a curve at either end, so that its curves' forces are
    drawn once for most of their T'. Batches differ by about one point's work
    and the forces of a curve cut in two. The batching changes no number:
    each point's result depends on its parameters only.

    Parameters
    ----------
    points : iterable of Point
        The points to simulate (duplicates are dropped).
    slots : int
        Batches that run at once: the local cores over a batch's threads, or
        the cluster jobs Snakemake keeps submitted.
    batch_seconds : float
        The least estimated simulation per batch, in CPU-seconds.
    strict : bool
        Keep ``batch_seconds`` a floor even when that leaves slots idle.
    code : str
        The simulation's code digest, part of the batch names.
    prefix : str
        Put before each name (the run whose points they are, in the pipeline).
    """
    points = sorted(dict.fromkeys(points), key=lambda point: point.path)
    if not points:
        return []
    curves = by_curve(points)
    curve_seconds = [curve_cpu_seconds(curve) for curve in curves]
    total = sum(curve_seconds)
    count = batch_count(total, len(points), slots=slots, batch_seconds=batch_seconds, strict=strict)
    # Each point carries its curve's work in equal shares; a cut goes to the
    # boundary between points nearest each multiple of total / count.
    shares = [seconds / len(curve) for curve, seconds in zip(curves, curve_seconds) for _ in curve]
    cumulative = list(itertools.accumulate(shares))
    cuts = [0]
    for index in range(1, count):
        target = cumulative[-1] * index / count
        after = bisect.bisect_left(cumulative, target)  # the point whose share the target falls in
        before = cumulative[after - 1] if after else 0.0
        cut = after if target - before < cumulative[after] - target else after + 1
        # At least one point in this batch and in each one after it.
        cuts.append(min(max(cut, cuts[-1] + 1), len(points) - (count - index)))
    cuts.append(len(points))
    result = []
    for index, (first, stop) in enumerate(itertools.pairwise(cuts)):
        batch = points[first:stop]
        seconds = sum(curve_cpu_seconds(curve) for curve in by_curve(batch))
        digest = hashlib.sha256("\n".join([code, *(point.path for point in batch)]).encode()).hexdigest()[:12]
        result.append(Batch(f"{prefix}{index + 1}of{count}-{digest}", tuple(batch), seconds))
    return result


def batch_count(seconds: float, points: int, *, slots: int, batch_seconds: float, strict: bool = False) -> int:
    """How many batches :func:`batches` cuts ``points`` points of ``seconds`` estimated CPU-seconds into."""
    slots = max(1, int(slots))
    per_slot = math.floor(seconds / (slots * batch_seconds))
    if per_slot >= 1:
        count = slots * per_slot
    else:
        count = max(1, math.floor(seconds / batch_seconds)) if strict else slots
    return min(points, count)


#: The most points one call plans: beyond, listing the points, their files and
#: their batches alone would take seconds (and a grid of a million points a
#: minute and a gigabyte) before the first job. A larger study is cut into scans.
MAX_PLANNED_POINTS = 100_000
#: The most values a run's config holds, a list counted as often as it appears:
#: YAML aliases nested in each other repeat a list without its text growing.
MAX_CONFIG_VALUES = 1_000_000


def config_values(node, limit: int = MAX_CONFIG_VALUES) -> tuple[tuple, int] | None:
    """The deepest key of ``node`` holding more than ``limit`` values, and how many; None if none.

    Values are counted as the config would be expanded (a list that appears
    twice counts twice), but each list or mapping is walked once, so that
    this takes a moment whatever the count.
    """
    sizes: dict[int, int] = {}

    def size(value) -> int:
        if not isinstance(value, (list, dict)):
            return 1
        if id(value) not in sizes:
            sizes[id(value)] = 0  # a cycle (impossible in safe YAML) counts as nothing
            children = value.values() if isinstance(value, dict) else value
            sizes[id(value)] = sum(size(child) for child in children)
        return sizes[id(value)]

    if size(node) <= limit:
        return None
    path = ()
    while isinstance(node, dict):
        key = next((key for key, child in node.items() if size(child) > limit), None)
        if key is None:
            break
        path, node = (*path, key), node[key]
    return path, size(node)


def grid_points(grid) -> int:
    """How many points a run's grid holds (:class:`stickslip.simulation.grid.RunGrid`), without listing them."""
    return math.prod(len(values) for values in grid.axes.values())


def grid_cpu_seconds(grid) -> float:
    """Estimated CPU-seconds of simulating every point of a grid (:func:`curve_cpu_seconds` of each curve), without listing them.

    The cost of a curve is a sum of terms, each a product of its axes'
    values (:func:`cpu_seconds`), so the sum over the grid is a product of
    sums over the axes.
    """
    axes = grid.axes
    n_T = len(axes["T"])
    # sum over replicas x intervals x burn_in of replicas * (intervals + burn_in)
    lengths = sum(axes["replicas"]) * (
        len(axes["burn_in"]) * sum(axes["intervals"]) + len(axes["intervals"]) * sum(axes["burn_in"])
    )
    per_T = 0.0  # sum over integrator x tau of the kernel's seconds per interval of one T'
    for integrator in axes["integrator"]:
        dt = parse_integrator(integrator)
        for tau in axes["tau"]:
            per_T += (
                1 / EXACT_KERNEL_INTERVALS_PER_SECOND if dt is None else max(1.0, tau / dt) / EULER_STEPS_PER_SECOND
            )
    forces = len(axes["integrator"]) * len(axes["tau"]) / FORCE_INTERVALS_PER_SECOND[grid.stream]
    others = math.prod(len(axes[axis]) for axis in ("distribution", "fluctuating", "mu", "seed"))
    return others * lengths * (forces + n_T * per_T)


def check_grid_sizes(grids: dict, *, slots: int, batch_seconds: float, strict: bool, source: str = "config") -> None:
    """Refuse a call whose grids hold more than :data:`MAX_PLANNED_POINTS` points, before listing any.

    The message gives the cost the plan line would print for simulating them
    all (:func:`grid_cpu_seconds`, the batches' starts).

    Parameters
    ----------
    grids : dict
        Run name -> its :class:`stickslip.simulation.grid.RunGrid`.
    slots, batch_seconds, strict
        As for :func:`batches`.
    """
    points = {name: grid_points(grid) for name, grid in grids.items()}
    total = sum(points.values())
    if total <= MAX_PLANNED_POINTS:
        return
    seconds = sum(grid_cpu_seconds(grid) for grid in grids.values())
    count = sum(
        batch_count(grid_cpu_seconds(grid), points[name], slots=slots, batch_seconds=batch_seconds, strict=strict)
        for name, grid in grids.items()
    )
    hours = (seconds + count * BATCH_START_SECONDS) / 3600
    runs = ", ".join(f"run {name}: {n} points" for name, n in points.items())
    raise ValueError(
        f"{source}: {total} points ({runs}), more than the {MAX_PLANNED_POINTS} one call plans; simulating them "
        f"all would take about {_duration(hours)} of CPU in {count} batches ({hours:.3g} CPU-hours at the measured "
        "rates of stickslip.workflow.planning). Check the grid's axes (grid.T, grid.mu, ...); a larger study is "
        "cut into scans (config/scans/), each planned by its own call"
    )


def call_id() -> str:
    """A name of one call of the pipeline that no other call has: what makes its batch requests its own."""
    return uuid.uuid4().hex


def request(batch: Batch, call: str) -> dict:
    """What a batch's request file holds: its points (paths under results/), estimated seconds, and the call.

    The call that planned it (:func:`call_id`) is part of it: a batch planned
    again for the same points (the same point removed twice) then has a
    request that differs from every earlier one, so that Snakemake, which
    passes over an input that is newer but holds what it held when a job
    last read it, sees it as new and reruns the datasets that wait for it.
    """
    return {"points": [f"results/{point.path}" for point in batch.points], "seconds": batch.seconds, "call": call}


def time_limit_minutes(seconds: float) -> int:
    """The SLURM time limit of a batch of ``seconds`` estimated: ``TIME_LIMIT_FACTOR`` times it, at least 2 minutes.

    The floor covers the job's start (imports, numba's cached compile) on a
    slow node.
    """
    return max(2, math.ceil(TIME_LIMIT_FACTOR * (seconds + BATCH_START_SECONDS) / 60))


@dataclass(frozen=True)
class Plan:
    """The cost of one call of the pipeline.

    Attributes
    ----------
    points : int
        Points of all its runs.
    to_simulate : int
        Points this call will simulate (missing or stale).
    cpu_hours : float
        Estimated CPU-hours of the points to simulate.
    batches : int
        Batch jobs they are cut into (:func:`batches`).
    largest_job_hours : float
        Estimated hours of the longest of those jobs (on one core), its start included.
    largest_job : str
        That batch's name, or "" when nothing is to be simulated.
    other_jobs : int
        Jobs other than the batches this call will run, about (:func:`run_jobs`).
    all_job : bool
        Whether rule ``all`` (no command: what the call asks for) is among
        the jobs, as Snakemake counts it, when anything is to run.
    """

    points: int
    to_simulate: int
    cpu_hours: float
    batches: int
    largest_job_hours: float
    largest_job: str
    other_jobs: int = 0
    all_job: bool = False

    @property
    def jobs(self) -> int:
        """The jobs of the call, as Snakemake's job table counts them: batches, the other jobs, rule all."""
        jobs = self.batches + self.other_jobs
        return jobs + 1 if jobs and self.all_job else jobs

    @property
    def total_cpu_hours(self) -> float:
        """Estimated CPU-hours of every job: the simulations, each batch's start, the other jobs."""
        seconds = self.batches * BATCH_START_SECONDS + self.other_jobs * OTHER_JOB_SECONDS
        return self.cpu_hours + seconds / 3600


def plan(points: int, batches_: list[Batch], other_jobs: int = 0, all_job: bool = False) -> Plan:
    """The cost of a call of ``points`` points whose points to simulate are cut into ``batches_``.

    ``other_jobs`` is the number of the call's other jobs (:func:`run_jobs`
    of each run), counted at :data:`OTHER_JOB_SECONDS` each.
    """
    largest = max(batches_, key=lambda batch: batch.seconds, default=None)
    return Plan(
        points=points,
        to_simulate=sum(len(batch.points) for batch in batches_),
        cpu_hours=sum(batch.seconds for batch in batches_) / 3600,
        batches=len(batches_),
        largest_job_hours=0.0 if largest is None else (largest.seconds + BATCH_START_SECONDS) / 3600,
        largest_job="" if largest is None else f"batch {largest.name}, {_count(len(largest.points), 'point')}",
        other_jobs=other_jobs,
        all_job=all_job,
    )


def run_jobs(products: dict, figure_inputs: dict | None = None, points_missing: bool = False, until=()) -> int:
    """How many jobs other than its points' batches one run needs for its missing products.

    Parameters
    ----------
    products : dict
        Job -> the product files it makes
        (:func:`stickslip.workflow.products.run_products`). A job runs when
        one of its files is missing, when the run's points change and it
        reads the dataset, or when a job whose products it reads runs
        (:data:`stickslip.workflow.products.READS`).
    figure_inputs : dict, optional
        Job -> its files, for the jobs only the figures job reads
        (:func:`stickslip.workflow.products.figure_inputs`): one runs when the
        figures do and one of its files is missing.
    points_missing : bool
        Whether any of the run's points is still to simulate: then its
        dataset changes, and every job that reads it runs.
    until : sequence of str
        The rules of the call's ``--until``: only the dataset's job counts
        when they are ``simulate`` or ``aggregate`` (the batches are counted
        apart).
    """
    from .products import READS, WITHOUT_DATASET

    needed = {
        job
        for job, files in products.items()
        if (points_missing and job not in WITHOUT_DATASET) or not all(Path(file).exists() for file in files)
    }
    # A job that reads what a job to run rewrites runs too (Snakemake: its input files are updated).
    needed |= {job for job, upstream in READS.items() if job in products and needed & set(upstream)}
    if "figures" in needed:
        needed |= {job for job, files in (figure_inputs or {}).items() if not all(Path(f).exists() for f in files)}
    if until and set(until) <= {"simulate", "aggregate"}:
        needed &= {"aggregate"} if "aggregate" in until else set()
    return len(needed)


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _duration(hours: float) -> str:
    if hours < 1 / 60:
        return f"{hours * 3600:.0f} s"
    if hours < 1:
        return f"{hours * 60:.1f} min"
    if hours < 48:
        return f"{hours:.1f} h"
    return f"{hours / 24:.1f} days"


def describe(plan: Plan, curves: dict[str, str] | None = None, reasons: dict[str, str] | None = None) -> str:
    """One line for the start of a call: what it will run, what that costs, and each run's curves and origin.

    Parameters
    ----------
    plan : Plan
        The call's plan (:func:`plan`).
    curves : dict, optional
        Run name -> its curves in a few words (:meth:`stickslip.simulation.grid.RunGrid.describe_curves`).
    reasons : dict, optional
        Run name -> why this call runs it
        (:func:`stickslip.workflow.configuration.runs_and_reasons`).
    """
    jobs = plan.jobs
    if jobs == 0:
        line = f"stickslip: {plan.points} points, all simulated already, nothing else to do"
    else:
        simulated = (
            "all simulated already"
            if plan.to_simulate == 0
            else f"{plan.to_simulate} to simulate in {plan.batches} batch{'' if plan.batches == 1 else 'es'}"
        )
        line = (
            f"stickslip: {plan.points} points, {simulated}: about {_duration(plan.total_cpu_hours)} of CPU for "
            f"{jobs} job{'' if jobs == 1 else 's'} ({plan.total_cpu_hours:.3g} CPU-hours at the measured "
            f"rates of stickslip.workflow.planning: simulation {_duration(plan.cpu_hours)}, "
            f"{plan.batches} batch starts at {BATCH_START_SECONDS:g} s, "
            f"{plan.other_jobs} other jobs at {OTHER_JOB_SECONDS:g} s"
            f"{', and rule all' if jobs > plan.batches + plan.other_jobs else ''})"
        )
        if plan.to_simulate:
            line += f"; the largest batch about {_duration(plan.largest_job_hours)} ({plan.largest_job})"
    runs = []
    for name in dict.fromkeys([*(curves or {}), *(reasons or {})]):
        text = f"run {name}"
        if curves and name in curves:
            text += f": {curves[name]}"
        if reasons and name in reasons:
            text += f", {reasons[name]}"
        runs.append(text)
    return "; ".join([line, *runs])


#: max_cpu_hours when the config does not set it: two days of one core.
DEFAULT_MAX_CPU_HOURS = 48.0


def max_cpu_hours(config: dict, source: str = "config") -> float:
    """The call's ``max_cpu_hours``: a finite number > 0, or ``ValueError`` naming the key and value."""
    value = config.get("max_cpu_hours", DEFAULT_MAX_CPU_HOURS)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{source}: max_cpu_hours = {value!r}: must be a finite number of hours > 0")
    return float(value)


def batch_seconds(config: dict, local: bool, source: str = "config") -> float:
    """The call's ``batch_seconds``, or the default for a local or a cluster executor; ``ValueError`` naming a bad value."""
    value = config.get("batch_seconds")
    if value is None:
        return LOCAL_BATCH_SECONDS if local else CLUSTER_BATCH_SECONDS
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{source}: batch_seconds = {value!r}: must be a finite number of seconds > 0")
    return float(value)


def check_budget(plan: Plan, max_cpu_hours: float, source: str = "config") -> None:
    """Refuse a plan whose CPU-hours (:attr:`Plan.total_cpu_hours`, as the plan line prints them) exceed ``max_cpu_hours``."""
    if plan.total_cpu_hours > max_cpu_hours:
        raise ValueError(
            f"{source}: max_cpu_hours = {max_cpu_hours:g}: this call would take about "
            f"{plan.total_cpu_hours:.3g} CPU-hours ({_duration(plan.total_cpu_hours)} on one core, as its plan "
            f"line says; the largest job {_duration(plan.largest_job_hours)}). Check grid.intervals, "
            "grid.replicas and the grid's size; if this is meant, confirm it with "
            f"--config max_cpu_hours={math.ceil(plan.total_cpu_hours)} or more"
        )


def check_cli_budget(cpu_hours: float, max_cpu_hours: float) -> None:
    """Refuse a ``stickslip simulate`` call estimated above ``--max-cpu-hours``, saying how to confirm it."""
    if cpu_hours > max_cpu_hours:
        raise ValueError(
            f"--max-cpu-hours {max_cpu_hours:g}: the simulation would take about {cpu_hours:.3g} CPU-hours "
            f"({_duration(cpu_hours)} on one core, at the measured rates of stickslip.workflow.planning). "
            "Check --intervals, --replicas, --integrator and the number of T'; if this is meant, confirm it "
            f"with --max-cpu-hours {math.ceil(cpu_hours)} or more"
        )
