"""Checksums of the simulated points, so that a damaged point is found and re-simulated.

A point file (``results/points/.../T<T'>.nc``) is the expensive, cached part
of every run. Each is written with a checksum beside it, ``T<T'>.nc.sha256``
(the ``sha256sum`` format, so ``sha256sum -c`` checks it too, plus its size
in bytes and the code digest of what simulated it on comment lines). Where
the pipeline plans a run, it compares the sizes (a stat per point: a
truncated file is found before any job) and the code digests (a point that
older simulation code wrote is simulated again: :func:`to_simulate`); where
it reads points, it compares the sha256. ``stickslip verify`` does both for a
whole results folder and, with ``--remove``, deletes damaged points so that
the next run re-simulates them.

A checksum proves that a file is the one written, not that it is the point
its name says: a point moved or copied to another point's name, its checksum
recomputed, passes. Where the sha256 is compared, so are the parameters the
point recorded (its T' and mu, its attributes) with those its path names.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..storage import write_text

#: What a damaged point's error tells the user to do.
REMEDY = "remove it (stickslip verify --remove results, or delete the file) and rerun: Snakemake re-simulates it"


class CorruptPoint(ValueError):
    """A point file that does not match the checksum recorded when it was written."""


def checksum_path(point) -> Path:
    """The checksum file of a point: its path with ``.sha256`` appended."""
    return Path(f"{point}.sha256")


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def write_checksum(point, code: str | None = None) -> Path:
    """Record the sha256 and size of a finished point file beside it; returns the checksum file.

    Parameters
    ----------
    point : str or Path
        The point file, written and closed.
    code : str, optional
        The code digest of what simulated it
        (:func:`stickslip.code_digests.code_digest` of the simulate script): a
        point whose recorded digest is not the current one is stale.
    """
    point = Path(point)
    target = checksum_path(point)
    code_line = "" if code is None else f"# code {code}\n"
    write_text(f"# bytes {point.stat().st_size}\n{code_line}{_sha256(point)}  {point.name}\n", target)
    return target


@dataclass(frozen=True)
class Recorded:
    """The checksum recorded for a point: its sha256 (hex), size (bytes) and producer's code digest (or None)."""

    sha256: str
    size: int
    code: str | None = None


def recorded(point) -> Recorded:
    """Read a point's checksum file; ``CorruptPoint`` if it is missing or unreadable."""
    target = checksum_path(point)
    try:
        text = target.read_text()
    except OSError as error:
        raise CorruptPoint(f"{point}: its checksum file {target} is missing or damaged ({error}); {REMEDY}") from error
    return _parse_record(point, text)


def content_damage(path, remedy: str) -> str | None:
    """How a file differs from the size and sha256 its checksum file records (:func:`write_checksum`), or None.

    For any file written with a checksum beside it, not only points: the
    bytes are read and hashed, never opened as NetCDF, so a damaged file
    cannot upset the NetCDF library of the process.

    Parameters
    ----------
    path : str or Path
        The file; its checksum file must exist (:func:`checksum_path`).
    remedy : str
        What the message tells the user to do, after the problem.
    """
    path = Path(path)
    try:
        expected = _parse_record(path, checksum_path(path).read_text(), remedy)
    except (OSError, UnicodeDecodeError) as error:
        return f"{path}: its checksum file {checksum_path(path)} cannot be read ({error}); {remedy}"
    except CorruptPoint as error:
        return str(error)
    try:
        size = path.stat().st_size
    except OSError as error:
        return f"{path}: cannot be read ({error})"
    problem = _size_problem(path, size, expected, remedy)
    if problem is None and _sha256(path) != expected.sha256:
        problem = f"{path}: its content differs from what was written (sha256 mismatch); {remedy}"
    return problem


