"""The family ``empirical``: a density tabulated from a user's data file (docs/guide/forces.md).

The data file is read and checked by :mod:`stickslip.forces.data_files`;
here the samples or the histogram become a piecewise-linear density on bins
(:func:`table_from_samples`, :func:`table_from_histogram`), sampled exactly
by inverting its piecewise-quadratic cdf. The canonical spec replaces the
file by the sha256 of its content and the density's table (``edges``,
``masses``, ``slopes``); the pipeline carries the compact spec, the table
replaced by its sha256 (:func:`table_sha256`) and stored once
(:mod:`stickslip.forces.tables`).
"""

from __future__ import annotations

import hashlib
import re

import numpy as np

from .data_files import KINDS, check_names, read_data
from .families import Family, config_text

__all__ = ["Empirical", "read_table", "table_from_histogram", "table_from_samples", "table_sha256"]

#: The parameters that make the table of a density, stored apart (:meth:`Empirical.table`).
TABLE_KEYS = ("edges", "masses", "slopes")

#: Hex digits of the content hash in file names (64 bits: no collision in practice).
_ID_HASH_DIGITS = 16

_ID_SAFE = re.compile(r"[A-Za-z0-9.+\-]+")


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


def read_table(spec: dict, key: str) -> dict:
    """Read and check the data file of an empirical spec (:func:`~stickslip.forces.data_files.read_data`), and tabulate it.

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
        ``variable`` if given, ``bins`` (samples), ``edges``, ``masses``,
        ``slopes``.

    Raises
    ------
    stickslip.forces.data_files.DataError
        Naming the file and the problem (:func:`~stickslip.forces.data_files.read_data`).
    """
    params, data = read_data(spec, key)
    if params["kind"] == "samples":
        edges, masses, slopes = table_from_samples(data, params["bins"])
    else:
        edges, masses, slopes = table_from_histogram(*data)
    return params | _table_params(edges, masses, slopes)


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
        check_names(spec, key)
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
