"""The parameter grid of a run: its points, their file names, and its curves.

A run (the paper's setup, or a scan) declares a grid: lists of values along
the axes of :data:`AXES`. Every combination is a *point*, simulated once and
stored under a name made of its parameters only, so that a point two runs
share is one file. All points that differ only in T' form a *curve*, the unit
of fitting.

Explained in docs/guide/scans.md.
"""

from __future__ import annotations

import functools
import itertools
import math
import re
from dataclasses import dataclass, fields
from pathlib import Path

from ..forces.distributions import UNMARKED_STREAM, ForceDistribution, check_stream, make_distribution
from ..model.integrators import parse_integrator

#: Grid axes in the order of the dataset dimensions (``replica`` comes last).
AXES = ("distribution", "fluctuating", "integrator", "tau", "mu", "intervals", "burn_in", "replicas", "seed", "T")
#: Axes that name a curve: all but T'.
CURVE_AXES = AXES[:-1]
#: Axes whose values are names, kept in the config's order.
_TEXT_AXES = ("fluctuating", "integrator")

#: Where a point is stored, relative to the results folder; the fields are
#: those of :class:`Point`, formatted by :func:`exact_text`, except
#: ``stream`` (:func:`stream_suffix`): empty for force stream 1, so that its
#: points keep the names they always had, ``_stream<N>`` otherwise.
POINT_PATTERN = "points/{distribution}/{fluctuating}_{integrator}_tau{tau}_mu{mu}_n{intervals}_burn{burn_in}_rep{replicas}_seed{seed}{stream}/T{T}.nc"

#: Regular expressions for the wildcards of ``POINT_PATTERN`` (Snakemake's wildcard_constraints).
WILDCARD_CONSTRAINTS = {
    "distribution": r"[A-Za-z0-9.+\-=_]+",
    "fluctuating": r"[PT]",
    "integrator": r"exact|euler-[0-9.e+\-]+",
    "tau": r"[0-9.e+\-]+",
    "mu": r"[0-9.e+\-]+",
    "intervals": r"[0-9]+",
    "burn_in": r"[0-9]+",
    "replicas": r"[0-9]+",
    "seed": r"[0-9]+",
    "stream": r"(_stream[0-9]+)?",
    "T": r"[0-9.e+\-]+",
}

#: What a distribution label (a key of ``grid.distribution``) may be: it is
#: the Snakefile's ``label`` wildcard, in the paths of the run's force table,
#: stamp and figures. config/schema.yaml repeats it (the labels' propertyNames).
LABEL_PATTERN = r"[A-Za-z0-9_.+-]+"

_STREAM_PREFIX = "_stream"


def _path_regex() -> re.Pattern:
    """``POINT_PATTERN`` as a regular expression, each field a named group of its wildcard constraint."""
    parts = re.split(r"\{(\w+)\}", POINT_PATTERN)
    # re.split alternates literal text and field names.
    return re.compile(
        "".join(
            re.escape(part) if i % 2 == 0 else f"(?P<{part}>{WILDCARD_CONSTRAINTS[part]})"
            for i, part in enumerate(parts)
        )
    )


#: A point's path (relative to the results folder) as :attr:`Point.path` writes it.
POINT_PATH = _path_regex()


def stream_suffix(stream: int) -> str:
    """The ``stream`` field of a point's path: "" for stream 1, else ``_stream<N>``.

    Tied to version 1, not to the default: the points written before streams
    had versions are version 1 and have no suffix, so a later default keeps
    its suffix and can never be read from their files.
    """
    return "" if stream == UNMARKED_STREAM else f"{_STREAM_PREFIX}{stream}"


def exact_text(value) -> str:
    """Shortest text that reads back to the same value (``repr`` of floats round-trips)."""
    if isinstance(value, float):
        if not math.isfinite(value):
            return {math.inf: "inf", -math.inf: "-inf"}.get(value, "nan")
        return repr(value)
    return str(value)


