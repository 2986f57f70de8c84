"""Simulate a batch of points: one NetCDF file per point, with its checksum and producer, then the batch's record.

A batch (:func:`stickslip.workflow.planning.batches`) is one job that simulates many
points in one process. Its points of one curve (every parameter the same
but T') are simulated together: all T' of a replica see the same forces, so
each replica's forces are drawn once and drive every T' of the curve
(:func:`stickslip.simulation.replicas.run_replicas`), with each T' integrated
as it is alone, to the bit. The curves go one after the other, and each
point is written as soon as its curve is done, atomically, with its checksum
file recording the code digest of what simulated it
(:func:`stickslip.products.integrity.write_checksum`); so an interrupted batch
loses only the points of the curve it was simulating, and the next call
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
from ..netcdf import write_numeric_dataset
from ..simulation.grid import Point, by_curve
from ..simulation.replicas import simulate_dict
from ..storage import write_text
from .integrity import recorded, write_checksum

log = logging.getLogger(__name__)

#: The format of a point's file (:func:`stickslip.netcdf.write_numeric_dataset`): CDF-5, the
#: NetCDF classic format, encoded without the NetCDF library: a point is small, and setting up
#: a NetCDF-4 (HDF5) file costs far more than storing its bytes. Points written in NetCDF-4
#: read the same (:func:`stickslip.netcdf.read_numeric_dataset`).
POINT_FORMAT = "CDF5"


def point_of(path) -> Point:
    """The point a file path names; ``ValueError`` naming the path if it names none."""
    point = Point.from_path(path)
    if point is None:
        raise ValueError(f"{path}: not a point path (<results>/points/<distribution>/<curve>/T<T'>.nc)")
    return point


def simulate_curve(points, paths, distribution, *, threads: int, code: str, writer: str) -> None:
    """Simulate points of one curve together and write each to its path with its checksum.

    Parameters
    ----------
    points : sequence of Point
        Points that differ in T' only.
    paths : sequence of str or Path
        Their files (``<results>/<point.path>``), in the same order.
    distribution : ForceDistribution
        The force distribution their ``distribution`` id names.
    threads : int
        Threads for the replicas (bit-identical to one thread).
    code : str
        The simulation's code digest, recorded in each checksum file.
    writer : str
        What wrote them, for the files' ``history``.

    Notes
    -----
    Each point's file holds what simulating it alone gives: every T' is
    integrated on its own over the replicas' shared forces, and the
    replica statistics are taken T' by T'.
    """
    curve = points[0]
    if any(point.curve != curve.curve for point in points):
        raise ValueError(f"simulate_curve: the points {[point.path for point in points]} are not one curve")
    start = time.perf_counter()
    dataset = simulate_dict(
        [point.T for point in points],
        mu=curve.mu,
        distribution=distribution,
        intervals=curve.intervals,
        burn_in=curve.burn_in,
        replicas=curve.replicas,
        seed=curve.seed,
        tau=curve.tau,
        fluctuating=curve.fluctuating,
        integrator=curve.integrator,
        threads=threads,
        stream=curve.stream,
    )
    elapsed = time.perf_counter() - start
    attrs = {**dataset["attrs"], **provenance.attributes()}
    # Integrated intervals per second, each T' counted: what planning's rates estimate.
    rate = len(points) * curve.replicas * (curve.intervals + curve.burn_in) / elapsed
    log.info("%s: %d T' in %.2f s, %.3g intervals per second", curve.curve, len(points), elapsed, rate)
    for index, path in enumerate(paths):
        write_numeric_dataset(_one_T(dataset, index, attrs), path, writer=writer, format=POINT_FORMAT)
        write_checksum(path, code)
        log.info("point %s: written", path)


def _one_T(dataset: dict, index: int, attrs: dict) -> dict:
    """The point at T' number ``index`` of ``dataset`` (simulate_dict's form), as simulating its T' alone gives it."""

    def sliced(variable):
        if variable["dims"][:1] != ("T",):
            return variable
        return {**variable, "data": variable["data"][index : index + 1]}

    return {
        "data_vars": {name: sliced(variable) for name, variable in dataset["data_vars"].items()},
        "coords": {name: sliced(variable) for name, variable in dataset["coords"].items()},
        "attrs": attrs,
    }


def simulate_batch(paths, specs: dict, tables, *, threads: int, code: str, record, writer: str) -> None:
    """Simulate the points of a batch, curve by curve, then write the batch's record.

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
    path_of = dict(zip(points, paths, strict=True))
    curves = by_curve(points)
    distributions = {}
    for n, members in enumerate(curves, 1):
        point = members[0]
        if point.distribution not in distributions:
            distributions[point.distribution] = make_distribution(specs[point.distribution], tables=tables)
        T_values = ", ".join(f"{member.T:g}" for member in members)
        log.info("curve %d of %d: T' = %s of %s, %d threads", n, len(curves), T_values, point.curve, threads)
        simulate_curve(
            members,
            [path_of[member] for member in members],
            distributions[point.distribution],
            threads=threads,
            code=code,
            writer=writer,
        )
    entries = [{"path": str(path), "sha256": recorded(path).sha256} for path in paths]
    write_text(json.dumps({"code": code, "points": entries}, indent=1) + "\n", Path(record))