def _parse_record(point, text: str, remedy: str = REMEDY) -> Recorded:
    """The record in the text of a point's checksum file; ``CorruptPoint`` if it is damaged."""
    target = f"{point}.sha256"
    try:
        lines = text.splitlines()
        comments = dict(line[2:].split(" ", 1) for line in lines if line.startswith("# "))
        (sum_line,) = [line for line in lines if not line.startswith("#")]
        size = int(comments["bytes"])
        sha256, name = sum_line.split("  ", 1)
    except (ValueError, KeyError) as error:
        raise CorruptPoint(f"{point}: its checksum file {target} is missing or damaged ({error}); {remedy}") from error
    if name != os.path.basename(point) or len(sha256) != 64:
        raise CorruptPoint(f"{point}: its checksum file {target} names another file or is damaged; {remedy}")
    return Recorded(sha256, size, comments.get("code"))


def damage(point, *, full: bool = True) -> str | None:
    """What is wrong with a point file, or None if it matches its checksum (and, in full, its name).

    Parameters
    ----------
    point : str or Path
        The point file.
    full : bool
        Compare the sha256 (reads the file) and the recorded parameters with
        those its path names (:func:`misnamed`); otherwise only the size
        (one stat).
    """
    point = Path(point)
    return _damage(point, (lambda: _recorded_parameters(point)) if full else None)


def _damage(point: Path, read_parameters) -> str | None:
    """:func:`damage`, in full with the recorded parameters from ``read_parameters()``, or the size only with None."""
    try:
        expected = recorded(point)
    except CorruptPoint as error:
        return str(error)
    problem = _size_damage(point, expected)
    if problem is not None or read_parameters is None:
        return problem
    if _sha256(point) != expected.sha256:
        return f"{point}: its content differs from what was written (sha256 mismatch); {REMEDY}"
    return _misnamed(point, read_parameters)


def _size_damage(point: Path, expected: Recorded) -> str | None:
    """How a point file's size differs from the recorded one, or None."""
    try:
        size = point.stat().st_size
    except OSError as error:
        return f"{point}: cannot be read ({error})"
    return _size_problem(point, size, expected)


def _size_problem(point, size: int, expected: Recorded, remedy: str = REMEDY) -> str | None:
    if size != expected.size:
        return f"{point}: {size} bytes, but {expected.size} were written (truncated or overwritten); {remedy}"
    return None


@functools.lru_cache(maxsize=64)
def _distribution_id(spec_json: str, results: str) -> str:
    """The distribution id of a point's recorded spec; a compact spec's table is read from ``results/tables``."""
    from ..forces.distributions import make_distribution
    from ..forces.tables import read_tables, table_path
    from ..simulation.grid import distribution_id

    spec = json.loads(spec_json)
    stored = table_path(spec, results) if isinstance(spec, dict) else None
    tables = None if stored is None else read_tables([stored])
    return distribution_id(make_distribution(spec, tables=tables))


def _recorded_parameters(point: Path) -> dict:
    """The parameters a point file recorded, on the fields of :class:`stickslip.simulation.grid.Point`."""
    import netCDF4

    with netCDF4.Dataset(point) as nc:
        return _parameters(point, {name: nc.getncattr(name) for name in nc.ncattrs()}, nc["T"][:], nc["mu"][...])


def _parameters(point: Path, attrs: dict, T, mu) -> dict:
    """The parameters of a point's global attributes, its T' values and its mu (as :func:`_recorded_parameters`)."""
    T = [float(value) for value in np.ravel(T)]
    mu = float(mu)
    return {
        # A point is <results>/points/<distribution>/<curve>/T<T'>.nc: its tables are in <results>/tables.
        "distribution": _distribution_id(attrs["distribution"], str(point.parents[3])),
        "fluctuating": str(attrs["fluctuating_force"]),
        "integrator": str(attrs["integrator"]),
        "tau": float(attrs["tau"]),
        "mu": mu,
        "intervals": int(attrs["intervals"]),
        "burn_in": int(attrs["burn_in"]),
        "replicas": int(attrs["replicas"]),
        "seed": int(attrs["seed"]),
        "T": T[0] if len(T) == 1 else T,
        # As on the points: written only for a stream other than 1 (forces.UNMARKED_STREAM).
        "stream": int(attrs.get("force_stream", 1)),
    }


