"""What a user's scan costs, stage by stage, against its simulation: ``stickslip benchmark --scan N``.

The scan is the tiny run's configuration (``config/test.yaml``: every
product of a run) on a grid of ``N`` points: :data:`SCAN_T_COUNT` values of
T' per curve, the curves differing in their seed only, so that each curve
is a simulation of its own (curves along mu or tau alone would be one
simulation: the exact scaling makes them the same forces rescaled). It runs
from an empty ``results/`` in a temporary copy of the workflow, on the
cores given, and reads what each job cost from the ``results/benchmarks``
files every rule writes (Snakemake's wall and CPU seconds of the job).

The figure it aims at is the ratio of the whole call's wall time to the
simulation's CPU time over the cores: what a scan costs beyond integrating
its points, with the cores kept busy. The simulation's CPU time is that of
:func:`stickslip.simulation.replicas.simulate_dict`, as a batch calls it, for
the scan's first curves (forces drawn once a curve, every T' integrated over
them) run again in this process after the scan, times the number of curves:
the curves differ in their seed only, and the kernel has no branch, so they
cost the same. The batches' own CPU also holds their starts and their
writing, and Snakemake samples a job's CPU too rarely to see all of a long
one. Other work on the machine lengthens the call's wall time but not that
CPU time, so it can only make the ratio worse.
"""

from __future__ import annotations

import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from .pipeline import copy_workflow, find_workflow, job_table, workflow_environment

#: T' values of each curve of the scan.
SCAN_T_COUNT = 100
#: The stage of the batches, which the ratio is taken against.
SIMULATION = "batches"


def scan_T(count: int = SCAN_T_COUNT) -> list[float]:
    """``count`` values of T', evenly spaced in (0, 0.98]."""
    return [round(0.98 * (k + 1) / count, 6) for k in range(count)]


