"""The force families: one class each, and the registry that names them.

A family is a law of a raw force variate Y >= 0 with its own parameters, in
raw units (before :class:`stickslip.forces.distributions.ForceDistribution` truncates and
rescales it). Each family class holds everything particular to it: its name
in a spec, its parameters and their defaults and checks, its pdf, cdf and
survival function, its partial moments, its exact sampler and its
small-force exponent. Defining a subclass with a ``name`` registers it in
:data:`FAMILIES`; that is all a new family needs (plus its tests).

Families (config name -> raw parameters):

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
    ``|N(0, 1)|``; no parameters.
``constant``
    P' = 1 always (no fluctuation).
``empirical``
    A density built from a data file (:mod:`stickslip.forces.empirical`).

Explained in docs/guide/forces.md.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Mapping
from typing import ClassVar

import numpy as np
from scipy import special

__all__ = ["FAMILIES", "Family", "config_number", "config_text"]

#: Family name -> family class, in the order the classes are defined.
FAMILIES: dict[str, type[Family]] = {}

_SQRT_PI_2 = 0.5 * math.sqrt(math.pi)
_SQRT2 = math.sqrt(2.0)

# Proposals are drawn in blocks of at most this many so that the working
# arrays stay in cache; a fixed size keeps the stream a function of (state, n).
_BLOCK = 1 << 16


def config_text(value) -> str:
    """Value as it would be written in a config (repr for strings)."""
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e16:
        return str(int(value))
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(config_text(v) for v in value) + "]"
    return repr(value)


def config_number(value, path: str) -> float:
    """A finite real config value as float, or ValueError naming ``path``."""
    # bool is an int subclass; `b: true` in a config is a mistake, not 1.
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{path} = {config_text(value)}: must be a number, got {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{path} = {config_text(value)}: must be finite")
    return value


def _gamma_window(s: float, x0: float, x1: float) -> float:
    """Mass of a standard Gamma(s) variate in [x0, x1] (x1 may be inf)."""
    # Difference the tail that is small on the window, so the result keeps
    # its relative precision far in either tail.
    if x0 >= s:
        return float(special.gammaincc(s, x0) - special.gammaincc(s, x1))
    return float(special.gammainc(s, x1) - special.gammainc(s, x0))


def _gauss_moment(k: int, beta: float, a: float, b: float) -> float:
    """int_a^b y^k exp(-y (y + beta)) dy for 0 <= a, by adaptive quadrature."""
    # The integrand is positive and past a + 40 below e^-1600 of its value at a.
    upper = min(b, max(a, 0.0) + 40.0)
    if not upper > a:
        return 0.0
    # Imported here, not with the module: scipy.integrate brings scipy.optimize
    # and scipy.sparse with it, a large part of the start of every process that
    # imports the forces, and some of them (the fits, the figures, the
    # comparison) never take a partial moment of this family.
    from scipy import integrate

    value, _error = integrate.quad(
        lambda y: y**k * math.exp(-y * (y + beta)), a, upper, epsabs=1e-300, epsrel=1e-13, limit=200
    )
    return value


class Family:
    """A family of raw force laws; subclasses with a ``name`` are registered.

    Attributes
    ----------
    name : str
        The ``family`` of a spec.
    parameters : dict[str, float]
        Parameter names and their defaults (the allowed keys of a spec).
    point_mass : float or None
        For a degenerate family, the one raw value it takes; None otherwise.
    reads_data : bool
        Whether a spec names a data file (the law then has no defaults).
    bounds : dict[str, tuple[float, float]]
        Parameter name -> (lowest, highest) accepted, checked by :meth:`parse`
        after :meth:`check`; a value outside is refused naming its key and
        the reason (``bounds_reasons``).
    linear_between_breakpoints : bool
        Whether the pdf is exactly linear between consecutive
        :meth:`breakpoints` (and the window's ends): the table sampler then
        draws each cell's wedge as an exact triangle, with no rejection and
        no evaluation of the pdf.

    An instance is the law at given parameters: ``lo``/``hi`` bound its
    untruncated support in raw units; ``pdf``, ``cdf``, ``sf``, ``ppf``,
    ``isf`` and ``moment`` describe it; ``draw`` (optional) samples it
    untruncated; ``breakpoints`` (optional) names where the pdf jumps, for
    the table sampler of force stream 2 (:mod:`stickslip.forces.table_sampler`),
    which otherwise uses only ``pdf``, ``cdf``, ``sf`` and, for the tail
    beyond its table, ``window_sampler`` or ``ppf``/``isf``.
    """

    name: ClassVar[str] = ""
    parameters: ClassVar[dict[str, float]] = {}
    point_mass: ClassVar[float | None] = None
    reads_data: ClassVar[bool] = False
    linear_between_breakpoints: ClassVar[bool] = False
    #: Parameter name -> (lowest, highest) value accepted, both included: where
    #: the family's moments and samplers were measured to hold in double
    #: precision (each family says why). config/schema.yaml repeats them.
    bounds: ClassVar[dict[str, tuple[float, float]]] = {}
    #: Parameter name -> (why not below, why not above) its :attr:`bounds`, for the message.
    bounds_reasons: ClassVar[dict[str, tuple[str, str]]] = {}
    lo = 0.0
    hi = math.inf

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.name:
            FAMILIES[cls.name] = cls

    # -- the spec ----------------------------------------------------------

    @classmethod
    def parse(cls, spec: Mapping, key: str) -> dict:
        """Parameters from the family's keys of a spec (family, truncate, normalisation removed).

        Parameters
        ----------
        spec : mapping
            The spec's remaining keys.
        key : str
            Config path of the spec, the prefix of error messages.

        Returns
        -------
        dict
            Every parameter, defaults filled, in the canonical form that
            :attr:`stickslip.forces.distributions.ForceDistribution.spec` records.
        """
        defaults = cls.parameters
        for name in spec:
            if name not in defaults:
                allowed = ", ".join(defaults) if defaults else "none"
                raise ValueError(
                    f"{key}.{name} = {config_text(spec[name])}: unknown parameter for family {cls.name!r} "
                    f"(allowed: {allowed}, truncate, normalisation)"
                )
        params = {name: config_number(spec.get(name, default), f"{key}.{name}") for name, default in defaults.items()}

        def fail(name, reason):
            raise ValueError(f"{key}.{name} = {config_text(params[name])}: {reason}")

        cls.check(params, fail)
        for name, (low, high) in cls.bounds.items():
            if not low <= params[name] <= high:
                below, above = cls.bounds_reasons[name]
                fail(name, f"must be in [{low:g}, {high:g}]; {below if params[name] < low else above}")
        return params

    @classmethod
    def check(cls, params: dict, fail: Callable[[str, str], None]) -> None:
        """Refuse parameters out of range: ``fail(name, reason)`` raises."""

    @classmethod
    def identity(cls, params: dict) -> dict:
        """The parameters that name the law in file names (all of them, unless a family abbreviates)."""
        return params

    @classmethod
    def table(cls, params: dict) -> dict | None:
        """The bulky part of the parameters, stored apart (:mod:`stickslip.forces.tables`); None for a family with none.

        Returns
        -------
        dict or None
            ``sha256`` (hex) of the part and its arrays by parameter name.
            The records of a law (rule parameters, stamps, attributes) hold
            the parameters without those arrays and with ``table``, the
            sha256, instead (:attr:`stickslip.forces.distributions.ForceDistribution.compact_spec`).
        """
        return None

    @classmethod
    def describe(cls, params: dict) -> str:
        """Short text of the parameters for labels, e.g. ``"(k=2)"``."""
        return "(" + ", ".join(f"{k}={v:g}" for k, v in params.items()) + ")" if params else ""

    @classmethod
    def build(cls, params: dict) -> Family:
        """The law at ``params`` (as returned by :meth:`parse`)."""
        return cls(**params)

    # -- the law -----------------------------------------------------------

    def pdf(self, y):
        raise NotImplementedError

    def cdf(self, y):
        raise NotImplementedError

    def sf(self, y):
        raise NotImplementedError

    def ppf(self, u):
        raise NotImplementedError

    def isf(self, q):
        raise NotImplementedError

    def moment(self, k: int, a: float, b: float) -> float:
        """Partial moment, integral of y**k pdf(y) over [a, b]."""
        raise NotImplementedError

    draw: Callable | None = None

    def breakpoints(self, lo: float, hi: float):
        """Raw forces in (lo, hi) where the pdf may jump or kink, for the table sampler.

        The table sampler (:mod:`stickslip.forces.table_sampler`, stream 2) finds the
        extrema of a smooth pdf by itself; a family whose pdf is piecewise
        (jumps between bins) names the joins here. Default: none.

        Returns
        -------
        array_like of float
        """
        return ()

    def window_sampler(self, window, inv_scale: float, support_high: float):
        """A sampler of the law on a window, or None for the wrapper's inverse cdf.

        Parameters
        ----------
        window : stickslip.forces.distributions.Window
            The raw window [lo, hi] and its mass.
        inv_scale : float
            Final units per raw unit.
        support_high : float
            Upper end of the support in final units (samples are clipped to it).

        Returns
        -------
        callable (rng, n) -> ndarray, or None
        """
        return None

    def small_force_exponent(self) -> tuple[float | None, str]:
        """K of p(f) ~ f^(k-1) at f -> 0 and how it was found (None: no power law)."""
        raise ValueError(f"no small-force exponent for family {self.name!r}")


class Mueth(Family):
    """p(y) = exp(-beta y) (1 - b exp(-y^2)) / Z, Z = 1/beta - b G(inf).

    G(x) = int_0^x exp(-y^2 - beta y) dy
         = sqrt(pi)/2 [erfcx(beta/2) - erfcx(x + beta/2) exp(-x^2 - beta x)],
    written with the scaled erfc so that nothing overflows for large beta and
    the upper tail keeps its relative precision.
    """

    name = "mueth"
    parameters = {"a": 3.0, "b": 0.75, "beta": 1.5}
    # Below 1e-100 the second raw moment 2/beta^3 overflows (beta = 1e-300
    # divided by zero). Above 100 the quadrature of the Gaussian factor's
    # moments, over [0, 40], misses the peak of width 1/beta (from beta = 1e4
    # the unit-mean law's variance came out 0 and the samples' mean 0.25,
    # silently; beta = 1e300 overflowed), and with b near 1 the exact
    # sampler's acceptance, about 1 - b + 12 b / beta^2, falls towards 1e-3.
    # Measured at both bounds: the variance matches an independent
    # quadrature and both streams' samples match the cdf.
    bounds = {"beta": (1e-100, 100.0)}
    bounds_reasons = {
        "beta": (
            "below, the law's moments overflow in double precision",
            "above, the quadrature of the moments misses the density's narrow peak and the unit-mean "
            "rescaling comes out wrong",
        )
    }

    @classmethod
    def check(cls, params, fail):
        if params["a"] <= 0:
            fail("a", "must be > 0")
        if not 0.0 <= params["b"] <= 1.0:
            fail("b", "must be in [0, 1] (the pdf becomes negative near f = 0 for b > 1)")
        if params["beta"] <= 0:
            fail("beta", "must be > 0")

    @classmethod
    def build(cls, params):
        # a only normalises the density as written; the normalised law has no use for it.
        return cls(params["b"], params["beta"])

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
        return (expo - self.b * _gauss_moment(k, beta, a, b)) / self.Z

    def small_force_exponent(self):
        # a (1 - b e^(-f^2)) e^(-beta f): p(0) = a (1 - b) > 0 unless b = 1, where 1 - e^(-f^2) ~ f^2
        if self.b < 1.0:
            return 1.0, "mueth with b < 1: p(0) = a (1 - b) > 0"
        return 3.0, "mueth with b = 1: p(f) ~ a f^2 at 0"

    def window_sampler(self, window, inv_scale, support_high):
        """Rejection from exponential(beta) on the window, accept w.p. 1 - b exp(-y^2)."""
        beta, b = self.beta, self.b
        lo, hi = window.lo, window.hi
        # Proposal: exponential(beta) restricted to [lo, hi]. Unbounded above
        # it is lo + E/beta by memorylessness; bounded, inverse cdf with
        # c = 1 - exp(-beta (hi - lo)).
        c = None if math.isinf(hi) else -math.expm1(-beta * (hi - lo))
        # Acceptance = (target mass of the window) / (proposal mass), both
        # unnormalised; it sizes the proposal blocks only.
        proposal_mass = math.exp(-beta * lo) / beta * (1.0 if c is None else c)
        accept = min(1.0, max(window.mass * self.Z / proposal_mass, 1e-9))
        bounded = c is not None
        inv_beta = 1.0 / beta

        def sample(rng, n):
            # The compiled loop, imported where forces are drawn: a distribution is
            # built wherever its laws are read (every plan, the analysis jobs), and
            # those need no numba.
            from .mueth_kernel import mueth_accept

            out = np.empty(n)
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
                filled = mueth_accept(
                    p,
                    u,
                    bounded,
                    lo,
                    c if bounded else 0.0,
                    inv_beta,
                    b,
                    inv_scale,
                    support_high,
                    out,
                    filled,
                )
            return out

        return sample


class Exponential(Family):
    name = "exponential"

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

    def small_force_exponent(self):
        return 1.0, "exponential: p(0) > 0"


class Uniform(Family):
    name = "uniform"
    parameters = {"low": 0.0, "high": 2.0}
    # The second moment is (high^3 - low^3) / (3 (high - low)): high^3 must
    # be a normal double, so high within 1e+-100 (high = 1e-300 divided by
    # zero, 1e150 and 1e300 overflowed). The unit-mean law depends only on
    # low/high, so the bounds cost nothing but the units.
    bounds = {"low": (0.0, 1e100), "high": (1e-100, 1e100)}
    bounds_reasons = dict.fromkeys(
        ("low", "high"),
        (
            "the moments take high^3, which would underflow (the unit-mean law depends on low/high only)",
            "the moments take high^3, which would overflow (the unit-mean law depends on low/high only)",
        ),
    )

    @classmethod
    def check(cls, params, fail):
        if params["low"] < 0:
            fail("low", "must be >= 0 (forces are non-negative)")
        if params["high"] <= params["low"]:
            fail("high", f"must be > low (= {config_text(params['low'])})")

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

    def small_force_exponent(self):
        return 1.0, "uniform: p(0) > 0"


class Gamma(Family):
    name = "gamma"
    parameters = {"k": 2.0}
    # Above 1e5 the pdf, exp((k-1) log y - y - log Gamma(k)), loses k log k
    # times the rounding of its terms: 3.7e-10 of itself at k = 1e6 and 2e-8
    # at 1e7, beyond the table sampler's slack (1e-9); at k = 1e15 the
    # table sampler's construction did not finish. Below 1e-6 the unit-mean law's
    # variance 1/k passes 1e6 and all but about 700 k of its forces are below
    # 1e-300, zero in double precision; from k = 1e-200 its moments divided by
    # zero. Measured at both bounds: the variance is 1/k and both streams'
    # samples match the cdf.
    bounds = {"k": (1e-6, 1e5)}
    bounds_reasons = {
        "k": (
            "below, almost every force is below the smallest double and the variance 1/k passes 1e6",
            "above, the pdf loses more than 1e-9 of itself to rounding, the table sampler's slack",
        )
    }

    @classmethod
    def check(cls, params, fail):
        if params["k"] <= 0:
            fail("k", "must be > 0")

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

    def small_force_exponent(self):
        return float(self.k), "gamma: p(f) ~ f^(k-1) at 0"


class HalfNormal(Family):
    name = "halfnormal"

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

    def small_force_exponent(self):
        return 1.0, "halfnormal: p(0) > 0"


class ConstantForce(Family):
    """P' = 1: a point mass, no fluctuation."""

    name = "constant"
    point_mass = 1.0