#: Parameters of a distribution that count something: written as integers in its id (``bins=500``).
_COUNT_PARAMETERS = ("bins",)


def distribution_id(distribution: ForceDistribution) -> str:
    """File-name-safe identifier made of the distribution's canonical spec only (its identity spec)."""
    spec = distribution.identity_spec
    parts = [spec["family"]]
    parts += [
        f"{k}={v if isinstance(v, str) else exact_text(int(v) if k in _COUNT_PARAMETERS else float(v))}"
        for k, v in sorted(spec.items())
        if k not in ("family", "truncate")
    ]
    if spec.get("truncate") is not None:
        low, high = spec["truncate"]
        parts.append(
            f"cut={exact_text(float(0.0 if low is None else low))}-{exact_text(float(math.inf if high is None else high))}"
        )
    return "_".join(parts)


@dataclass(frozen=True)
class Point:
    """One simulation: a distribution (by id), one value on each other axis, and the run's force stream.

    ``stream`` is the force stream version (:data:`stickslip.forces.distributions.STREAMS`)
    of the run, not an axis: points of different versions are different
    points (their own files, their own seeds), never mixed in one run. Left
    out, it is :data:`stickslip.forces.distributions.UNMARKED_STREAM`, the stream of a path
    without a ``_stream<N>`` suffix.
    """

    distribution: str
    fluctuating: str
    integrator: str
    tau: float
    mu: float
    intervals: int
    burn_in: int
    replicas: int
    seed: int
    T: float
    stream: int = UNMARKED_STREAM

    # Planning asks for each point's path and curve many times (the files of a call, its batches, a
    # dataset's inputs and parameters): each is built once, then kept on the point (not a field: it
    # takes no part in equality, hashing or the point's fields, :func:`point_fields`).
    @functools.cached_property
    def path(self) -> str:
        """Its file under the results folder, ``points/<distribution>/<curve>/T<T'>.nc`` (:data:`POINT_PATTERN`)."""
        return _point_path(self)

    @functools.cached_property
    def curve(self) -> str:
        """The folder of its curve, ``points/<distribution>/<curve>``: one for the points that differ in T' only."""
        return self.path.rsplit("/", 1)[0]

    @classmethod
    def from_path(cls, path) -> Point | None:
        """The point a file's path names (``.../points/<distribution>/<curve>/T<T'>.nc``), or None if it names none."""
        match = POINT_PATH.fullmatch("/".join(Path(path).parts[-4:]))
        if match is None:
            return None
        try:
            return cls.from_wildcards(match.groupdict())
        except ValueError:  # e.g. T1.2.3.nc: the pattern's characters, but not a number
            return None

    @classmethod
    def from_wildcards(cls, wildcards) -> Point:
        """Rebuild a point from the wildcards of ``POINT_PATTERN`` (strings)."""
        types = {f.name: f.type for f in fields(cls) if f.name != "stream"}
        convert = {"str": str, "float": float, "int": int}
        values = {name: convert[types[name]](wildcards[name]) for name in types}
        suffix = wildcards["stream"]
        stream = int(suffix.removeprefix(_STREAM_PREFIX)) if suffix else UNMARKED_STREAM
        return cls(**values, stream=check_stream(stream, key=f"point stream {suffix!r}"))


#: Past this many values a numeric axis is shown by its first and last ones in a run's description.
DESCRIBED_VALUES = 6


def _listed_values(values, shorten: bool) -> str:
    """An axis's values, comma-separated; a long numeric one as ``a, b, c, …, z (N values)``."""
    shown = [exact_text(v) for v in values]
    if shorten and len(shown) > DESCRIBED_VALUES:
        return f"{', '.join(shown[:3])}, …, {shown[-1]} ({len(shown)} values)"
    return ", ".join(shown)