def scan_grid(n_points: int, *, intervals: int = 100_000, replicas: int = 8, T_count: int = SCAN_T_COUNT) -> dict:
    """The ``grid`` of the scan of ``n_points`` points: ``n_points / T_count`` seeds, ``T_count`` T' each.

    Raises
    ------
    ValueError
        If ``n_points`` is not a positive multiple of ``T_count``.
    """
    if n_points < T_count or n_points % T_count:
        raise ValueError(f"--scan {n_points}: must be a positive multiple of {T_count} (T' values per curve)")
    return {
        "T": scan_T(T_count),
        "seed": list(range(1, n_points // T_count + 1)),
        "intervals": [intervals],
        "replicas": [replicas],
    }


def stage_of(benchmark: Path) -> str:
    """The stage a ``results/benchmarks`` file times: the batches, the forces, or its rule (one per figure kind)."""
    if benchmark.parent.name in (SIMULATION, "forces"):
        return benchmark.parent.name
    stem = benchmark.stem
    return "figure_constants" if stem.startswith("figure_constants_") else stem


def stage_costs(benchmarks) -> dict[str, dict]:
    """Stage -> ``{"jobs", "wall", "cpu"}`` (seconds summed over its jobs), from ``results/benchmarks`` files."""
    costs = defaultdict(lambda: {"jobs": 0, "wall": 0.0, "cpu": 0.0})
    for path in sorted(benchmarks):
        with open(path) as handle:
            row = next(csv.DictReader(handle, delimiter="\t"))
        stage = costs[stage_of(Path(path))]
        stage["jobs"] += 1
        stage["wall"] += float(row["s"])
        stage["cpu"] += float(row["cpu_time"])
    return dict(costs)


def simulation_cpu(results: Path, *, sample: int = 2) -> float:
    """CPU seconds of simulating every curve of a scan's points, from ``sample`` of them simulated again here.

    Parameters
    ----------
    results : Path
        The scan's ``results/``: its points (``points/``) and its run's
        dataset (``<run>/dataset.nc``, for the distribution's spec).
    sample : int
        Curves simulated (the first ones, in path order), each as its batch
        did: all its T' together, one thread.

    Returns
    -------
    float
        Their mean CPU seconds (``time.process_time``) times the number of curves.
    """
    from ..forces.distributions import make_distribution
    from ..netcdf import read_dataset
    from ..simulation.grid import Point, by_curve, distribution_id
    from ..simulation.replicas import simulate_dict

    curves = by_curve([Point.from_path(path) for path in sorted((results / "points").rglob("T*.nc"))])
    if not curves:
        raise ValueError(f"no point under {results / 'points'}: the scan simulated nothing")
    (dataset,) = results.glob("*/dataset.nc")
    distribution = make_distribution(json.loads(str(read_dataset(dataset)["distribution_spec"].values)))
    seconds = []
    for curve in [curves[0][:1], *curves[:sample]]:  # a point first, for the compiled kernels to be loaded
        point = curve[0]
        if distribution_id(distribution) != point.distribution:
            raise ValueError(f"{point.path}: not the distribution of {dataset}")
        start = time.process_time()
        simulate_dict(
            [member.T for member in curve],
            mu=point.mu,
            distribution=distribution,
            intervals=point.intervals,
            burn_in=point.burn_in,
            replicas=point.replicas,
            seed=point.seed,
            tau=point.tau,
            fluctuating=point.fluctuating,
            integrator=point.integrator,
            threads=1,
            stream=point.stream,
        )
        seconds.append(time.process_time() - start)
    return sum(seconds[1:]) / len(seconds[1:]) * len(curves)


def scan_figures(costs: dict[str, dict], seconds: float, cores: int, n_points: int, simulation: float) -> dict:
    """The scan's figures: per stage, the whole, and its ratio to the simulation's CPU time over the cores.

    Parameters
    ----------
    costs : dict
        :func:`stage_costs`.
    seconds : float
        Wall time of the whole call, s.
    cores : int
        Cores the call had.
    n_points : int
        Points of the scan.
    simulation : float
        CPU seconds of simulating the scan's curves (:func:`simulation_cpu`).

    Returns
    -------
    dict
        ``points``, ``cores``, ``seconds``, ``stages`` (``costs``, each with
        ``ms_per_point`` of CPU), ``simulation_seconds``, ``ratio``
        (``seconds`` / (``simulation_seconds`` / ``cores``)).
    """
    if SIMULATION not in costs or simulation <= 0:
        raise ValueError("no batch was timed: the scan simulated nothing (was results/ empty?)")
    stages = {name: cost | {"ms_per_point": 1e3 * cost["cpu"] / n_points} for name, cost in costs.items()}
    return {
        "points": n_points,
        "cores": cores,
        "seconds": seconds,
        "stages": stages,
        "simulation_seconds": simulation,
        "ratio": seconds / (simulation / cores),
    }


def time_scan(workflow, n_points: int, *, cores: int | None = None, **grid) -> dict:
    """Run the scan of ``n_points`` points (:func:`scan_grid`) from an empty ``results/`` and measure it.

    Parameters
    ----------
    workflow : path
        The workflow folder.
    n_points : int
        Points of the scan.
    cores : int, optional
        Cores for Snakemake (default: this machine's).
    **grid
        ``intervals``, ``replicas``, ``T_count`` of :func:`scan_grid`.

    Returns
    -------
    dict
        :func:`scan_figures`, with ``cpu_seconds`` (user and system time of
        the call and all its jobs) and ``jobs`` (rule -> jobs run).
    """
    import yaml

    workflow = find_workflow(workflow)
    cores = cores or os.cpu_count() or 1
    scan = {"grid": scan_grid(n_points, **grid)}
    with tempfile.TemporaryDirectory(prefix="stickslip-scan-") as tmp:
        copy = copy_workflow(workflow, Path(tmp))
        (copy / "config/scan.yaml").write_text(yaml.safe_dump(scan))
        command = [sys.executable, "-m", "snakemake", "--quiet", "rules", "--cores", str(cores),
                   "--configfile", "config/test.yaml", "config/scan.yaml"]  # fmt: skip
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        result = subprocess.run(command, cwd=copy, env=workflow_environment(workflow), capture_output=True, text=True)
        seconds = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if result.returncode != 0:
            raise RuntimeError(f"the scan of {n_points} points failed:\n{(result.stdout + result.stderr)[-3000:]}")
        costs = stage_costs((copy / "results/benchmarks").rglob("*.tsv"))
        simulation = simulation_cpu(copy / "results")
    found = scan_figures(costs, seconds, cores, n_points, simulation)
    found["cpu_seconds"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    found["jobs"] = job_table(result.stdout + result.stderr)
    return found


def report(found: dict) -> str:
    """The figures of :func:`time_scan` as the benchmark prints them."""
    n, cores = found["points"], found["cores"]
    lines = [
        f"scan of {n} points ({n // SCAN_T_COUNT if n >= SCAN_T_COUNT else 1} seeds x T'), {cores} cores: "
        f"{found['seconds']:.1f} s of wall, {found['cpu_seconds']:.1f} s of CPU",
        f"  {'stage':<22s} {'jobs':>5s} {'wall s':>8s} {'CPU s':>8s} {'CPU ms/point':>13s}",
    ]
    for name, cost in sorted(found["stages"].items(), key=lambda item: -item[1]["cpu"]):
        lines.append(
            f"  {name:<22s} {cost['jobs']:5d} {cost['wall']:8.1f} {cost['cpu']:8.1f} {cost['ms_per_point']:13.2f}"
        )
    simulation = found["simulation_seconds"]
    lines.append(
        f"  whole / (simulation CPU / cores) = {found['seconds']:.1f} / ({simulation:.1f} / {cores}) "
        f"= {found['ratio']:.2f}   (goal <= 2 at 10000 points)"
    )
    # CPU against the simulation: what the call costs beyond it, on any number of cores.
    lines.append(
        f"  whole CPU / simulation CPU = {found['cpu_seconds']:.1f} / {simulation:.1f} "
        f"= {found['cpu_seconds'] / simulation:.2f}"
    )
    return "\n".join(lines)


def run_scan(workflow, sizes, *, cores: int | None = None, record=None) -> None:
    """Print :func:`report` for each scan size; with ``record``, also write the figures there (JSON, a list)."""
    for n_points in sizes:  # every size refused before the first (slow) run
        scan_grid(n_points)
    found = []
    for n_points in sizes:
        found.append(time_scan(workflow, n_points, cores=cores))
        print(report(found[-1]), flush=True)
    if record is not None:
        from ..storage import write_json

        write_json(found, record)


def plot_scan_records(records, png) -> None:
    """Draw the CPU time per point of each stage against the scan's size, from :func:`run_scan`'s records."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..storage import atomic_path

    found = sorted(json.loads(Path(records).read_text()), key=lambda entry: entry["points"])
    sizes = [entry["points"] for entry in found]
    stages = sorted({name for entry in found for name in entry["stages"]})
    figure, axis = plt.subplots(figsize=(8.0, 4.2))
    ordered = sorted(stages, key=lambda s: -max(e["stages"].get(s, {}).get("ms_per_point", 0) for e in found))
    for n, name in enumerate(ordered):
        values = [entry["stages"].get(name, {}).get("ms_per_point", float("nan")) for entry in found]
        # Past the ten colours of the cycle, another line style tells the stages apart.
        axis.loglog(sizes, values, marker="o", linestyle="-" if n < 10 else ":", label=name)
    axis.loglog(sizes, [1e3 * e["seconds"] * e["cores"] / e["points"] for e in found], "k--", marker="s",
                label="whole call (wall x cores)")  # fmt: skip
    axis.set_xlabel("points in the scan")
    axis.set_ylabel("CPU ms per point")
    axis.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    axis.set_title(f"a scan's cost per point, stage by stage ({found[-1]['cores']} cores)", fontsize=9)
    figure.tight_layout()
    with atomic_path(png) as tmp:
        figure.savefig(tmp, dpi=150, metadata={"Software": None})
    plt.close(figure)


def markdown_table(records) -> str:
    """The figures of :func:`run_scan`'s records as a markdown table: CPU ms per point of each stage, and the ratio."""
    found = sorted(json.loads(Path(records).read_text()), key=lambda entry: entry["points"])
    stages = sorted(
        {name for e in found for name in e["stages"]}, key=lambda s: -found[-1]["stages"].get(s, {}).get("cpu", 0)
    )
    head = "| stage (CPU ms per point) | " + " | ".join(f"{e['points']} points" for e in found) + " |"
    rows = [head, "|---|" + "---:|" * len(found)]
    for name in stages:
        cells = [f"{e['stages'][name]['ms_per_point']:.2f}" if name in e["stages"] else "" for e in found]
        rows.append(f"| {name} | " + " | ".join(cells) + " |")
    rows.append("| whole call, wall s | " + " | ".join(f"{e['seconds']:.1f}" for e in found) + " |")
    rows.append("| simulation CPU s | " + " | ".join(f"{e['simulation_seconds']:.1f}" for e in found) + " |")
    rows.append("| whole / (simulation CPU / cores) | " + " | ".join(f"{e['ratio']:.2f}" for e in found) + " |")
    if all("cpu_seconds" in e for e in found):
        rows.append("| whole call, CPU s | " + " | ".join(f"{e['cpu_seconds']:.1f}" for e in found) + " |")
        ratios = (e["cpu_seconds"] / e["simulation_seconds"] for e in found)
        rows.append("| whole CPU / simulation CPU | " + " | ".join(f"{r:.2f}" for r in ratios) + " |")
    return "\n".join(rows) + "\n"