def misnamed(point) -> str | None:
    """How a point file's recorded parameters differ from those its path names, or None if they agree.

    A file whose path names no point (``.../points/<distribution>/<curve>/T<T'>.nc``)
    is not checked.
    """
    return _misnamed(Path(point), lambda: _recorded_parameters(Path(point)))


def _misnamed(point: Path, read_parameters) -> str | None:
    """:func:`misnamed`, with the point's recorded parameters from ``read_parameters()``."""
    from ..simulation.grid import Point, point_fields

    named = Point.from_path(point)
    if named is None:
        return None
    try:
        found = read_parameters()
    except (OSError, AttributeError, RuntimeError, KeyError, IndexError, TypeError, ValueError) as error:
        return f"{point}: its parameters cannot be read ({type(error).__name__}: {error}); {REMEDY}"
    differ = [
        f"{name} = {found[name]!r} where its name says {value!r}"
        for name, value in point_fields(named).items()
        if found[name] != value
    ]
    if not differ:
        return None
    return f"{point}: it holds another point ({', '.join(differ)}: a point moved or copied to this name); {REMEDY}"


def verify_point(point) -> None:
    """Raise ``CorruptPoint`` naming the file and the remedy unless the point matches its checksum and its name."""
    problem = damage(point, full=True)
    if problem is not None:
        raise CorruptPoint(problem)


def to_simulate(points, code: str) -> list[Path]:
    """Before a run: the points still to simulate, after the size check of every existing one.

    A point is to simulate when its file or its checksum file is missing (a
    write that never finished), or when its checksum file records another
    code digest than ``code`` (older simulation code wrote it, or it predates
    the record). Its own files tell, so this holds without Snakemake's
    metadata.

    Parameters
    ----------
    points : iterable of str or Path
        The point files of the call.
    code : str
        The code digest of the simulation as it is now.

    Raises
    ------
    CorruptPoint
        Listing every existing point whose size is not the recorded one: a
        damaged point is named before any job, for the user to remove.
    """
    return point_states(points, code)[0]


def point_states(points, code: str) -> tuple[list[Path], dict[str, str]]:
    """:func:`to_simulate`, and the recorded sha256 of each of the other points (path as given -> hex digest)."""
    problems, missing, finished = [], [], {}
    # One stat and one read per point, on strings: planning a scan of 10^4 points does this for each.
    for point in map(str, points):
        try:
            size = os.stat(point).st_size
            with open(f"{point}.sha256", "rb") as handle:
                text = handle.read().decode()
        except FileNotFoundError:
            missing.append(Path(point))
            continue
        except (OSError, UnicodeDecodeError) as error:
            problems.append(f"{point}: cannot be read ({error})")
            continue
        try:
            expected = _parse_record(point, text)
        except CorruptPoint as error:
            problems.append(str(error))
            continue
        problem = _size_problem(point, size, expected)
        if problem is not None:
            problems.append(problem)
        elif expected.code != code:
            missing.append(Path(point))
        else:
            finished[point] = expected.sha256
    if problems:
        shown = "\n  ".join(problems[:10])
        more = f"\n  ... and {len(problems) - 10} more" if len(problems) > 10 else ""
        raise CorruptPoint(f"{len(problems)} damaged point file(s):\n  {shown}{more}")
    return missing, finished


#: The attribute of a run dataset that records which points, as which bytes, it was made from (:func:`points_digest`).
POINTS_ATTRIBUTE = "points_sha256"


def _points_text(recorded_sha256: dict) -> str:
    return "".join(f"{sha256}  {point}\n" for point, sha256 in recorded_sha256.items())


def points_digest(points) -> str:
    """sha256 of the points' paths and recorded checksums, in order: what a dataset made of them records."""
    text = _points_text({str(point): recorded(point).sha256 for point in points})
    return hashlib.sha256(text.encode()).hexdigest()


