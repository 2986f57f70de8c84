"""Distributions of the normal force P' at the nodes of the force signal.

The normal force on the particle is piecewise linear in time; its nodes are
independent draws of a dimensionless force f >= 0 from one of the families
below. Whatever the family and its raw shape parameters, the distribution is
rescaled to unit mean, <P'> = 1, so that T' = 1 is the Coulomb limit for
every choice.

Families (config name -> raw shape parameters, before rescaling):

``mueth``
    Mueth, Jaeger & Nagel (1998), p(f) = a (1 - b exp(-f^2)) exp(-beta f)
    on f >= 0; ``a`` > 0 (a normalisation only), ``b`` in [0, 1],
    ``beta`` > 0. The default, with a = 3, b = 0.75, beta = 1.5.
``exponential``
    p(f) = exp(-f); no parameters.
``uniform``
    Uniform on [``low``, ``high``], 0 <= low < high.
``gamma``
    Gamma with shape ``k`` > 0.
``halfnormal``
    |N(0, 1)|; no parameters.
``constant``
    P' = 1 always (no fluctuation).

Every family may be truncated to [f_min, f_max] (spec key ``truncate``, either
bound may be null for 0 / +inf). The bounds are in units of the *untruncated*
unit-mean distribution; after truncating, the distribution is rescaled to
unit mean again, so its final support (:attr:`ForceDistribution.support`) is
the truncation interval divided by the truncated mean.

Normalisation (spec key ``normalisation``): ``"unit-mean"`` (the default,
above) or ``"as-written"``. The paper writes p(f) = a (1 - b e^(-f^2)) e^(-beta f)
and divides by "P_ave" without saying whether that is the mean of p (0.97705
for its parameters) or the unit of f. ``"as-written"`` takes the second
reading for any family: the nodes are the raw variates, P' = f, and the
truncation bounds are in raw units; the mean is then the raw mean, not 1.
Both readings of a family draw the same raw variates from the same random
numbers (:attr:`ForceDistribution.stream_spec`), so they differ by the scale
factor only.

Raw and final units: a raw variate Y (raw shape parameters, no rescaling) maps
to the final variate P' = Y / ``scale``, where ``scale`` is the mean of Y
restricted to the truncation window (the plain raw mean, ``raw_mean``, if
untruncated).

All samplers are exact: rejection (mueth), numpy's generator methods, or the
inverse cdf. None is tabulated.
"""

from __future__ import annotations

import json
import math
import numbers
from collections.abc import Mapping

import numba
import numpy as np
from scipy import integrate, special

__all__ = ["DEFAULT_SPEC", "FAMILIES", "ForceDistribution", "make_distribution"]