class RunGrid:
    """The validated grid of one run.

    Parameters
    ----------
    config : dict
        The run's config, already checked against ``config/schema.yaml`` and
        with defaults filled in (keys ``name`` and ``grid``).
    key : str
        Prefix for error messages (the file the config came from).
    tables : mapping, optional
        The tables its compact distribution specs name, by sha256
        (:func:`stickslip.forces.tables.read_tables`).
    """

    def __init__(self, config: dict, key: str = "config", tables=None):
        self.name = config["name"]
        # A top-level key, not an axis: one run, one stream (config/schema.yaml, stream).
        # A config without it predates stream versions: it keeps its points.
        self.stream = check_stream(config.get("stream", UNMARKED_STREAM), key=f"{key}: stream")
        grid = config["grid"]
        self.distributions: dict[str, ForceDistribution] = {
            label: make_distribution(spec, key=f"{key}: grid.distribution.{label}", tables=tables)
            for label, spec in grid["distribution"].items()
        }
        self.distribution_ids = {label: distribution_id(d) for label, d in self.distributions.items()}
        seen: dict[str, str] = {}
        for label, ident in self.distribution_ids.items():
            if ident in seen:
                raise ValueError(
                    f"{key}: grid.distribution.{label}: the same distribution as grid.distribution.{seen[ident]}"
                )
            seen[ident] = label
        self.axes: dict[str, list] = {"distribution": list(self.distributions)}
        for axis in AXES[1:]:
            values = list(grid[axis])
            if len(set(values)) != len(values):
                raise ValueError(f"{key}: grid.{axis} = {values}: values must be distinct")
            if axis == "integrator":
                for i, value in enumerate(values):
                    parse_integrator(value, key=f"{key}: grid.integrator[{i}]")
            kind = float if axis in ("tau", "mu", "T") else (str if axis in _TEXT_AXES else int)
            self.axes[axis] = values if axis in _TEXT_AXES else sorted(kind(v) for v in values)
        self.curve_dims = [a for a in CURVE_AXES if len(self.axes[a]) > 1]

    def point(self, values: dict) -> Point:
        """The point at the given axis values (``distribution`` given by its label)."""
        values = dict(values)
        values["distribution"] = self.distribution_ids[values["distribution"]]
        return Point(**values, stream=self.stream)

    def curves(self) -> list[dict]:
        """Every combination of the curve axes, as {axis: value} (distribution by label)."""
        return [dict(zip(CURVE_AXES, combo)) for combo in itertools.product(*(self.axes[a] for a in CURVE_AXES))]

    def describe_curves(self) -> str:
        """The run's curves in a few words: how many, and the values of the axes that tell them apart.

        The distributions are always named: they are what a config most
        easily adds by accident (a label is merged beside the inherited ones).
        """
        axes = [axis for axis in CURVE_AXES if axis == "distribution" or axis in self.curve_dims]
        n = len(self.curves())
        values = "; ".join(f"{axis} {_listed_values(self.axes[axis], axis != 'distribution')}" for axis in axes)
        return f"{n} curve{'' if n == 1 else 's'} ({values})"

    def points(self) -> list[Point]:
        """Every point of the grid, curves in order and T' ascending within a curve."""
        return [self.point(curve | {"T": T}) for curve in self.curves() for T in self.axes["T"]]


def by_curve(points) -> list[list[Point]]:
    """The points grouped by curve (:attr:`Point.curve`), curves in the order of their first point, each in the given order."""
    curves = {}
    for point in points:
        curves.setdefault(point.curve, []).append(point)
    return list(curves.values())


def point_fields(point: Point) -> dict:
    """A point's fields, name -> value, in their order (``dataclasses.asdict`` without its deep copies)."""
    return {name: getattr(point, name) for name in _POINT_FIELDS}


def _point_path(point: Point) -> str:
    values = {name: exact_text(value) for name, value in point_fields(point).items()}
    values["stream"] = stream_suffix(point.stream)
    return POINT_PATTERN.format(**values)


_POINT_FIELDS = tuple(f.name for f in fields(Point))
