"""Empirical force distributions: a density built from a user's data file.

It is one object, the family ``empirical`` (:class:`Empirical`): reading
its data file, checking it and tabulating the density are the steps of
one spec's parse, and two hashes, of the file's content and of the table,
tie the family's records to that file.

The family ``empirical`` reads measured or simulated (DEM) contact forces, in
any unit (the unit-mean normalisation divides it out; ``as-written`` takes the
numbers as P' themselves), from one of:

raw samples (``kind: samples``, the default)
    ``.npy``: a 1-D array; ``.nc``: a variable (``variable``, needed when the
    file has more than one); ``.csv``: a column (``column``, a header name or
    a 0-based index, needed when there is more than one; a first row that is
    not all numbers is the header); any other name: one number per line,
    blank lines and lines starting with ``#`` skipped.
a histogram (``kind: histogram``)
    ``.csv`` with the columns ``low``, ``high``, ``count`` (one row per bin,
    bins contiguous: each ``low`` is the previous ``high``); ``.nc`` with the
    variables ``edges`` (K + 1) and ``counts`` (K).

The density is piecewise linear on bins (a straight segment on each bin,
discontinuous between bins), and it is sampled exactly by inverting its
piecewise-quadratic cdf:

- samples: ``bins`` quantile bins (default n/10 up to
  :data:`MAX_DEFAULT_BINS`; at most n/10, at least ten samples a bin),
  each holding 1/bins of the probability, with edges at the sample
  quantiles 0, 1/bins, ..., 1 (numpy's linear quantile). On each bin the density is tilted so that its mean is the mean of the
  samples in the bin (the tilt clipped where the density would become
  negative), so the law keeps the data's mean and variance closely; a flat
  density on few bins would not (its last bin spreads the upper tail
  uniformly up to the largest sample). The support is [smallest sample,
  largest sample]: no force below or above what was measured, so a data set
  with a cut-off keeps its yield stress. Repeated values would make a bin of
  zero width: their probability goes to the bin below them (for the
  smallest value, the bin above);
- histogram: piecewise constant, count / (total count x width) on each bin;
  empty bins at either end are dropped, empty bins inside are gaps of zero
  density.

A spec names the data by file, ``{family: empirical, file: PATH, kind,
column | variable, bins, sha256}``; ``sha256``, if given, pins the file's
content (a different file is refused). The canonical spec
(:attr:`stickslip.forces.distributions.ForceDistribution.spec`) replaces the file by its
content: the sha256 of its bytes and the density's table (``edges``,
``masses`` and ``slopes``), so that products rebuild the law without the file, a point's
name and random stream depend on the content and not on the file's name, and
editing the file makes a new distribution. The table can be large (three
numbers a bin), so what the pipeline carries about (rule parameters, stamps,
the attributes of points and datasets) is the compact spec
(:attr:`stickslip.forces.distributions.ForceDistribution.compact_spec`): the table replaced
by ``table``, its sha256 (:func:`table_sha256`), the table itself stored once
(:mod:`stickslip.forces.tables`). A spec with ``table`` and the three arrays is
checked against that sha256.

The readers of the five file layouts and their checks, each naming the file
and the problem, are here, with the family they feed.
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

from .families import Family, config_text

__all__ = ["MIN_SAMPLES", "Empirical", "table_from_histogram", "table_from_samples"]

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

#: The parameters that make the table of a density, stored apart (:meth:`Empirical.table`).
TABLE_KEYS = ("edges", "masses", "slopes")

KINDS = ("samples", "histogram")

#: Hex digits of the content hash in file names (64 bits: no collision in practice).
_ID_HASH_DIGITS = 16

_ID_SAFE = re.compile(r"[A-Za-z0-9.+\-]+")


class DataError(ValueError):
    """A data file of an empirical distribution is missing, unreadable or unfit; the message names it."""


# ---------------------------------------------------------------------------
# Tables
# ---------------------------------------------------------------------------


def table_from_samples(samples: np.ndarray, bins: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(edges, masses, slopes) of the piecewise-linear density on ``bins`` quantile bins.

    Parameters
    ----------
    samples : ndarray, shape (n,)
        Forces, finite and >= 0, not all equal.
    bins : int
        Quantile bins, >= 1.

    Returns
    -------
    edges : ndarray, shape (K + 1,)
        Strictly increasing bin edges, K <= bins (fewer where repeated values
        made bins of zero width).
    masses : ndarray, shape (K,)
        Probability of each bin, summing to 1.
    slopes : ndarray, shape (K,)
        Tilt s of the density in each bin, in [-1, 1]: on bin i, of width w,
        p(y) = masses[i]/w (1 + s (2 (y - edges[i])/w - 1)). Chosen so that
        the bin's mean is the mean of the samples in it, clipped to [-1, 1]
        where that would make the density negative.
    """
    samples = np.sort(np.asarray(samples, dtype=float))
    levels = np.linspace(0.0, 1.0, bins + 1)
    knots = np.quantile(samples, levels)
    # Repeated quantiles: keep the last (highest) level at each value, so the
    # tied probability goes to the bin below it.
    edges, first_in_reversed = np.unique(knots[::-1], return_index=True)
    cumulative = levels[::-1][first_in_reversed]
    cumulative[0] = 0.0  # ties at the smallest value go to the bin above it
    masses = np.diff(cumulative)
    # The samples of each bin (the top edge belongs to the last bin).
    index = np.clip(np.searchsorted(edges, samples, side="right") - 1, 0, masses.size - 1)
    counts = np.bincount(index, minlength=masses.size)
    sums = np.bincount(index, weights=samples, minlength=masses.size)
    widths = np.diff(edges)
    middles = 0.5 * (edges[:-1] + edges[1:])
    with np.errstate(invalid="ignore", divide="ignore"):
        # mean of the tilted density on a bin = middle + s w / 6
        slopes = np.where(counts > 0, 6.0 * (sums / np.maximum(counts, 1) - middles) / widths, 0.0)
    return edges, masses, np.clip(slopes, -1.0, 1.0)


