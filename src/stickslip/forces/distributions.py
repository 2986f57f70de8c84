"""Distributions of the normal force P' at the nodes of the force signal: :class:`ForceDistribution`.

One object per spec: the parsing of the spec, its truncation window, the
rescaling to unit mean (or not: ``normalisation``) and the sampler of each
force stream version (:data:`STREAMS`), for every family of
:mod:`stickslip.forces.families` (docs/guide/sampling.md, docs/guide/forces.md).
"""

from __future__ import annotations

import hashlib
import json
import math
import numbers
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..defaults import DEFAULT_STREAM, STREAMS, UNMARKED_STREAM
from . import empirical
from .families import FAMILIES, Family, config_text

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

__all__ = [
    "DEFAULT_SPEC",
    "DEFAULT_STREAM",
    "FAMILIES",
    "STREAMS",
    "UNMARKED_STREAM",
    "ForceDistribution",
    "check_stream",
    "example_samples",
    "make_distribution",
]


def check_stream(value, key: str = "stream") -> int:
    """A stream version as an int of :data:`STREAMS`, else ValueError naming ``key``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or int(value) not in STREAMS:
        choices = "; ".join(f"{k}: {v}" for k, v in STREAMS.items())
        raise ValueError(f"{key} = {config_text(value)}: choose a force stream version ({choices})")
    return int(value)


#: Spec of the default distribution (Mueth, Jaeger & Nagel 1998 fit).
DEFAULT_SPEC = {"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}

#: Values of the spec key ``normalisation``; the first is the default (and is
#: left out of the canonical spec, so that existing specs keep their identity).
NORMALISATIONS = ("unit-mean", "as-written")
#: Each normalisation in plain words, for the reports.
NORMALISATION_WORDS = {
    "unit-mean": "the force density rescaled to unit mean",
    "as-written": "the force density as printed, not rescaled to unit mean",
}

#: A truncation window holding less probability than this is refused: the
#: rescaling and the samplers would work on rounding noise.
MIN_TRUNCATED_MASS = 1e-12


# ---------------------------------------------------------------------------
# Validation
# ---------------------------------------------------------------------------


def _parse_truncate(value, key: str):
    """``truncate`` config value -> (lo, hi) floats with hi possibly inf, or None."""
    path = f"{key}.truncate"
    if value is None:
        return None
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ValueError(f"{path} = {config_text(value)}: must be a pair [f_min, f_max] (either may be null)")
    lo, hi = value
    lo = 0.0 if lo is None else lo
    hi = math.inf if hi is None else hi
    for bound, name in ((lo, "f_min"), (hi, "f_max")):
        if isinstance(bound, bool) or not isinstance(bound, numbers.Real) or math.isnan(bound):
            raise ValueError(f"{path} = {config_text(value)}: {name} must be a number or null")
    lo, hi = float(lo), float(hi)
    if lo < 0:
        raise ValueError(f"{path} = {config_text(value)}: f_min must be >= 0 (forces are non-negative)")
    if math.isinf(lo):
        raise ValueError(f"{path} = {config_text(value)}: f_min must be finite")
    if not hi > lo:
        raise ValueError(f"{path} = {config_text(value)}: f_max must be > f_min")
    if lo == 0.0 and math.isinf(hi):
        return None  # [0, inf) truncates nothing; one canonical spec for it
    return lo, hi


def _with_table(spec: dict, tables, key: str) -> dict:
    """``spec`` with the arrays of its table, when it names one stored apart (``table``) and ``tables`` holds it."""
    if tables is None or "table" not in spec or any(name in spec for name in empirical.TABLE_KEYS):
        return spec
    stored = tables.get(spec["table"])
    if stored is None:
        raise ValueError(
            f"{key}.table = {config_text(spec['table'])}: not among the {len(tables)} tables given (stickslip.forces.tables)"
        )
    return spec | {name: stored[name] for name in empirical.TABLE_KEYS}


def _parse_spec(spec, key: str, tables=None):
    """(family class, parameters, truncation, normalisation) of a spec, or ValueError naming the key."""
    if spec is None:
        spec = DEFAULT_SPEC
    elif isinstance(spec, str):
        spec = {"family": spec}
    if not isinstance(spec, Mapping):
        raise ValueError(
            f"{key} = {config_text(spec)}: must be a mapping with a 'family' key or a family name, "
            f"got {type(spec).__name__}"
        )
    spec = _with_table(dict(spec), tables, key)
    choices = ", ".join(FAMILIES)
    # A mapping without a family used to mean mueth: {"b": 0.5} read as a
    # Mueth law although nothing said so. A bare family name and None (the
    # default) stay the short forms.
    if "family" not in spec:
        raise ValueError(f"{key} = {config_text(spec)}: a mapping spec needs a 'family' key; choose one of {choices}")
    family = spec.pop("family")
    if not isinstance(family, str):
        raise ValueError(f"{key}.family = {config_text(family)}: must be a string; choose one of {choices}")
    if family not in FAMILIES:
        raise ValueError(f"{key}.family = {family!r}: unknown; choose one of {choices}")
    truncate = _parse_truncate(spec.pop("truncate", None), key)
    normalisation = spec.pop("normalisation", NORMALISATIONS[0])
    if normalisation not in NORMALISATIONS:
        raise ValueError(
            f"{key}.normalisation = {config_text(normalisation)}: choose one of {', '.join(NORMALISATIONS)} "
            "(rescale the nodes to unit mean, or use the density as written)"
        )
    cls = FAMILIES[family]
    return cls, cls.parse(spec, key), truncate, normalisation


@dataclass(frozen=True)
class Window:
    """A raw window [lo, hi] of a family, its probability and the anchors of cdf() and sf().

    Attributes
    ----------
    lo, hi : float
        Raw bounds (hi may be inf).
    mass : float
        Raw probability of [lo, hi].
    upper : bool
        Whether the window sits in the upper tail (S(lo) < 1/2): the cdf and
        the inverse then work from the survival side, where F(hi) - F(lo)
        would be all rounding error.
    s_lo, s_hi : float
        Raw survival function at lo and hi.
    f_lo : float
        Raw cdf at lo (0 when ``upper``: not used).
    """

    lo: float
    hi: float
    mass: float
    upper: bool = False
    s_lo: float = 0.0
    s_hi: float = 0.0
    f_lo: float = 0.0


def window_of(raw: Family, lo: float, hi: float) -> Window:
    """The :class:`Window` [lo, hi] of the raw law ``raw`` (mass 0 if empty)."""
    if not hi > lo:
        return Window(lo, hi, 0.0)
    s_lo = float(raw.sf(lo))
    s_hi = float(raw.sf(hi))  # sf() always works from this side
    if s_lo < 0.5:
        return Window(lo, hi, s_lo - s_hi, True, s_lo, s_hi)
    f_lo = float(raw.cdf(lo))
    return Window(lo, hi, float(raw.cdf(hi)) - f_lo, False, s_lo, s_hi, f_lo)


# ---------------------------------------------------------------------------
# Public object
# ---------------------------------------------------------------------------


class ForceDistribution:
    """A unit-mean distribution of the dimensionless normal force P' >= 0.

    Build it with :func:`make_distribution`; the constructor takes the same
    spec and validates it the same way.

    Parameters
    ----------
    spec : mapping, str or None
        ``{"family": name, <raw parameters>, "truncate": [f_min, f_max]}``;
        missing parameters take the family defaults
        (``FAMILIES[name].parameters``); a
        mapping must name its ``family``; a bare string is a family name and
        None is :data:`DEFAULT_SPEC`.
    key : str
        Config path of ``spec``, used as the prefix of error messages.
    tables : mapping, optional
        Tables stored apart, by sha256 (:func:`stickslip.forces.tables.read_tables`):
        a compact spec (:attr:`compact_spec`) that names one gets its arrays
        from here.

    Attributes
    ----------
    family : str
        Family name, a key of :data:`FAMILIES`.
    params : dict
        Raw shape parameters, defaults filled (floats for the analytic
        families; the data's table and content hash for ``empirical``).
    truncate : tuple[float, float] or None
        Truncation (f_min, f_max) in units of the untruncated unit-mean
        distribution, f_max possibly inf; None if untruncated.
    raw_mean : float
        Mean of the untruncated raw distribution (raw parameters, before any
        rescaling); 0.97705... for the default.
    scale : float
        Raw units per final unit: P' = Y / scale for a raw variate Y. The
        truncated raw mean, equal to ``raw_mean`` when untruncated.
    mass : float
        Probability of the truncation window under the untruncated law
        (1 when untruncated).

    Raises
    ------
    ValueError
        If the spec is invalid; the message names the key path, the value and
        the reason.
    """

    # The raw law: None for the point mass (the constant family), whose methods never read it.
    _raw: Family | None
    _sampler: Callable[[np.random.Generator, int], np.ndarray]
    _table_sampler: Callable[[np.random.Generator, int], np.ndarray] | None
    _stream_digest: bytes | None

    def __init__(
        self, spec: Mapping[str, Any] | str | None = None, key: str = "distribution", tables: Mapping | None = None
    ) -> None:
        family_class, params, truncate, normalisation = _parse_spec(spec, key, tables)
        self.family = family_class.name
        self._family_class = family_class
        self._params = params
        self.truncate = truncate
        self.normalisation = normalisation
        if family_class.point_mass is not None:
            self._init_point_mass(key)
        else:
            # Every family's bounds keep its numbers finite; a law the bounds
            # miss (a data file's values far from 1, say) must still be
            # refused naming its key, not crash or go on with NaN.
            try:
                with np.errstate(all="ignore"):
                    self._init_continuous(key)
            except ArithmeticError as error:  # ZeroDivisionError, OverflowError, FloatingPointError
                raise ValueError(self._beyond_double(key, f"{type(error).__name__}: {error}")) from None
            numbers_ = (self.raw_mean, self.scale, self.mass, self._mean, self._variance, self._support[0])
            if not (all(math.isfinite(v) for v in numbers_) and self.scale > 0 and not math.isnan(self._support[1])):
                found = f"raw mean {self.raw_mean:g}, mass {self.mass:g}, variance {self._variance:g}"
                raise ValueError(self._beyond_double(key, found))
        self._spec = self._canonical_spec(self._params)
        self._table = family_class.table(self._params)
        apart = set(self._table or ()) - {"sha256"}
        compact = {name: value for name, value in self._params.items() if name not in apart}
        self._compact = self._canonical_spec(compact | ({"table": self._table["sha256"]} if self._table else {}))
        self._stream_digest = None

    # -- construction ------------------------------------------------------

    def _init_point_mass(self, key):
        # Only the constant family is degenerate, at 1: already unit mean in either normalisation.
        value = self._family_class.point_mass
        if self.truncate is not None:
            lo, hi = self.truncate
            if not lo <= value <= hi:
                raise ValueError(
                    f"{key}.truncate = {config_text(self._truncate_list())}: the interval holds no "
                    f"probability mass (or less than {MIN_TRUNCATED_MASS:g}); "
                    f"the {self.family} force is {config_text(value)}"
                )
        self._raw = None
        self.raw_mean = self.scale = self.mass = 1.0
        self._support = (1.0, 1.0)
        self._mean, self._variance = 1.0, 0.0
        self._sampler = self._sample_constant
        self._table_sampler = self._sample_constant  # no randomness in either stream

    def _init_continuous(self, key):
        raw = self._family_class.build(self._params)
        self._raw = raw
        self.raw_mean = raw.moment(1, raw.lo, raw.hi) / window_of(raw, raw.lo, raw.hi).mass

        as_written = self.normalisation == "as-written"
        lo, hi = raw.lo, raw.hi
        if self.truncate is not None:
            unit = 1.0 if as_written else self.raw_mean
            lo = max(lo, self.truncate[0] * unit)
            hi = min(hi, self.truncate[1] * unit)
        window = window_of(raw, lo, hi)
        if not window.mass >= MIN_TRUNCATED_MASS:
            raise ValueError(
                f"{key}.truncate = {config_text(self._truncate_list())}: the interval holds no "
                f"probability mass (or less than {MIN_TRUNCATED_MASS:g})"
            )
        self._window = window
        self.mass = window.mass

        m1 = raw.moment(1, lo, hi) / window.mass
        m2 = raw.moment(2, lo, hi) / window.mass
        self.scale = 1.0 if as_written else m1
        self._inv_scale = 1.0 / self.scale
        # Same product as the samplers use, so no sample rounds outside it.
        self._support = (lo * self._inv_scale, hi * self._inv_scale)
        self._mean = m1 / self.scale
        self._variance = max(m2 / (m1 * m1) - 1.0, 0.0) * self._mean**2

        own = raw.window_sampler(window, self._inv_scale, self._support[1])
        if own is not None:
            self._sampler = own
        elif self.truncate is None and raw.draw is not None:
            self._sampler = self._sample_direct
        else:
            self._sampler = self._sample_inverse
        self._table_sampler = None  # the stream-2 sampler, built on first use

    def _beyond_double(self, key, found):
        """The message refusing a law whose moments do not come out as finite doubles."""
        label = self.family + self._family_class.describe(self._params)
        remedy = (
            "give the data in units that bring their values nearer 1"
            if self.reads_data
            else "bring its parameters nearer 1"
        )
        return f"{key}: the law {label} has moments that double precision cannot hold ({found}): {remedy}"

    def _truncate_list(self):
        lo, hi = self.truncate
        return [lo, None if math.isinf(hi) else hi]

    def _canonical_spec(self, params):
        spec = {"family": self.family, **params}
        if self.truncate is not None:
            spec["truncate"] = self._truncate_list()
        if self.normalisation != NORMALISATIONS[0]:
            spec["normalisation"] = self.normalisation
        return spec

    # -- descriptive properties -------------------------------------------

    @property
    def params(self) -> dict[str, float]:
        """Raw shape parameters with defaults filled (a copy)."""
        return dict(self._params)

    @property
    def spec(self) -> dict:
        """Canonical spec: JSON-serialisable, defaults filled, floats.

        ``truncate`` is present only if the distribution is truncated, as
        ``[f_min, f_max]`` with f_max = None for +inf. Equal distributions have
        equal specs, so it serves for seeding and provenance;
        ``make_distribution(d.spec)`` rebuilds ``d``.
        """
        spec = dict(self._spec)
        if "truncate" in spec:
            spec["truncate"] = list(spec["truncate"])
        return spec

    @property
    def compact_spec(self) -> dict:
        """:attr:`spec` as records carry it: a table replaced by its sha256 (``table``), stored apart.

        The same as :attr:`spec` for every family but ``empirical``, whose
        table (``edges``, ``masses``, ``slopes``: three numbers a bin) is
        what rule parameters, stamps and the attributes of points and
        datasets would otherwise copy. ``make_distribution(d.compact_spec,
        tables={sha256: d.table})`` rebuilds ``d``.
        """
        spec = dict(self._compact)
        if "truncate" in spec:
            spec["truncate"] = list(spec["truncate"])
        return spec

    @property
    def table(self) -> dict | None:
        """The table :attr:`compact_spec` leaves out: ``sha256`` and the arrays by name; None for most families."""
        return None if self._table is None else dict(self._table)

    @property
    def stream_digest(self) -> bytes:
        """sha256 of :attr:`stream_spec` as JSON with sorted keys (what a replica's seed derives from), computed once."""
        if self._stream_digest is None:
            self._stream_digest = hashlib.sha256(json.dumps(self.stream_spec, sort_keys=True).encode()).digest()
        return self._stream_digest

    @property
    def stream_spec(self) -> dict:
        """The spec without ``normalisation``: what a replica's random stream derives from.

        The samplers draw raw variates and only then rescale them, so both
        readings of a family consume the same random numbers; seeding from
        this spec makes them see the same forces up to the scale factor.
        """
        spec = self.spec
        spec.pop("normalisation", None)
        return spec

    @property
    def reads_data(self) -> bool:
        """Whether the spec named a data file (its canonical spec holds the content instead)."""
        return self._family_class.reads_data

    @property
    def identity_spec(self) -> dict:
        """The spec as file names give it: :attr:`spec` with the family's parameters abbreviated.

        The same as :attr:`spec` for the analytic families; an empirical
        density is named by its data's content hash and its settings, not
        by its table (:meth:`stickslip.forces.families.Family.identity`).
        """
        spec = self.spec
        family = spec.pop("family")
        params = {name: spec.pop(name) for name in self._params}
        return {"family": family, **self._family_class.identity(params), **spec}

    def small_force_exponent(self) -> tuple[float | None, str]:
        """K of the raw law's p(f) ~ f^(k-1) at f -> 0, and how it was found (the family's rule).

        Returns
        -------
        (float or None, str)
            k (None where the law has no power law at 0), and the reason.

        Raises
        ------
        ValueError
            If the family knows no such exponent (the constant force).
        """
        if self._raw is None:
            raise ValueError(f"no small-force exponent for family {self.family!r}")
        return self._raw.small_force_exponent()

    @property
    def spec_json(self) -> str:
        """:attr:`spec` as compact JSON with sorted keys (stable across runs)."""
        return json.dumps(self._spec, sort_keys=True, separators=(",", ":"), allow_nan=False)

    @property
    def label(self) -> str:
        """Short human label, e.g. ``"mueth(a=3, b=0.75, beta=1.5)[0.2, inf)"``."""
        text = self.family + self._family_class.describe(self._params)
        if self.truncate is not None:
            lo, hi = self.truncate
            text += f"[{lo:g}, inf)" if math.isinf(hi) else f"[{lo:g}, {hi:g}]"
        if self.normalisation != NORMALISATIONS[0]:
            text += " as written"
        return text

    @property
    def support(self) -> tuple[float, float]:
        """(lo, hi) bounds of P' in final (unit-mean) units; hi may be inf."""
        return self._support

    @property
    def mean(self) -> float:
        """Mean of P'; 1 up to rounding (~1e-15) unless the normalisation is "as-written"."""
        return self._mean

    @property
    def variance(self) -> float:
        """Variance of P' (dimensionless); 0.63882 for the default."""
        return self._variance

    def __repr__(self) -> str:
        return f"ForceDistribution({self.spec!r})"

    def __eq__(self, other) -> bool:
        if not isinstance(other, ForceDistribution):
            return NotImplemented
        return self._spec == other._spec

    def __hash__(self) -> int:
        return hash(self.spec_json)

    # -- pdf / cdf ---------------------------------------------------------

    def pdf(self, x: ArrayLike) -> np.ndarray:
        """Probability density of P'.

        Parameters
        ----------
        x : array_like
            P' values, final (unit-mean) units.

        Returns
        -------
        ndarray
            Density, same shape as ``x``; 0 outside :attr:`support`. For the
            constant family (a point mass at 1) it is +inf at x = 1.
        """
        x = np.asarray(x, dtype=float)
        lo, hi = self._support
        inside = (x >= lo) & (x <= hi)
        if self._raw is None:
            return np.where(x == 1.0, np.inf, 0.0)
        y = np.where(inside, x, lo) * self.scale
        return np.where(inside, self._raw.pdf(y) * (self.scale / self.mass), 0.0)

    def cdf(self, x: ArrayLike) -> np.ndarray:
        """Cumulative distribution P(P' <= x).

        Parameters
        ----------
        x : array_like
            P' values, final (unit-mean) units.

        Returns
        -------
        ndarray
            Same shape as ``x``; exactly 0 below and 1 above :attr:`support`.
        """
        x = np.asarray(x, dtype=float)
        if self._raw is None:
            return np.where(x >= 1.0, 1.0, 0.0)
        w = self._window
        y = np.clip(x * self.scale, w.lo, w.hi)
        if w.upper:
            return np.clip((w.s_lo - self._raw.sf(y)) / self.mass, 0.0, 1.0)
        return np.clip((self._raw.cdf(y) - w.f_lo) / self.mass, 0.0, 1.0)

    def sf(self, x: ArrayLike) -> np.ndarray:
        """Survival function P(P' > x) = 1 - cdf(x), accurate in the upper tail.

        Parameters
        ----------
        x : array_like
            P' values, final (unit-mean) units.

        Returns
        -------
        ndarray
            Same shape as ``x``.
        """
        x = np.asarray(x, dtype=float)
        if self._raw is None:
            return np.where(x >= 1.0, 0.0, 1.0)
        # From the survival side for every window, so that a far tail keeps
        # its relative precision instead of rounding 1 - cdf to 0.
        w = self._window
        y = np.clip(x * self.scale, w.lo, w.hi)
        return np.clip((self._raw.sf(y) - w.s_hi) / self.mass, 0.0, 1.0)

    # -- sampling ----------------------------------------------------------

    def sample(self, rng: np.random.Generator, n: int, stream: int = DEFAULT_STREAM) -> np.ndarray:
        """Draw ``n`` independent values of P' (exact, not tabulated).

        Parameters
        ----------
        rng : numpy.random.Generator
            Source of randomness; the output is a deterministic function of
            its state, ``n`` and ``stream`` (bit-reproducible), and the state
            advances.
        n : int
            Number of draws, >= 0.
        stream : int
            Force stream version, a key of :data:`STREAMS`: 1 the family's
            own sampler, 2 (:data:`DEFAULT_STREAM`) the table-driven sampler.

        Returns
        -------
        ndarray of float64, shape (n,)
            P' in final (unit-mean) units, inside :attr:`support`.
        """
        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 0:
            raise ValueError(f"n = {n!r}: must be a non-negative integer")
        return self.sampler(stream)(rng, int(n))

    def sampler(self, stream: int = DEFAULT_STREAM) -> Callable[[np.random.Generator, int], np.ndarray]:
        """The sampler of a force stream version: a callable (rng, n) -> ndarray of n values of P'.

        Version 2's tables are built on the first call (a few tens of
        milliseconds) and kept; building them twice, from two threads, gives
        the same tables.
        """
        if check_stream(stream) == 1:
            return self._sampler
        if self._table_sampler is None:
            from .linear_pieces import LinearPiecesSampler
            from .table_sampler import TableSampler

            assert self._raw is not None  # a point mass has its table sampler from the start
            kind = LinearPiecesSampler if self._raw.linear_between_breakpoints else TableSampler
            self._table_sampler = kind(
                self._raw, self._window, self._inv_scale, self._support, self._piece_sampler, label=self.label
            )
        return self._table_sampler

    def _piece_sampler(self, lo: float, hi: float):
        """The family's exact sampler of the raw sub-window [lo, hi], final units; None if it has none."""
        raw = self._raw
        assert raw is not None  # only the table sampler of a continuous law asks
        window = window_of(raw, lo, hi)
        hi_final = min(hi * self._inv_scale, self._support[1])
        lo_final = max(lo * self._inv_scale, self._support[0])
        own = raw.window_sampler(window, self._inv_scale, hi_final)
        if own is not None:
            return own
        try:
            raw.isf(0.5) if window.upper else raw.ppf(0.5)
        except NotImplementedError:
            return None
        inv_scale = self._inv_scale
        return lambda rng, n: _inverse_draw(raw, window, inv_scale, lo_final, hi_final, rng, n)

    def _sample_constant(self, rng, n):
        return np.ones(n)

    def _sample_direct(self, rng, n):
        # Chosen only for a continuous law whose family draws directly (_init_continuous).
        assert self._raw is not None and self._raw.draw is not None
        out = self._raw.draw(rng, n)
        out *= self._inv_scale
        return out

    def _sample_inverse(self, rng, n):
        assert self._raw is not None  # the sampler of a continuous law only
        return _inverse_draw(self._raw, self._window, self._inv_scale, self._support[0], self._support[1], rng, n)


def _inverse_draw(raw: Family, w: Window, inv_scale: float, lo: float, hi: float, rng, n: int) -> np.ndarray:
    """``n`` draws of ``raw`` on the window ``w`` by its inverse cdf, in final units clipped to [lo, hi]."""
    u = rng.random(n)
    if w.upper:
        # q runs over (S(hi), S(lo)]: isf keeps the far tail resolved.
        y = raw.isf(w.s_lo - u * w.mass)
    else:
        y = raw.ppf(w.f_lo + u * w.mass)
    y *= inv_scale
    # Rounding in ppf/isf may step just outside the window.
    return np.clip(y, lo, hi, out=y)


def make_distribution(
    spec: Mapping[str, Any] | str | ForceDistribution | None = None,
    key: str = "distribution",
    tables: Mapping | None = None,
) -> ForceDistribution:
    """Validate a distribution spec and build the unit-mean distribution.

    Parameters
    ----------
    spec : mapping, str, ForceDistribution or None
        ``{"family": name, <raw parameters>, "truncate": [f_min, f_max]}``
        (see the module docstring); a family name; an existing distribution
        (returned as is); None for :data:`DEFAULT_SPEC`.
    key : str
        Config path of ``spec``, the prefix of error messages (e.g.
        ``"scans.cutoff.distribution"``).
    tables : mapping, optional
        Tables stored apart by sha256, for a compact spec
        (:attr:`ForceDistribution.compact_spec`) that names one.

    Returns
    -------
    ForceDistribution

    Raises
    ------
    ValueError
        If the spec is invalid: unknown family or parameter key, non-numeric
        or out-of-range parameter, malformed truncation or a truncation window
        with less than 1e-12 probability. The message reads
        ``"<key>.<name> = <value>: <reason>"``.
    """
    if isinstance(spec, ForceDistribution):
        return spec
    return ForceDistribution(spec, key=key, tables=tables)


def example_samples(n: int, seed: int) -> np.ndarray:
    """Raw Mueth variates, the shipped example data (``config/data/mueth-samples.txt``).

    Parameters
    ----------
    n : int
        Number of forces.
    seed : int
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    ndarray, shape (n,)
        Forces f of p(f) = a (1 - b e^(-f^2)) e^(-beta f) with the default
        a = 3, b = 0.75, beta = 1.5, in the density's own units (mean
        0.97705, not 1: the unit-mean normalisation rescales them).
    """
    raw = make_distribution(DEFAULT_SPEC | {"normalisation": "as-written"})
    # Stream 1, the sampler config/data/mueth-samples.txt was drawn with: the shipped file stays what this gives.
    return raw.sample(np.random.default_rng(seed), n, stream=1)