#: Spec of the default distribution (Mueth, Jaeger & Nagel 1998 fit).
DEFAULT_SPEC = {"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}

#: Values of the spec key ``normalisation``; the first is the default (and is
#: left out of the canonical spec, so that existing specs keep their identity).
NORMALISATIONS = ("unit-mean", "as-written")

#: Family name -> default raw shape parameters (the allowed parameter keys).
FAMILIES: dict[str, dict[str, float]] = {
    "mueth": {"a": 3.0, "b": 0.75, "beta": 1.5},
    "exponential": {},
    "uniform": {"low": 0.0, "high": 2.0},
    "gamma": {"k": 2.0},
    "halfnormal": {},
    "constant": {},
}

#: A truncation window holding less probability than this is refused: the
#: rescaling and the samplers would work on rounding noise.
MIN_TRUNCATED_MASS = 1e-12

_SQRT_PI_2 = 0.5 * math.sqrt(math.pi)
_SQRT2 = math.sqrt(2.0)

# Proposals are drawn in blocks of at most this many so that the working
# arrays stay in cache; a fixed size keeps the stream a function of (state, n).
_BLOCK = 1 << 16


# ---------------------------------------------------------------------------
# Validation
# ---------------------------------------------------------------------------


def _fmt(value) -> str:
    """Value as it would be written in a config (repr for strings)."""
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e16:
        return str(int(value))
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return repr(value)


def _number(value, path: str) -> float:
    """A finite real config value as float, or ValueError naming ``path``."""
    # bool is an int subclass; `b: true` in a config is a mistake, not 1.
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{path} = {_fmt(value)}: must be a number, got {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{path} = {_fmt(value)}: must be finite")
    return value


def _check_params(family: str, params: dict[str, float], key: str) -> None:
    def fail(name, reason):
        raise ValueError(f"{key}.{name} = {_fmt(params[name])}: {reason}")

    if family == "mueth":
        if params["a"] <= 0:
            fail("a", "must be > 0")
        if not 0.0 <= params["b"] <= 1.0:
            fail("b", "must be in [0, 1] (the pdf becomes negative near f = 0 for b > 1)")
        if params["beta"] <= 0:
            fail("beta", "must be > 0")
    elif family == "uniform":
        if params["low"] < 0:
            fail("low", "must be >= 0 (forces are non-negative)")
        if params["high"] <= params["low"]:
            fail("high", f"must be > low (= {_fmt(params['low'])})")
    elif family == "gamma":
        if params["k"] <= 0:
            fail("k", "must be > 0")


def _parse_truncate(value, key: str):
    """``truncate`` config value -> (lo, hi) floats with hi possibly inf, or None."""
    path = f"{key}.truncate"
    if value is None:
        return None
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ValueError(f"{path} = {_fmt(value)}: must be a pair [f_min, f_max] (either may be null)")
    lo, hi = value
    lo = 0.0 if lo is None else lo
    hi = math.inf if hi is None else hi
    for bound, name in ((lo, "f_min"), (hi, "f_max")):
        if isinstance(bound, bool) or not isinstance(bound, numbers.Real) or math.isnan(bound):
            raise ValueError(f"{path} = {_fmt(value)}: {name} must be a number or null")
    lo, hi = float(lo), float(hi)
    if lo < 0:
        raise ValueError(f"{path} = {_fmt(value)}: f_min must be >= 0 (forces are non-negative)")
    if math.isinf(lo):
        raise ValueError(f"{path} = {_fmt(value)}: f_min must be finite")
    if not hi > lo:
        raise ValueError(f"{path} = {_fmt(value)}: f_max must be > f_min")
    if lo == 0.0 and math.isinf(hi):
        return None  # [0, inf) truncates nothing; one canonical spec for it
    return lo, hi


def _parse_spec(spec, key: str):
    if spec is None:
        spec = DEFAULT_SPEC
    elif isinstance(spec, str):
        spec = {"family": spec}
    if not isinstance(spec, Mapping):
        raise ValueError(
            f"{key} = {_fmt(spec)}: must be a mapping with a 'family' key or a family name, "
            f"got {type(spec).__name__}"
        )
    spec = dict(spec)
    choices = ", ".join(FAMILIES)
    # A mapping without a family used to mean mueth: {"b": 0.5} read as a
    # Mueth law although nothing said so. A bare family name and None (the
    # default) stay the short forms.
    if "family" not in spec:
        raise ValueError(f"{key} = {_fmt(spec)}: a mapping spec needs a 'family' key; choose one of {choices}")
    family = spec.pop("family")
    if not isinstance(family, str):
        raise ValueError(f"{key}.family = {_fmt(family)}: must be a string; choose one of {choices}")
    if family not in FAMILIES:
        raise ValueError(f"{key}.family = {family!r}: unknown; choose one of {choices}")
    truncate = _parse_truncate(spec.pop("truncate", None), key)
    normalisation = spec.pop("normalisation", NORMALISATIONS[0])
    if normalisation not in NORMALISATIONS:
        raise ValueError(
            f"{key}.normalisation = {_fmt(normalisation)}: choose one of {', '.join(NORMALISATIONS)} "
            "(rescale the nodes to unit mean, or use the density as written)"
        )
    defaults = FAMILIES[family]
    for name in spec:
        if name not in defaults:
            allowed = ", ".join(defaults) if defaults else "none"
            raise ValueError(
                f"{key}.{name} = {_fmt(spec[name])}: unknown parameter for family {family!r} "
                f"(allowed: {allowed}, truncate, normalisation)"
            )
    params = {name: _number(spec.get(name, default), f"{key}.{name}") for name, default in defaults.items()}
    _check_params(family, params, key)
    return family, params, truncate, normalisation


# ---------------------------------------------------------------------------
# Raw families: normalised pdf / cdf / sf / partial moments in raw units
# ---------------------------------------------------------------------------


def _gamma_window(s: float, x0: float, x1: float) -> float:
    """Mass of a standard Gamma(s) variate in [x0, x1] (x1 may be inf)."""
    # Difference the tail that is small on the window, so the result keeps
    # its relative precision far in either tail.
    if x0 >= s:
        return float(special.gammaincc(s, x0) - special.gammaincc(s, x1))
    return float(special.gammainc(s, x1) - special.gammainc(s, x0))


class _Raw:
    """A family in raw units. ``lo``/``hi`` bound its untruncated support."""

    lo = 0.0
    hi = math.inf

    def pdf(self, y):
        raise NotImplementedError

    def cdf(self, y):
        raise NotImplementedError

    def sf(self, y):
        raise NotImplementedError

    def moment(self, k: int, a: float, b: float) -> float:
        """Partial moment, integral of y**k pdf(y) over [a, b]."""
        raise NotImplementedError


class _Exponential(_Raw):
    def pdf(self, y):
        return np.exp(-y)

    def cdf(self, y):
        return -np.expm1(-y)

    def sf(self, y):
        return np.exp(-y)

    def ppf(self, u):
        return -np.log1p(-u)

    def isf(self, q):
        return -np.log(q)

    def moment(self, k, a, b):
        return math.factorial(k) * _gamma_window(k + 1.0, a, b)

    def draw(self, rng, n):
        return rng.standard_exponential(n)


class _Gamma(_Raw):
    def __init__(self, k):
        self.k = k
        self._log_norm = -special.gammaln(k)

    def pdf(self, y):
        with np.errstate(divide="ignore"):
            return np.exp(special.xlogy(self.k - 1.0, y) - y + self._log_norm)

    def cdf(self, y):
        return special.gammainc(self.k, y)

    def sf(self, y):
        return special.gammaincc(self.k, y)

    def ppf(self, u):
        return special.gammaincinv(self.k, u)

    def isf(self, q):
        return special.gammainccinv(self.k, q)

    def moment(self, j, a, b):
        return float(special.poch(self.k, j)) * _gamma_window(self.k + j, a, b)

    def draw(self, rng, n):
        return rng.standard_gamma(self.k, n)


class _HalfNormal(_Raw):
    def pdf(self, y):
        return math.sqrt(2.0 / math.pi) * np.exp(-0.5 * np.square(y))

    def cdf(self, y):
        return special.erf(y / _SQRT2)

    def sf(self, y):
        return special.erfc(y / _SQRT2)

    def ppf(self, u):
        return _SQRT2 * special.erfinv(u)

    def isf(self, q):
        return _SQRT2 * special.erfcinv(q)

    def moment(self, k, a, b):
        # y = sqrt(2 t) turns the half-normal moment into a Gamma((k+1)/2) window.
        s = 0.5 * (k + 1.0)
        coef = math.sqrt(2.0 / math.pi) * 2.0 ** (0.5 * (k - 1.0)) * math.gamma(s)
        return coef * _gamma_window(s, 0.5 * a * a, 0.5 * b * b)

    def draw(self, rng, n):
        return np.abs(rng.standard_normal(n))


class _Uniform(_Raw):
    def __init__(self, low, high):
        self.lo, self.hi = low, high
        self.width = high - low

    def pdf(self, y):
        y = np.asarray(y, dtype=float)
        return np.where((y >= self.lo) & (y <= self.hi), 1.0 / self.width, 0.0)

    def cdf(self, y):
        return np.clip((np.asarray(y, dtype=float) - self.lo) / self.width, 0.0, 1.0)

    def sf(self, y):
        return np.clip((self.hi - np.asarray(y, dtype=float)) / self.width, 0.0, 1.0)

    def ppf(self, u):
        return self.lo + u * self.width

    def isf(self, q):
        return self.hi - q * self.width

    def moment(self, k, a, b):
        a, b = max(a, self.lo), min(b, self.hi)
        if b <= a:
            return 0.0
        return (b ** (k + 1) - a ** (k + 1)) / ((k + 1) * self.width)

    def draw(self, rng, n):
        return self.lo + self.width * rng.random(n)


class _Mueth(_Raw):
    """p(y) = exp(-beta y) (1 - b exp(-y^2)) / Z, Z = 1/beta - b G(inf).

    G(x) = int_0^x exp(-y^2 - beta y) dy
         = sqrt(pi)/2 [erfcx(beta/2) - erfcx(x + beta/2) exp(-x^2 - beta x)],
    written with the scaled erfc so that nothing overflows for large beta and
    the upper tail keeps its relative precision.
    """

    def __init__(self, b, beta):
        self.b, self.beta = b, beta
        self.Z = 1.0 / beta - b * _SQRT_PI_2 * float(special.erfcx(0.5 * beta))
        # Z -> 0 only for b = 1 and beta -> inf, which validation cannot reach
        # for finite beta; guard anyway so a bad Z never passes silently.
        if not self.Z > 0:
            raise ValueError(f"mueth normalisation is not positive (Z = {self.Z}) for b={b}, beta={beta}")

    def pdf(self, y):
        y = np.asarray(y, dtype=float)
        return np.exp(-self.beta * y) * (1.0 - self.b * np.exp(-y * y)) / self.Z

    def cdf(self, y):
        y = np.asarray(y, dtype=float)
        beta = self.beta
        with np.errstate(over="ignore", invalid="ignore"):
            tail = special.erfcx(y + 0.5 * beta) * np.exp(-y * (y + beta))
        tail = np.where(np.isinf(y), 0.0, tail)
        gauss = _SQRT_PI_2 * (special.erfcx(0.5 * beta) - tail)
        return (-np.expm1(-beta * y) / beta - self.b * gauss) / self.Z

    def sf(self, y):
        y = np.asarray(y, dtype=float)
        beta = self.beta
        with np.errstate(over="ignore", invalid="ignore"):
            inner = 1.0 / beta - self.b * _SQRT_PI_2 * special.erfcx(y + 0.5 * beta) * np.exp(-y * y)
        inner = np.where(np.isinf(y), 1.0 / beta, inner)
        return np.exp(-beta * y) * inner / self.Z

    def moment(self, k, a, b):
        beta = self.beta
        expo = math.factorial(k) / beta ** (k + 1) * _gamma_window(k + 1.0, beta * a, beta * b)
        # The Gaussian correction lives on y <~ 6; past a + 40 it is < e^-1600.
        upper = min(b, max(a, 0.0) + 40.0)
        if upper > a:
            gauss = integrate.quad(
                lambda y: y**k * math.exp(-y * (y + beta)),
                a,
                upper,
                epsabs=1e-300,
                epsrel=1e-13,
                limit=200,
            )[0]
        else:
            gauss = 0.0
        return (expo - self.b * gauss) / self.Z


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
        missing parameters take the family defaults (:data:`FAMILIES`); a
        mapping must name its ``family``; a bare string is a family name and
        None is :data:`DEFAULT_SPEC`.
    key : str
        Config path of ``spec``, used as the prefix of error messages.

    Attributes
    ----------
    family : str
        Family name, a key of :data:`FAMILIES`.
    params : dict[str, float]
        Raw shape parameters, defaults filled.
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

    def __init__(self, spec=None, key: str = "distribution"):
        family, params, truncate, normalisation = _parse_spec(spec, key)
        self.family = family
        self._params = params
        self.truncate = truncate
        self.normalisation = normalisation
        self._key = key
        if family == "constant":
            self._init_constant(key)
        else:
            self._init_continuous(key)
        self._spec = self._canonical_spec()

    # -- construction ------------------------------------------------------

    def _init_constant(self, key):
        if self.truncate is not None:
            lo, hi = self.truncate
            if not lo <= 1.0 <= hi:
                raise ValueError(
                    f"{key}.truncate = {_fmt(self._truncate_list())}: the interval holds no "
                    f"probability mass (or less than {MIN_TRUNCATED_MASS:g}); "
                    "the constant force is 1"
                )
        self._raw = None
        self.raw_mean = self.scale = self.mass = 1.0
        self._support = (1.0, 1.0)
        self._mean, self._variance = 1.0, 0.0
        self._sampler = self._sample_constant

    def _init_continuous(self, key):
        p = self._params
        raw = {
            "mueth": lambda: _Mueth(p["b"], p["beta"]),
            "exponential": _Exponential,
            "uniform": lambda: _Uniform(p["low"], p["high"]),
            "gamma": lambda: _Gamma(p["k"]),
            "halfnormal": _HalfNormal,
        }[self.family]()
        self._raw = raw
        self.raw_mean = raw.moment(1, raw.lo, raw.hi) / self._window_mass(raw.lo, raw.hi)

        as_written = self.normalisation == "as-written"
        lo, hi = raw.lo, raw.hi
        if self.truncate is not None:
            unit = 1.0 if as_written else self.raw_mean
            lo = max(lo, self.truncate[0] * unit)
            hi = min(hi, self.truncate[1] * unit)
        self._lo, self._hi = lo, hi  # effective window in raw units
        mass = self._window_mass(lo, hi)
        if not mass >= MIN_TRUNCATED_MASS:
            raise ValueError(
                f"{key}.truncate = {_fmt(self._truncate_list())}: the interval holds no "
                f"probability mass (or less than {MIN_TRUNCATED_MASS:g})"
            )
        self.mass = mass

        m1 = raw.moment(1, lo, hi) / mass
        m2 = raw.moment(2, lo, hi) / mass
        self.scale = 1.0 if as_written else m1
        self._inv_scale = 1.0 / self.scale
        # Same product as the samplers use, so no sample rounds outside it.
        self._support = (lo * self._inv_scale, hi * self._inv_scale)
        self._mean = m1 / self.scale
        self._variance = max(m2 / (m1 * m1) - 1.0, 0.0) * self._mean**2

        if self.family == "mueth":
            self._init_mueth_sampler()
            self._sampler = self._sample_mueth
        elif self.truncate is None:
            self._sampler = self._sample_direct
        else:
            self._sampler = self._sample_inverse

    def _window_mass(self, lo, hi):
        """Raw probability of [lo, hi]; sets the cdf/sf anchors used by cdf()."""
        raw = self._raw
        if not hi > lo:
            self._upper, self._s_lo, self._s_hi, self._f_lo = False, 0.0, 0.0, 0.0
            return 0.0
        # Work from the survival side when the window sits in the upper tail:
        # F(lo) ~ 1 there and F(hi) - F(lo) would be all rounding error.
        self._s_lo = float(raw.sf(lo))
        self._s_hi = float(raw.sf(hi))  # sf() always works from this side
        self._upper = self._s_lo < 0.5
        if self._upper:
            return self._s_lo - self._s_hi
        self._f_lo = float(raw.cdf(lo))
        return float(raw.cdf(hi)) - self._f_lo

    def _init_mueth_sampler(self):
        raw = self._raw
        beta = raw.beta
        lo, hi = self._lo, self._hi
        self._prop_lo = lo
        # Proposal: exponential(beta) restricted to [lo, hi]. Unbounded above
        # it is lo + E/beta by memorylessness; bounded, inverse cdf with
        # c = 1 - exp(-beta (hi - lo)).
        self._prop_c = None if math.isinf(hi) else -math.expm1(-beta * (hi - lo))
        # Acceptance = (target mass of the window) / (proposal mass), both
        # unnormalised; it sizes the proposal blocks only.
        proposal_mass = math.exp(-beta * lo) / beta * (1.0 if self._prop_c is None else self._prop_c)
        self._accept = min(1.0, max(self.mass * raw.Z / proposal_mass, 1e-9))

    def _truncate_list(self):
        lo, hi = self.truncate
        return [lo, None if math.isinf(hi) else hi]

    def _canonical_spec(self):
        spec = {"family": self.family, **self._params}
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
    def spec_json(self) -> str:
        """:attr:`spec` as compact JSON with sorted keys (stable across runs)."""
        return json.dumps(self._spec, sort_keys=True, separators=(",", ":"), allow_nan=False)

    @property
    def label(self) -> str:
        """Short human label, e.g. ``"mueth(a=3, b=0.75, beta=1.5)[0.2, inf)"``."""
        text = self.family
        if self._params:
            text += "(" + ", ".join(f"{k}={v:g}" for k, v in self._params.items()) + ")"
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

    def pdf(self, x):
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

    def cdf(self, x):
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
        y = np.clip(x * self.scale, self._lo, self._hi)
        if self._upper:
            return np.clip((self._s_lo - self._raw.sf(y)) / self.mass, 0.0, 1.0)
        return np.clip((self._raw.cdf(y) - self._f_lo) / self.mass, 0.0, 1.0)

    def sf(self, x):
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
        y = np.clip(x * self.scale, self._lo, self._hi)
        return np.clip((self._raw.sf(y) - self._s_hi) / self.mass, 0.0, 1.0)

    # -- sampling ----------------------------------------------------------

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """Draw ``n`` independent values of P' (exact, not tabulated).

        Parameters
        ----------
        rng : numpy.random.Generator
            Source of randomness; the output is a deterministic function of
            its state and ``n`` (bit-reproducible), and the state advances.
        n : int
            Number of draws, >= 0.

        Returns
        -------
        ndarray of float64, shape (n,)
            P' in final (unit-mean) units, inside :attr:`support`.
        """
        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 0:
            raise ValueError(f"n = {n!r}: must be a non-negative integer")
        return self._sampler(rng, int(n))

    def _sample_constant(self, rng, n):
        return np.ones(n)

    def _sample_direct(self, rng, n):
        out = self._raw.draw(rng, n)
        out *= self._inv_scale
        return out

    def _sample_inverse(self, rng, n):
        u = rng.random(n)
        raw = self._raw
        if self._upper:
            # q runs over (S(hi), S(lo)]: isf keeps the far tail resolved.
            y = raw.isf(self._s_lo - u * self.mass)
        else:
            y = raw.ppf(self._f_lo + u * self.mass)
        y *= self._inv_scale
        # Rounding in ppf/isf may step just outside the window.
        return np.clip(y, self._support[0], self._support[1], out=y)

    def _sample_mueth(self, rng, n):
        """Rejection from exponential(beta) on the window, accept w.p. 1 - b exp(-y^2)."""
        out = np.empty(n)
        raw = self._raw
        inv_beta = 1.0 / raw.beta
        lo, c = self._prop_lo, self._prop_c
        bounded = c is not None
        accept = self._accept
        filled = 0
        while filled < n:
            # Oversample by ~4 sigma of the binomial count so that one block
            # usually suffices; the loop covers the rest.
            m = (n - filled) / accept
            m = int(min(_BLOCK, m + 4.0 * math.sqrt(m) + 16))
            # Unbounded window: E ~ exponential (numpy's ziggurat, the fast
            # path); bounded: a uniform for the inverse cdf.
            p = rng.random(m) if bounded else rng.standard_exponential(m)
            u = rng.random(m)
            filled = _mueth_accept(
                p, u, bounded, lo, c if bounded else 0.0, inv_beta, raw.b,
                self._inv_scale, self._support[1], out, filled,
            )  # fmt: skip
        return out


@numba.njit(cache=True, nogil=True)
def _mueth_accept(p, u, bounded, lo, c, inv_beta, b, inv_scale, hi, out, filled):
    """Accept/reject one block of proposals into ``out[filled:]``; new fill count.

    The store is unconditional and the counter advances by the test result:
    acceptance is ~50 % and a data-dependent branch would mispredict half the
    time. A rejected value written at ``out[filled]`` is overwritten next.
    """
    n = out.size
    for j in range(p.size):
        if bounded:
            y = lo - math.log1p(-c * p[j]) * inv_beta
        else:
            y = lo + p[j] * inv_beta
        # (hi - lo) c rounding may put a proposal a hair above hi.
        out[filled] = min(y * inv_scale, hi)
        filled += u[j] > b * math.exp(-y * y)
        if filled == n:
            break
    return filled


def make_distribution(spec=None, key: str = "distribution") -> ForceDistribution:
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
    return ForceDistribution(spec, key=key)
