"""Reading the data file of an empirical force distribution, and checking it.

Samples (``.npy``, ``.nc``, ``.csv``, or one number per line) or a histogram
(``.csv`` or ``.nc``), each file refused with its name and the problem; the
family that tabulates them is :mod:`stickslip.forces.empirical`
(docs/guide/forces.md).
"""

from __future__ import annotations

import array
import csv
import hashlib
import itertools
import re
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from .families import config_text

__all__ = ["KINDS", "MAX_DEFAULT_BINS", "MIN_SAMPLES", "DataError", "check_names", "content_hash", "read_data"]

#: Fewest samples a data file may hold: ten quantile bins of ten samples each.
MIN_SAMPLES = 100

#: Most quantile bins by default (a spec may ask for up to n/10). The
#: tilted density's excess variance over the samples' shrinks with the bins
#: and grows with n (the last bin reaches further out): on Mueth variates
#: (:func:`stickslip.forces.distributions.example_samples`) it is +0.21 % at 10^3 bins for 10^4 samples (the
#: shipped file, whose variance itself has a 1.5 % standard error), but
#: +1.65 % for 10^6 samples and +2.8 % for 10^7; at 10^5 bins it is +0.004 %
#: and +0.011 %, below the 0.19 % and 0.05 % standard errors of those
#: samples' variance. More bins only draw more slowly (docs/guide/forces.md).
MAX_DEFAULT_BINS = 100_000

KINDS = ("samples", "histogram")


class DataError(ValueError):
    """A data file of an empirical distribution is missing, unreadable or unfit; the message names it."""


