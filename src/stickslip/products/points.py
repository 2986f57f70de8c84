"""Simulate a batch of points: one NetCDF file per point, with its checksum and producer, then the batch's record.

A batch (:func:`stickslip.workflow.planning.batches`) is one job that simulates many
points, one after the other, in one process. Each point is written as soon
as it is done, atomically, with its checksum file recording the code digest
of what simulated it (:func:`stickslip.products.integrity.write_checksum`); so an
interrupted batch loses only the point it was simulating, and the next call
finds the points it finished up to date. The batch's record, written last,
lists the points with their sha256: it is what Snakemake waits for.
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path

from .. import provenance
from ..forces.distributions import make_distribution
from ..simulation.grid import Point
from ..simulation.replicas import simulate_dict
from ..storage import write_numeric_dataset, write_text
from .integrity import recorded, write_checksum

log = logging.getLogger(__name__)


def point_of(path) -> Point:
    """The point a file path names; ``ValueError`` naming the path if it names none."""
    point = Point.from_path(path)
    if point is None:
        raise ValueError(f"{path}: not a point path (<results>/points/<distribution>/<curve>/T<T'>.nc)")
    return point


def simulate_point(point: Point, path, distribution, *, threads: int, code: str, writer: str) -> None:
    """Simulate one point (all its replicas at its T') and write it to ``path`` with its checksum.

    Parameters
    ----------
    point : Point
        Its parameters.
    path : str or Path
        The point file (``<results>/<point.path>``).
    distribution : ForceDistribution
        The force distribution its ``distribution`` id names.
    threads : int
        Threads for its replicas (bit-identical to one thread).
    code : str
        The simulation's code digest, recorded in the checksum file.
    writer : str
        What wrote it, for the file's ``history``.
    """
    start = time.perf_counter()
    dataset = simulate_dict(
        [point.T],
        mu=point.mu,
        distribution=distribution,
        intervals=point.intervals,
        burn_in=point.burn_in,
        replicas=point.replicas,
        seed=point.seed,
        tau=point.tau,
        fluctuating=point.fluctuating,
        integrator=point.integrator,
        threads=threads,
        stream=point.stream,
    )
    elapsed = time.perf_counter() - start
    dataset["attrs"].update(provenance.attributes())
    write_numeric_dataset(dataset, path, writer=writer)
    write_checksum(path, code)
    rate = point.replicas * (point.intervals + point.burn_in) / elapsed
    log.info("%s: %.2f s, %.3g intervals per second", path, elapsed, rate)


def simulate_batch(paths, specs: dict, tables, *, threads: int, code: str, record, writer: str) -> None:
    """Simulate the points of a batch, one after the other, then write the batch's record.

    Parameters
    ----------
    paths : sequence of str
        The point files to write, each named by its parameters.
    specs : dict
        Distribution id -> its (compact) spec, for every distribution the points name.
    tables : dict
        The stored tables the compact specs name (:func:`stickslip.forces.tables.read_tables`).
    threads : int
        Threads for each point's replicas.
    code : str
        The simulation's code digest.
    record : str or Path
        The batch's record: JSON, its points with their sha256, written last.
    writer : str
        What wrote the points, for their ``history``.
    """
    points = [point_of(path) for path in paths]
    unknown = sorted({point.distribution for point in points} - set(specs))
    if unknown:
        raise ValueError(f"batch {record}: no spec for the distribution(s) {', '.join(unknown)}")
    distributions = {}
    for n, (point, path) in enumerate(zip(points, paths, strict=True), 1):
        if point.distribution not in distributions:
            distributions[point.distribution] = make_distribution(specs[point.distribution], tables=tables)
        log.info("point %d of %d, %s, %d threads", n, len(points), point, threads)
        simulate_point(point, path, distributions[point.distribution], threads=threads, code=code, writer=writer)
    entries = [{"path": str(path), "sha256": recorded(path).sha256} for path in paths]
    write_text(json.dumps({"code": code, "points": entries}, indent=1) + "\n", Path(record))