def _dataset_points_digest(dataset: Path) -> str | None:
    """The :data:`POINTS_ATTRIBUTE` of a run dataset, or None (no dataset, an older one, unreadable)."""
    if not dataset.exists():
        return None
    try:
        import netCDF4

        with netCDF4.Dataset(dataset) as nc:
            return str(nc.getncattr(POINTS_ATTRIBUTE)) if POINTS_ATTRIBUTE in nc.ncattrs() else None
    except (OSError, RuntimeError, ValueError):
        return None


def write_points_record(finished: dict, record, dataset, *, pending: bool = False) -> bool:
    """List a run's finished points and their checksums in ``record``, dated so that its dataset reruns when it must.

    A run's dataset waits for this one file instead of each of its finished
    points (Snakemake then checks one file, not one per point, as it plans).
    It holds each point's path and recorded sha256, so it changes exactly
    when the set of finished points or the bytes of one of them do, never
    with a point's modification time: a point dated in the future (a copy
    that kept times, a clock ahead) changes nothing. When it changes, it is
    dated now, so that the dataset reruns (a dataset dated in the future is
    dated back: :func:`redate_future`), unless the dataset was made of
    exactly these points (its :data:`POINTS_ATTRIBUTE`; the call that
    simulated the last of them made it), then no later than the dataset. An
    unchanged record keeps its time, unless that is in the future: then now.
    A record whose bytes are not what this function writes (damaged, not
    UTF-8) is rewritten.

    Parameters
    ----------
    finished : dict
        Point file -> its recorded sha256, for the points that exist and are
        up to date (no batch of the call simulates them), in grid order
        (:func:`point_states`).
    record : str or Path
        The file to write (``results/<run>/points.txt``).
    dataset : str or Path
        The run's dataset (``results/<run>/dataset.nc``).
    pending : bool
        Whether a batch of this call simulates other points of the run (its
        dataset reruns anyway).

    Returns
    -------
    bool
        Whether the record exists now (there were points to list).
    """
    record, dataset = Path(record), Path(dataset)
    if not finished:
        record.unlink(missing_ok=True)
        return False
    data = _points_text({str(point): sha256 for point, sha256 in finished.items()}).encode()
    now = time.time_ns()
    try:
        unchanged = record.read_bytes() == data
    except OSError:
        unchanged = False
    if unchanged:
        if record.stat().st_mtime_ns > now:
            os.utime(record, ns=(now, now))
        return True
    write_text(data.decode(), record)
    if not pending and _dataset_points_digest(dataset) == hashlib.sha256(data).hexdigest():
        made = min(dataset.stat().st_mtime_ns, now)
        os.utime(record, ns=(made, made))
    else:
        redate_future(dataset)  # else a dataset dated ahead would look newer than the record
    return True


def redate_future(path, now_ns: int | None = None) -> bool:
    """Date a file that is dated in the future a second before now; whether it was.

    For a product that this call makes again (its run has points to
    simulate): Snakemake reruns a job whose inputs are newer than its
    outputs, which no input written now is when an output is dated ahead
    (copied with its times from a machine whose clock was ahead).
    """
    now_ns = time.time_ns() if now_ns is None else now_ns
    try:
        if os.stat(path).st_mtime_ns <= now_ns:
            return False
    except FileNotFoundError:
        return False
    os.utime(path, ns=(now_ns - 1_000_000_000, now_ns - 1_000_000_000))
    return True


def read_verified_point(point):
    """The point's dataset, once it matches its checksum and its name (:func:`verify_point`); the file read once.

    Raises
    ------
    CorruptPoint
        Naming the file and the remedy, as :func:`verify_point`.
    """
    from ..netcdf import dataset_from_parts

    return dataset_from_parts(read_verified_parts(point))