def content_hash(path: Path) -> str:
    """sha256 (hex) of a file's bytes, read in blocks (a data file may be large)."""
    with path.open("rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()


# The text readers take lines one by one, into an array of doubles: a file of
# 10^7 samples held as a list of lines and a list of floats takes gigabytes.


def _numbers_per_line(lines, fail) -> np.ndarray:
    values = array.array("d")
    for number, line in enumerate(lines, start=1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        try:
            values.append(float(line))
        except ValueError:
            fail(f"line {number}: {line[:40]!r} is not a number (one number per line expected)")
    return np.frombuffer(values, dtype=float)


def _numeric(cell) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _csv_rows(lines) -> tuple[list[str] | None, Iterator[list[str]]]:
    """(header or None, the other rows) of CSV lines, comment lines left out; a first row not all numbers is the header."""
    rows = (row for row in csv.reader(lines) if row and not row[0].lstrip().startswith("#"))
    first = next(rows, None)
    if first is None:
        return None, iter(())
    if all(_numeric(cell) for cell in first):
        return None, itertools.chain([first], rows)
    return [cell.strip() for cell in first], rows


def _csv_column(lines, column, fail) -> np.ndarray:
    header, rows = _csv_rows(lines)
    first = next(rows, None)
    width = len(header) if header is not None else (len(first) if first is not None else 0)
    if column is None:
        if width != 1:
            names = header if header is not None else list(range(width))
            fail(f"has {width} columns {names}: name one with 'column'")
        index = 0
    elif isinstance(column, int) and not isinstance(column, bool):
        if not 0 <= column < width:
            fail(f"column = {column}: there are {width} columns (0-based index)")
        index = column
    else:
        if header is None or column not in header:
            fail(f"column = {column!r}: no such column (header: {header})")
        index = header.index(column)
    values = array.array("d")
    rows = itertools.chain([first], rows) if first is not None else rows
    for number, row in enumerate(rows, start=2 if header is not None else 1):
        try:
            values.append(float(row[index]))
        except (IndexError, ValueError):
            fail(f"row {number}: {','.join(row)[:40]!r} has no number in column {column if column is not None else 0}")
    return np.frombuffer(values, dtype=float)


def _netcdf_variable(path: Path, variable, fail) -> np.ndarray:
    import xarray as xr

    with xr.open_dataset(path) as ds:
        names = list(ds.data_vars)
        if variable is None:
            if len(names) != 1:
                fail(f"has the variables {names}: name one with 'variable'")
            variable = names[0]
        if variable not in ds.variables:
            fail(f"variable = {variable!r}: no such variable (variables: {names})")
        return np.asarray(ds[variable].values, dtype=float).ravel()


def _read_samples(path: Path, column, variable, fail) -> np.ndarray:
    suffix = path.suffix.lower()
    if suffix == ".npy":
        loaded = np.load(path, allow_pickle=False)
        if loaded.ndim != 1:
            fail(f"holds an array of shape {loaded.shape}: one dimension expected")
        return loaded.astype(float)
    if suffix == ".nc":
        return _netcdf_variable(path, variable, fail)
    with path.open(newline="" if suffix == ".csv" else None) as lines:
        return _csv_column(lines, column, fail) if suffix == ".csv" else _numbers_per_line(lines, fail)


def _read_histogram(path: Path, fail) -> tuple[np.ndarray, np.ndarray]:
    suffix = path.suffix.lower()
    if suffix == ".nc":
        import xarray as xr

        with xr.open_dataset(path) as ds:
            missing = [name for name in ("edges", "counts") if name not in ds.variables]
            if missing:
                fail(f"a histogram file needs the variables edges and counts; missing {missing}")
            return np.asarray(ds["edges"].values, dtype=float), np.asarray(ds["counts"].values, dtype=float)
    if suffix != ".csv":
        fail("a histogram is read from .csv (columns low, high, count) or .nc (variables edges, counts)")
    text = path.read_text().splitlines()
    header, _rows = _csv_rows(text)
    if header is None or not {"low", "high", "count"} <= set(header):
        fail(f"a histogram .csv needs a header with the columns low, high, count; got {header}")
    columns = {name: _csv_column(text, name, fail) for name in ("low", "high", "count")}
    low, high, counts = columns["low"], columns["high"], columns["count"]
    if low.size == 0:
        fail("holds no bins")
    for name, values in columns.items():
        if not np.isfinite(values).all():
            fail(f"column {name} holds NaN or inf (row {int(np.flatnonzero(~np.isfinite(values))[0]) + 2})")
    gaps = np.flatnonzero(low[1:] != high[:-1])
    if gaps.size:
        i = int(gaps[0])
        fail(
            f"bins are not contiguous: row {i + 3} starts at low = {low[i + 1]:g}, the previous bin ends at high = {high[i]:g}"
        )
    return np.append(low, high[-1]), counts


def _check_samples(samples: np.ndarray, fail) -> None:
    bad = np.flatnonzero(~np.isfinite(samples))
    if bad.size:
        fail(f"holds {bad.size} NaN or inf forces (the first is value {int(bad[0]) + 1}, {float(samples[bad[0]])!r})")
    if samples.size < MIN_SAMPLES:
        fail(f"holds {samples.size} samples; at least {MIN_SAMPLES} are needed")
    negative = np.flatnonzero(samples < 0)
    if negative.size:
        fail(
            f"holds {negative.size} negative forces (the first is value {int(negative[0]) + 1}, {samples[negative[0]]:g}); forces are >= 0"
        )
    if samples.min() == samples.max():
        fail(f"all {samples.size} samples equal {samples[0]:g}: there is no distribution to build")


def _check_histogram(edges: np.ndarray, counts: np.ndarray, fail) -> None:
    if edges.ndim != 1 or counts.ndim != 1 or edges.size != counts.size + 1 or counts.size < 1:
        fail(f"needs K + 1 edges and K counts, got {edges.size} edges and {counts.size} counts")
    if not np.isfinite(edges).all():
        fail("holds NaN or inf bin edges")
    if not np.isfinite(counts).all():
        fail("holds NaN or inf counts")
    steps = np.flatnonzero(np.diff(edges) <= 0)
    if steps.size:
        i = int(steps[0])
        fail(f"bin edges are not increasing: edge {i + 2} ({edges[i + 1]:g}) <= edge {i + 1} ({edges[i]:g})")
    if edges[0] < 0:
        fail(f"the first bin edge is {edges[0]:g}; forces are >= 0")
    negative = np.flatnonzero(counts < 0)
    if negative.size:
        fail(f"holds negative counts (bin {int(negative[0]) + 1}: {counts[negative[0]]:g})")
    if not counts.sum() > 0:
        fail("all counts are 0")


def _default_bins(n: int) -> int:
    # The finest allowed: coarser quantile bins flatten the upper tail's last
    # bin and inflate the variance (measured on the example file: 0.667 with
    # 100 bins, 0.632 with 1000, against 0.631 for its samples); but not past
    # the bins where that excess is below the data's own error (MAX_DEFAULT_BINS).
    return min(n // 10, MAX_DEFAULT_BINS)


def read_data(spec: dict, key: str) -> tuple[dict, np.ndarray | tuple[np.ndarray, np.ndarray]]:
    """Read and check the data file of an empirical spec.

    Parameters
    ----------
    spec : dict
        ``file`` (path, relative to the working directory), and optionally
        ``kind``, ``column``, ``variable``, ``bins``, ``sha256``.
    key : str
        Config path of the spec, the prefix of error messages.

    Returns
    -------
    params : dict
        The canonical parameters but the table: ``kind``, ``sha256``,
        ``column`` or ``variable`` if given, ``bins`` (samples).
    data : ndarray, shape (n,), or tuple of ndarray, shapes (K + 1,) and (K,)
        The samples, or the histogram's edges and counts.

    Raises
    ------
    DataError
        Naming the file and the problem: missing or unreadable, a value
        that is not a number, too few samples, NaN, inf or negative forces,
        all samples equal, histogram edges not increasing, negative counts,
        or a content that does not match a pinned ``sha256``.
    """
    file = spec["file"]
    if not isinstance(file, str) or not file:
        raise ValueError(f"{key}.file = {config_text(file)}: must be the path of a data file")
    path = Path(file)
    where = f"{key}.file = {file!r}"

    def fail(problem):
        raise DataError(f"{where}: {problem}")

    kind = spec.get("kind", "samples")
    if kind not in KINDS:
        raise ValueError(f"{key}.kind = {config_text(kind)}: choose one of {', '.join(KINDS)}")
    column, variable, bins = spec.get("column"), spec.get("variable"), spec.get("bins")
    if kind == "histogram" and (column is not None or variable is not None or bins is not None):
        raise ValueError(f"{key}: column, variable and bins apply to kind: samples only")
    if (column is not None and not isinstance(column, (str, int))) or isinstance(column, bool):
        raise ValueError(f"{key}.column = {config_text(column)}: must be a header name or a 0-based index")
    if variable is not None and not isinstance(variable, str):
        raise ValueError(f"{key}.variable = {config_text(variable)}: must be a variable name")
    check_names(spec, key)
    if not path.is_file():
        fail("no such file" if not path.exists() else "not a file")
    try:
        digest = content_hash(path)
        if kind == "samples":
            samples = _read_samples(path, column, variable, fail)
        else:
            edges, counts = _read_histogram(path, fail)
    except DataError:
        raise
    except (OSError, UnicodeDecodeError, ValueError) as error:
        fail(f"cannot be read: {error}")
    pinned = spec.get("sha256")
    if pinned is not None and pinned != digest:
        fail(f"its content has sha256 {digest}, not the {pinned} the spec pins")
    params = {"kind": kind, "sha256": digest}
    if kind == "samples":
        _check_samples(samples, fail)
        if bins is None:
            bins = _default_bins(samples.size)
        elif isinstance(bins, bool) or not isinstance(bins, int) or not 1 <= bins <= samples.size // 10:
            raise ValueError(
                f"{key}.bins = {config_text(bins)}: must be an integer in [1, {samples.size // 10}] "
                f"(at least ten of the file's {samples.size} samples a bin)"
            )
        for name, value in (("column", column), ("variable", variable)):
            if value is not None:
                params[name] = value
        params["bins"] = bins
        return params, samples
    _check_histogram(edges, counts, fail)
    return params, (edges, counts)


#: What a column or variable name may not hold: it is copied into the
#: pipeline's records (rule parameters, Snakemake's report), where a ``<``
#: could open markup and a line break start a new line.
UNSAFE_NAME = re.compile(r"[<>\x00-\x1f\x7f-\x9f\u2028\u2029]")


def check_names(spec: dict, key: str) -> None:
    """Refuse a ``column`` or ``variable`` name holding what :data:`UNSAFE_NAME` matches."""
    for name in ("column", "variable"):
        value = spec.get(name)
        if isinstance(value, str) and UNSAFE_NAME.search(value):
            raise ValueError(
                f"{key}.{name} = {value!r}: a {name} name may not hold <, > or control characters (line breaks "
                "among them): it is copied into the pipeline's records and reports; rename it in the file"
            )