def table_from_histogram(edges, counts) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(edges, masses, slopes) of a histogram's piecewise-constant density (slopes 0), empty end bins dropped."""
    edges = np.asarray(edges, dtype=float)
    counts = np.asarray(counts, dtype=float)
    filled = np.flatnonzero(counts > 0)
    first, last = filled[0], filled[-1]
    counts = counts[first : last + 1]
    return edges[first : last + 2], counts / counts.sum(), np.zeros(counts.size)


def table_sha256(edges, masses, slopes) -> str:
    """sha256 (hex) of a table: its edges, masses and slopes as little-endian float64, one after the other."""
    digest = hashlib.sha256()
    for values in (edges, masses, slopes):
        digest.update(np.ascontiguousarray(values, dtype="<f8").tobytes())
    return digest.hexdigest()


def _check_table(
    edges, masses, slopes, where: str, normalise: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A table given in a spec (a product's canonical spec), checked like data; masses rescaled to sum 1 if ``normalise``."""
    try:
        edges = np.asarray(edges, dtype=float)
        masses = np.asarray(masses, dtype=float)
        slopes = np.zeros(masses.shape) if slopes is None else np.asarray(slopes, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: edges, masses and slopes must be lists of numbers") from None
    if (
        edges.ndim != 1
        or masses.ndim != 1
        or edges.size != masses.size + 1
        or masses.size < 1
        or slopes.shape != masses.shape
    ):
        raise ValueError(
            f"{where}: needs K + 1 edges, K masses and K slopes, got {edges.size}, {masses.size} and {slopes.size}"
        )
    if not (np.isfinite(edges).all() and np.isfinite(masses).all() and np.isfinite(slopes).all()):
        raise ValueError(f"{where}: edges, masses and slopes must be finite")
    if edges[0] < 0 or not (np.diff(edges) > 0).all():
        raise ValueError(f"{where}: edges must be >= 0 and strictly increasing")
    if (masses < 0).any() or masses[0] <= 0 or masses[-1] <= 0:
        raise ValueError(f"{where}: masses must be >= 0, the first and the last > 0")
    if (np.abs(slopes) > 1).any():
        raise ValueError(f"{where}: slopes must be in [-1, 1] (the density would be negative)")
    return edges, masses / masses.sum() if normalise else masses, slopes


# ---------------------------------------------------------------------------
# Reading data files
# ---------------------------------------------------------------------------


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


def read_table(spec: dict, key: str) -> dict:
    """Read, check and tabulate the data file of an empirical spec.

    Parameters
    ----------
    spec : dict
        ``file`` (path, relative to the working directory), and optionally
        ``kind``, ``column``, ``variable``, ``bins``, ``sha256``.
    key : str
        Config path of the spec, the prefix of error messages.

    Returns
    -------
    dict
        The canonical parameters: ``kind``, ``sha256``, ``column`` or
        ``variable`` if given, ``bins`` (samples), ``edges``, ``masses``.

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
    _check_names(spec, key)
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
        edges, masses, slopes = table_from_samples(samples, bins)
    else:
        _check_histogram(edges, counts, fail)
        edges, masses, slopes = table_from_histogram(edges, counts)
    return params | _table_params(edges, masses, slopes)


#: What a column or variable name may not hold: it is copied into the
#: pipeline's records (rule parameters, Snakemake's report), where a ``<``
#: could open markup and a line break start a new line.
_UNSAFE_NAME = re.compile(r"[<>\x00-\x1f\x7f-\x9f\u2028\u2029]")


def _check_names(spec: dict, key: str) -> None:
    for name in ("column", "variable"):
        value = spec.get(name)
        if isinstance(value, str) and _UNSAFE_NAME.search(value):
            raise ValueError(
                f"{key}.{name} = {value!r}: a {name} name may not hold <, > or control characters (line breaks "
                "among them): it is copied into the pipeline's records and reports; rename it in the file"
            )


def _check_origin(spec: dict, key: str) -> None:
    """What a table's spec says of its data file (kind, sha256, bins), checked as :func:`read_table` makes it.

    They name the law's points and go into its records, as given.
    """
    kind, digest, bins = spec.get("kind"), spec.get("sha256"), spec.get("bins")
    if kind is not None and kind not in KINDS:
        raise ValueError(f"{key}.kind = {config_text(kind)}: choose one of {', '.join(KINDS)}")
    if digest is not None and not (isinstance(digest, str) and re.fullmatch(r"[0-9a-f]{64}", digest)):
        raise ValueError(f"{key}.sha256 = {config_text(digest)}: must be a sha256, 64 lowercase hex digits")
    if bins is not None and (isinstance(bins, bool) or not isinstance(bins, int) or bins < 1):
        raise ValueError(f"{key}.bins = {config_text(bins)}: must be an integer >= 1")


def _table_params(edges, masses, slopes) -> dict:
    return {
        "edges": [float(e) for e in edges],
        "masses": [float(m) for m in masses],
        "slopes": [float(t) for t in slopes],
    }


# ---------------------------------------------------------------------------
# The family
# ---------------------------------------------------------------------------


class Empirical(Family):
    """Piecewise-linear density on bins [edges[i], edges[i+1]]: probabilities ``masses``, tilts ``slopes``."""

    name = "empirical"
    reads_data = True
    linear_between_breakpoints = True  # linear on each bin (constant for a histogram)
    #: Keys a spec may hold besides family, truncate and normalisation.
    keys = ("file", "kind", "column", "variable", "bins", "sha256", "table", *TABLE_KEYS)

    @classmethod
    def parse(cls, spec, key):
        unknown = [name for name in spec if name not in cls.keys]
        if unknown:
            raise ValueError(
                f"{key}.{unknown[0]} = {config_text(spec[unknown[0]])}: unknown parameter for family 'empirical' "
                f"(allowed: {', '.join(cls.keys)}, truncate, normalisation)"
            )
        has_table = any(name in spec for name in TABLE_KEYS)
        stored = spec.get("table")
        if "file" in spec:
            if has_table or stored is not None:
                raise ValueError(f"{key}: give either a data file or a table (edges, masses), not both")
            return read_table(spec, key)
        if not has_table:
            if stored is not None:
                raise ValueError(
                    f"{key}.table = {config_text(stored)}: the table (edges, masses, slopes) of this density is "
                    "stored apart under its sha256: in the pipeline's results/tables/, and in the run datasets that "
                    "use it (stickslip.forces.tables)"
                )
            raise ValueError(f"{key}: family 'empirical' needs a data file ({key}.file)")
        where = f"{key}.edges/masses/slopes"
        # A table stored apart comes back as it was written: checked, not rescaled, so its sha256 holds.
        table = _check_table(spec.get("edges"), spec.get("masses"), spec.get("slopes"), where, stored is None)
        if stored is not None and table_sha256(*table) != stored:
            raise ValueError(f"{where}: the table has sha256 {table_sha256(*table)}, not the {stored} of {key}.table")
        _check_names(spec, key)
        _check_origin(spec, key)
        params = {name: spec[name] for name in ("kind", "sha256", "column", "variable", "bins") if name in spec}
        return params | _table_params(*table)

    @classmethod
    def table(cls, params):
        arrays = {name: np.asarray(params[name], dtype=float) for name in TABLE_KEYS}
        return {"sha256": table_sha256(*arrays.values()), **arrays}

    @classmethod
    def identity(cls, params):
        ident = {"kind": params.get("kind", "samples")}
        if "sha256" in params:
            ident["sha256"] = params["sha256"][:_ID_HASH_DIGITS]
        else:  # a table written by hand: named by its own content
            table = repr((params["edges"], params["masses"], params["slopes"])).encode()
            ident["table"] = hashlib.sha256(table).hexdigest()[:_ID_HASH_DIGITS]
        for name in ("column", "variable"):
            if name in params:
                text = str(params[name])
                # File names allow few characters; an unusual name is hashed.
                ident[name] = text if _ID_SAFE.fullmatch(text) else hashlib.sha256(text.encode()).hexdigest()[:8]
        if "bins" in params:
            ident["bins"] = params["bins"]
        return ident

    @classmethod
    def describe(cls, params):
        ident = cls.identity(params)
        source = ident.get("sha256", ident.get("table"))
        bins = len(params["masses"])
        return f"({ident['kind']}, sha256 {source}, {bins} bins)"

    @classmethod
    def build(cls, params):
        return cls(params["edges"], params["masses"], params["slopes"])

    def __init__(self, edges, masses, slopes):
        self.edges = np.asarray(edges, dtype=float)
        self.masses = np.asarray(masses, dtype=float)
        self.slopes = np.asarray(slopes, dtype=float)
        self.widths = np.diff(self.edges)
        self.lo, self.hi = float(self.edges[0]), float(self.edges[-1])
        self.bins = self.masses.size
        below = np.concatenate(([0.0], np.cumsum(self.masses)))
        self._below = below / below[-1]  # cdf at the edges
        above = np.concatenate((np.cumsum(self.masses[::-1])[::-1], [0.0]))
        self._above = above / above[0]  # sf at the edges
        # p(y) = intercept + gradient y on each bin
        self._gradient = 2.0 * self.masses * self.slopes / self.widths**2
        self._intercept = self.masses / self.widths * (1.0 - self.slopes) - self._gradient * self.edges[:-1]

    def _bin(self, y):
        return np.clip(np.searchsorted(self.edges, y, side="right") - 1, 0, self.bins - 1)

    def _within(self, y):
        """(bin, fraction t in [0, 1] of the way through it) of each y."""
        i = self._bin(y)
        t = (np.clip(y, self.edges[i], self.edges[i + 1]) - self.edges[i]) / self.widths[i]
        return i, t

    def _mass_below(self, i, t):
        """Probability of bin i below the fraction t: m ((1 - s) t + s t^2)."""
        s = self.slopes[i]
        return self.masses[i] * t * ((1.0 - s) + s * t)

    def _fraction(self, i, v):
        """T with (1 - s) t + s t^2 = v (v in [0, 1]), in the form without cancellation."""
        s = self.slopes[i]
        v = np.clip(v, 0.0, 1.0)
        with np.errstate(invalid="ignore", divide="ignore"):
            t = 2.0 * v / ((1.0 - s) + np.sqrt(np.maximum((1.0 - s) ** 2 + 4.0 * s * v, 0.0)))
        return np.clip(np.where(np.isfinite(t), t, 0.0), 0.0, 1.0)

    def pdf(self, y):
        y = np.asarray(y, dtype=float)
        inside = (y >= self.lo) & (y <= self.hi)
        i = self._bin(y)
        return np.where(inside, self._intercept[i] + self._gradient[i] * y, 0.0)

    def cdf(self, y):
        i, t = self._within(np.asarray(y, dtype=float))
        return np.clip(self._below[i] + self._mass_below(i, t), 0.0, 1.0)

    def sf(self, y):
        i, t = self._within(np.asarray(y, dtype=float))
        return np.clip(self._above[i + 1] + (self.masses[i] - self._mass_below(i, t)), 0.0, 1.0)

    def ppf(self, u):
        u = np.asarray(u, dtype=float)
        i = np.clip(np.searchsorted(self._below[1:], u, side="left"), 0, self.bins - 1)
        with np.errstate(invalid="ignore", divide="ignore"):
            v = np.where(self.masses[i] > 0, (u - self._below[i]) / self.masses[i], 0.0)
        return self.edges[i] + self._fraction(i, v) * self.widths[i]

    def isf(self, q):
        q = np.asarray(q, dtype=float)
        i = np.clip(np.searchsorted(-self._above[1:], -q, side="left"), 0, self.bins - 1)
        with np.errstate(invalid="ignore", divide="ignore"):
            v = np.where(self.masses[i] > 0, 1.0 - (q - self._above[i + 1]) / self.masses[i], 1.0)
        return self.edges[i] + self._fraction(i, v) * self.widths[i]

    def moment(self, k, a, b):
        low = np.maximum(self.edges[:-1], a)
        high = np.minimum(self.edges[1:], b)
        used = high > low
        low, high = low[used], high[used]
        pieces = self._intercept[used] * (high ** (k + 1) - low ** (k + 1)) / (k + 1) + self._gradient[used] * (
            high ** (k + 2) - low ** (k + 2)
        ) / (k + 2)
        return float(pieces.sum())

    def draw(self, rng, n):
        return self.ppf(rng.random(n))

    def breakpoints(self, lo, hi):
        # The density is linear on each bin and jumps between bins.
        return self.edges[1:-1]

    def small_force_exponent(self):
        if self.lo > 0:
            return None, f"empirical: no force below {self.lo:g}"
        # The first bin's density at its lower edge, (1 - s) m / w, is 0 only for s = 1.
        if self.slopes[0] < 1.0:
            return 1.0, "empirical: p(0) > 0 (the first bin's density at 0)"
        return 2.0, "empirical: the first bin's density rises linearly from 0, p(f) ~ f"
