"""Speed of the flows (``stickslip benchmark --flows``): one flow solve, and the paper run's flows job.

The targets the flows are developed against: one flow solve (the plane
shear with the wall law, a scalar root, the slowest of the three) in at most
10 ms, and the paper run's flows job (read the law, solve every flow, write
flows.nc and flows.md) in at most 2 s; the figures are a job of their own
(``flows_figures``), timed apart. Each figure is the best of ``--repeat``
timings in this process (the jobs' interpreter start and imports are not in
it, and are printed apart).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path


def _best(work, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        work()
        best = min(best, time.perf_counter() - start)
    return best


def measure_flows(workflow=".", repeat: int = 3) -> dict:
    """Seconds of a flow solve of each geometry and condition, and of each part of the paper run's flows job.

    Parameters
    ----------
    workflow : path
        The workflow folder; its ``results/paper/wall_law.nc`` (the paper's run) must exist.
    repeat : int
        Timings per figure; the best is kept.

    Returns
    -------
    dict
        Name -> seconds.

    Raises
    ------
    FileNotFoundError
        No wall law of the paper's run: run ``snakemake`` first.
    """
    import yaml

    from ..figures.flows import flow_figures
    from ..figures.style import save_figures
    from ..flows.geometries import chute, plane_shear, vertical_chute
    from ..flows.product import flow_setup, flows_dataset, run_law
    from ..flows.walls import Walls
    from ..netcdf import read_dataset, write_dataset
    from ..reports.flows import flows_markdown
    from ..storage import write_text
    from ..workflow.configuration import check_run

    workflow = Path(workflow)
    path = workflow / "results/paper/wall_law.nc"
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist: run snakemake first (the paper's run)")
    config = yaml.safe_load((workflow / "config/config.yaml").read_text())
    check_run(config, workflow / "config/schema.yaml", "config/config.yaml")
    settings = config["flows"]
    law = run_law(path, settings["curve"])
    setup = flow_setup(settings)
    walls = Walls(law, setup["grains"], setup["rheology"])
    times = {}
    solves = {
        "chute": lambda condition: chute(26.0, 0.02, condition, walls),
        "plane shear": lambda condition: plane_shear(0.5, 0.02, 1000.0, condition, walls),
        "vertical chute": lambda condition: vertical_chute(300.0, 0.02, condition, walls),
    }
    for geometry, solve in solves.items():
        for condition in ("no_slip", "wall_law", "navier"):
            times[f"one solve: {geometry}, {condition}"] = _best(
                lambda solve=solve, condition=condition: solve(condition), repeat * 10
            )
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        times["job: read the law"] = _best(lambda: run_law(path, settings["curve"]), repeat)
        times["job: every flow (flows_dataset)"] = _best(lambda: flows_dataset(law, settings), repeat)
        ds = flows_dataset(law, settings)
        times["job: write flows.nc"] = _best(lambda: write_dataset(ds, folder / "flows.nc"), repeat)
        written = read_dataset(folder / "flows.nc")
        times["job: flows.md"] = _best(lambda: write_text(flows_markdown(written), folder / "flows.md"), repeat)
        stems = {name: folder / name for name in flow_figures(written)}
        times["figures job: the four figures"] = _best(lambda: save_figures(flow_figures(written), stems), repeat)
    return times


def run_flows(workflow=".", repeat: int = 3) -> None:
    """Print :func:`measure_flows` against the targets."""
    times = measure_flows(workflow, repeat)
    print(f"stickslip benchmark: the flows of the paper's run, one core, best of {repeat}")
    for name, seconds in times.items():
        print(f"  {name:<44s} {seconds * 1e3:10.2f} ms")
    slowest = max(v for k, v in times.items() if k.startswith("one solve"))
    job = sum(v for k, v in times.items() if k.startswith("job"))
    print(f"  slowest single solve                         {slowest * 1e3:10.2f} ms   (goal <= 10 ms)")
    print(f"  the job's work, in all                       {job:10.2f} s    (goal <= 2 s)")
    print(
        "  (the job's own process start and imports come on top: results/benchmarks/paper/flows.tsv has it all,"
        " flows_figures.tsv the figures job's)"
    )