def read_verified_parts(point) -> dict:
    """:func:`read_verified_point` without building the dataset: its variables and attributes as plain arrays.

    What a run's dataset is made of (:func:`stickslip.products.datasets.combine_points`):
    the file's bytes are read once, then their size, sha256 and recorded
    parameters checked, as :func:`verify_point` checks them.

    Returns
    -------
    dict
        :func:`stickslip.netcdf.read_numeric_parts`'s form.

    Raises
    ------
    CorruptPoint
        Naming the file and the remedy, as :func:`verify_point`.
    """
    from ..netcdf import read_numeric_parts

    point = Path(point)
    try:
        expected = recorded(point)
        content = point.read_bytes()
    except CorruptPoint:
        raise
    except OSError as error:
        raise CorruptPoint(f"{point}: cannot be read ({error})") from error
    problem = _size_problem(point, len(content), expected)
    if problem is None and hashlib.sha256(content).hexdigest() != expected.sha256:
        problem = f"{point}: its content differs from what was written (sha256 mismatch); {REMEDY}"
    read = []

    def read_parameters():
        # The name check decodes the whole point: its values are what is returned.
        read.append(read_numeric_parts(point, content))
        coords = read[0]["coords"]
        return _parameters(point, read[0]["attrs"], coords["T"]["data"], coords["mu"]["data"])

    if problem is None:
        problem = _misnamed(point, read_parameters)
    if problem is not None:
        raise CorruptPoint(problem)
    # A file whose path names no point is not name-checked (misnamed), so not decoded yet.
    return read[0] if read else read_numeric_parts(point, content)


def is_point_path(path, results) -> bool:
    """Whether ``path`` is where a point of this project lives: ``results/points/<distribution>/<curve>/T<T'>.nc``."""
    from ..simulation.grid import Point

    try:
        relative = Path(path).relative_to(results)
    except ValueError:
        return False
    return len(relative.parts) == 4 and relative.parts[0] == "points" and Point.from_path(path) is not None


def not_points(results) -> list[Path]:
    """The files under ``results/points`` whose path is no point's (:func:`is_point_path`), nor a point's checksum file.

    Nothing of the pipeline's: someone else's, left where the points are.
    :func:`scan` does not look at them, and ``stickslip verify --remove``
    never removes them.
    """
    found = []
    for path in sorted(Path(results, "points").rglob("*")):
        if path.is_dir() or path.name.startswith("."):  # a write under way (stickslip.storage.atomic_path)
            continue
        point = path.with_suffix("") if path.suffix == ".sha256" else path
        if not is_point_path(point, results):
            found.append(path)
    return found


def missing_points(results) -> list[tuple[str, Path]]:
    """Each run's points whose file or checksum file is missing: (run name, point file), in grid order.

    A run is a folder ``<results>/<run>`` with its resolved configuration
    (``config.yaml``, written by every run); its grid names its points. A
    ``config.yaml`` that is not a run's resolved configuration is passed over.
    """
    import yaml

    from ..forces.tables import read_tables, table_path
    from ..simulation.grid import RunGrid

    found = []
    for resolved in sorted(Path(results).glob("*/config.yaml")):
        try:
            config = yaml.safe_load(resolved.read_text())
            specs = config["grid"]["distribution"]
            stored = [table_path(spec, results) for spec in specs.values() if isinstance(spec, dict)]
            grid = RunGrid(config, key=str(resolved), tables=read_tables(path for path in stored if path is not None))
        except (OSError, yaml.YAMLError, KeyError, TypeError, AttributeError, ValueError):
            continue  # not a run's resolved configuration (or its tables are gone): no points to list
        for point in grid.points():
            path = Path(results, point.path)
            if not (path.exists() and checksum_path(path).exists()):
                found.append((resolved.parent.name, path))
    return found


def scan(results) -> list[tuple[Path, str]]:
    """Every point file under ``results/points`` that fails :func:`damage` (checksum and name), with what is wrong.

    Only files at a point's path (:func:`is_point_path`): any other is not
    a point, whatever it holds (:func:`not_points`).
    """
    found = []
    for point in sorted(Path(results, "points").rglob("*.nc")):
        if point.name.startswith(".") or not is_point_path(point, results):
            continue
        problem = damage(point, full=True)
        if problem is not None:
            found.append((point, problem))
    return found
