"""Tests of stickslip.forces.distributions: exactness of the samplers, moments, validation.

Every sampler test runs on both force stream versions (:data:`STREAMS`): the
family's own samplers (1) and the table sampler (2). Statistical tolerances
come from the sampling distribution of the statistic (standard errors from
the exact moments), never from guesses; every random test uses a fixed
seed, so it is deterministic.
"""

from __future__ import annotations

import functools
import itertools
import json
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from quadrature import piecewise_integrals
from runs import REPO
from scipy import integrate, stats

from stickslip.forces.distributions import DEFAULT_SPEC, FAMILIES, STREAMS, ForceDistribution, make_distribution

N = 10**6
# Two-sided 4-sigma band: a correct sampler fails it with probability 6e-5.
Z_BAND = 4.0
# Relative accuracy asked of quad on these smooth integrands; well above
# what it reaches, far below any effect the tests look for.
QUAD_TOL = 1e-9

CASES = {
    "mueth": DEFAULT_SPEC,
    "mueth-b1": {"family": "mueth", "b": 1.0},
    "exponential": {"family": "exponential"},
    "uniform": {"family": "uniform"},
    "uniform-shifted": {"family": "uniform", "low": 0.5, "high": 3.0},
    "gamma": {"family": "gamma"},
    "gamma-k0.7": {"family": "gamma", "k": 0.7},
    "halfnormal": {"family": "halfnormal"},
    "mueth-trunc-both": {"family": "mueth", "truncate": [0.2, 3.0]},
    "mueth-trunc-low": {"family": "mueth", "truncate": [0.2, None]},
    "gamma-trunc": {"family": "gamma", "k": 2.0, "truncate": [0.5, 2.0]},
    "exponential-trunc-high": {"family": "exponential", "truncate": [None, 3.0]},
    "exponential-far-tail": {"family": "exponential", "truncate": [20.0, None]},
    "halfnormal-trunc": {"family": "halfnormal", "truncate": [0.5, 2.5]},
    # 10^4 samples of the Mueth density: 1000 quantile bins, the density jumps between them.
    "empirical": {"family": "empirical", "file": str(REPO / "config/data/mueth-samples.txt")},
    "empirical-trunc": {
        "family": "empirical",
        "file": str(REPO / "config/data/mueth-samples.txt"),
        "truncate": [0.3, 2.5],
    },
}
ANALYTIC = [name for name in CASES if not name.startswith("empirical")]


def _quad(f, lo, hi, points=None):
    val, _err = integrate.quad(f, lo, hi, epsabs=1e-13, epsrel=1e-12, limit=400, points=points)
    return val


def _pieces(d):
    """Integration intervals over the support, split where the pdf may kink."""
    lo, hi = d.support
    if d.family == "empirical":
        # The density jumps at every bin edge: one piece per bin.
        edges = np.clip(np.asarray(d.spec["edges"]) / d.scale, lo, hi)
        return [(a, b) for a, b in itertools.pairwise(edges) if b > a]
    if math.isinf(hi):
        # Finite first piece so quad resolves the bulk before the infinite map.
        mid = lo + 10.0
        return [(lo, mid), (mid, math.inf)]
    return [(lo, hi)]


def _piece_integrals(d, f, pieces):
    """The integral of ``f`` over each piece (lo, hi): on an empirical law's bins exactly (quadrature.py), else quad."""
    if d.family != "empirical":
        return np.array([_quad(f, a, b) for a, b in pieces])
    return piecewise_integrals(f, *np.array(pieces, dtype=float).T)


def _integral(d, f):
    return float(_piece_integrals(d, f, _pieces(d)).sum())


def _central_moment(d, k):
    return _integral(d, lambda x: (x - 1.0) ** k * d.pdf(x))


_STREAM_CASES = [(name, stream) for stream in STREAMS for name in CASES]


@functools.cache
def _sampled(name):
    """The one distribution of a case that the sampling tests draw from: its tables are built once, then reused."""
    return make_distribution(CASES[name])


@pytest.fixture(scope="module", params=list(CASES))
def law(request):
    """A case's distribution: for what its pdf and cdf say, the same on every stream."""
    return make_distribution(CASES[request.param])


@pytest.fixture(scope="module", params=_STREAM_CASES, ids=[f"{n}-stream{s}" for n, s in _STREAM_CASES])
def case(request):
    name, stream = request.param
    d = _sampled(name)
    # A seed per case keeps cases independent of each other's order.
    seed = [ord(c) for c in name]
    x = d.sample(np.random.default_rng(seed), N, stream=stream)
    return d, x


# ---------------------------------------------------------------------------
# Exactness against the object's own pdf / cdf, and of those against each other
# ---------------------------------------------------------------------------


def test_sample_shape_and_support(case):
    d, x = case
    assert x.shape == (N,) and x.dtype == np.float64
    lo, hi = d.support
    assert x.min() >= lo and x.max() <= hi


def _ks_pvalue(x, cdf):
    """scipy.stats.kstest(x, cdf).pvalue, to the bit: the two-sided statistic, then the exact law of it (kstwo).

    kstest's own bookkeeping costs more than the statistic on 10^6 values, for every case of the file.
    """
    y = cdf(np.sort(x))
    n = y.size
    statistic = max((np.arange(1, n + 1) / n - y).max(), (y - np.arange(n) / n).max())
    return stats.kstwo.sf(statistic, n)


def test_ks_pvalue_is_kstests():
    x = np.random.default_rng(5).exponential(size=20_000) * 1.01  # a little off: a p-value well inside (0, 1)
    assert _ks_pvalue(x, stats.expon.cdf) == stats.kstest(x, stats.expon.cdf).pvalue


def test_kstest_against_cdf(case):
    d, x = case
    assert _ks_pvalue(x, d.cdf) > 1e-3


def test_sample_mean_and_variance(case):
    d, x = case
    var = d.variance
    m4 = _central_moment(d, 4)
    se_mean = math.sqrt(var / N)
    se_var = math.sqrt((m4 - var**2) / N)
    assert abs(x.mean() - d.mean) < Z_BAND * se_mean
    assert abs(x.var() - var) < Z_BAND * se_var


def test_mean_is_one(law):
    d = law
    assert d.mean == pytest.approx(1.0, abs=1e-10)
    assert _integral(d, lambda x: x * d.pdf(x)) == pytest.approx(1.0, abs=QUAD_TOL)


def test_pdf_normalised_and_variance_by_quad(law):
    d = law
    assert _integral(d, d.pdf) == pytest.approx(1.0, abs=QUAD_TOL)
    assert _central_moment(d, 2) == pytest.approx(d.variance, rel=QUAD_TOL, abs=QUAD_TOL)


def test_cdf_is_integral_of_pdf(law):
    d = law
    lo, hi = d.support
    top = hi if math.isfinite(hi) else lo + 8.0
    pieces = _pieces(d)
    # Each whole piece integrated once (an empirical law has a piece per bin); only the piece holding x again.
    whole = _piece_integrals(d, d.pdf, pieces)
    for x in np.linspace(lo, top, 9)[1:]:
        below = sum(
            w if b <= x else _piece_integrals(d, d.pdf, [(a, x)])[0] for (a, b), w in zip(pieces, whole) if a < x
        )
        assert d.cdf(x) == pytest.approx(below, abs=QUAD_TOL)
    # Outside the support the cdf is exactly 0 / 1 and the pdf 0.
    assert d.cdf(lo - 1e-3) == 0.0 and d.pdf(lo - 1e-3) == 0.0
    assert d.cdf(hi) == 1.0 and d.cdf(np.inf) == 1.0
    if math.isfinite(hi):
        assert d.pdf(hi + 1e-3) == 0.0
    xs = np.linspace(lo, top, 101)
    assert np.all(np.diff(d.cdf(xs)) >= 0)
    np.testing.assert_allclose(d.sf(xs), 1.0 - d.cdf(xs), atol=1e-14)


def test_pdf_cdf_vectorised(law):
    d = law
    xs = np.linspace(0.0, 4.0, 12).reshape(3, 4)
    assert d.pdf(xs).shape == (3, 4) and d.cdf(xs).shape == (3, 4)
    np.testing.assert_array_equal(d.cdf(xs)[1], [float(d.cdf(v)) for v in xs[1]])


# ---------------------------------------------------------------------------
# The default distribution, against independent formulas
# ---------------------------------------------------------------------------


def _mueth_raw(f, a=3.0, b=0.75, beta=1.5):
    return a * (1.0 - b * np.exp(-f * f)) * np.exp(-beta * f)


def test_default_moments():
    d = make_distribution(None)
    assert d.spec == DEFAULT_SPEC
    assert d.mean == pytest.approx(1.0, abs=1e-12)
    assert d.variance == pytest.approx(0.63882, abs=1e-4)
    assert d.raw_mean == pytest.approx(0.97705, abs=1e-5)
    assert d.scale == d.raw_mean
    assert d.support == (0.0, math.inf)


def test_default_against_raw_formula():
    # Moments of a (1 - b e^{-f^2}) e^{-beta f} straight from the paper's
    # formula (including a), independent of the module's closed forms.
    z = _quad(_mueth_raw, 0, math.inf)
    m1 = _quad(lambda f: f * _mueth_raw(f), 0, math.inf) / z
    m2 = _quad(lambda f: f * f * _mueth_raw(f), 0, math.inf) / z
    d = make_distribution(DEFAULT_SPEC)
    assert d.raw_mean == pytest.approx(m1, rel=1e-11)
    assert d.variance == pytest.approx(m2 / m1**2 - 1.0, rel=1e-11)
    x = np.linspace(0.0, 6.0, 25)
    np.testing.assert_allclose(d.pdf(x), m1 * _mueth_raw(m1 * x) / z, rtol=1e-12)


def test_truncation_units():
    # Bounds are in units of the untruncated unit-mean law, then rescaled.
    d = make_distribution({"family": "mueth", "truncate": [0.2, 3]})
    assert d.truncate == (0.2, 3.0)
    lo, hi = d.support
    assert lo == pytest.approx(0.2 * d.raw_mean / d.scale, rel=1e-15)
    assert hi == pytest.approx(3.0 * d.raw_mean / d.scale, rel=1e-15)
    full = make_distribution(None)
    assert d.mass == pytest.approx(full.cdf(3.0) - full.cdf(0.2), rel=1e-13)
    # Same shape as the untruncated pdf on the window, renormalised.
    x = np.linspace(lo, hi, 7)
    np.testing.assert_allclose(
        d.pdf(x), full.pdf(x * d.scale / d.raw_mean) * (d.scale / d.raw_mean) / d.mass, rtol=1e-12
    )


def test_far_tail_truncation_keeps_precision():
    # F(lo) = 1 - 2e-9 here; a cdf-side inverse would keep ~7 digits only.
    d = make_distribution({"family": "exponential", "truncate": [20, None]})
    assert d.scale == pytest.approx(21.0, rel=1e-12)
    assert d.variance == pytest.approx(1.0 / 21.0**2, rel=1e-9)
    x = d.sample(np.random.default_rng(3), 10**5)
    # (x*21 - 20) is a unit exponential, resolved well below 1e-7.
    assert stats.kstest(x * 21.0 - 20.0, "expon").pvalue > 1e-3
    assert np.sort(x * 21.0 - 20.0)[:10].min() < 1e-4


def test_uniform_shifted_support():
    d = make_distribution({"family": "uniform", "low": 1, "high": 3})
    assert d.support == (0.5, 1.5)
    assert d.variance == pytest.approx(1.0 / 12.0, rel=1e-14)


# ---------------------------------------------------------------------------
# Constant
# ---------------------------------------------------------------------------


def test_constant():
    d = make_distribution({"family": "constant"})
    x = d.sample(np.random.default_rng(0), 1000)
    np.testing.assert_array_equal(x, np.ones(1000))
    assert d.variance == 0.0 and d.mean == 1.0 and d.support == (1.0, 1.0)
    np.testing.assert_array_equal(d.cdf([0.5, 1.0, 2.0]), [0.0, 1.0, 1.0])
    assert d.label == "constant"
    # Truncation containing 1 is allowed and changes nothing.
    assert make_distribution({"family": "constant", "truncate": [0.5, 2]}).variance == 0.0


# ---------------------------------------------------------------------------
# Spec, label, reproducibility
# ---------------------------------------------------------------------------


def test_spec_canonical_and_roundtrip():
    for spec in (CASES[name] for name in ANALYTIC):
        d = make_distribution(spec)
        s = d.spec
        json.dumps(s, allow_nan=False)
        assert set(s) - {"family", "truncate"} == set(FAMILIES[d.family].parameters)
        assert all(isinstance(v, float) for k, v in s.items() if k not in ("family", "truncate"))
        assert make_distribution(s) == d and make_distribution(s).spec == s
    assert make_distribution({"family": "mueth", "b": 1}).spec == {"family": "mueth", "a": 3.0, "b": 1.0, "beta": 1.5}
    # [0, inf) truncates nothing: same canonical spec as no truncation.
    assert make_distribution({"family": "mueth", "truncate": [None, None]}).spec == DEFAULT_SPEC
    assert make_distribution({"family": "gamma", "truncate": [0, float("inf")]}).truncate is None
    assert make_distribution({"family": "mueth", "truncate": [0.2, float("inf")]}).spec["truncate"] == [0.2, None]
    assert make_distribution("exponential").spec == {"family": "exponential"}
    d = make_distribution(None)
    assert make_distribution(d) is d
    assert isinstance(d, ForceDistribution)


def test_labels():
    assert make_distribution(None).label == "mueth(a=3, b=0.75, beta=1.5)"
    assert (
        make_distribution({"family": "mueth", "truncate": [0.2, None]}).label
        == "mueth(a=3, b=0.75, beta=1.5)[0.2, inf)"
    )
    assert make_distribution({"family": "gamma", "truncate": [0.5, 2]}).label == "gamma(k=2)[0.5, 2]"
    assert make_distribution("halfnormal").label == "halfnormal"


@pytest.mark.parametrize("stream", list(STREAMS))
@pytest.mark.parametrize("name", list(CASES))
def test_bit_reproducible(name, stream):
    # The object the other sampling tests drew from: what it built or kept then changes no draw.
    d = _sampled(name)
    a = d.sample(np.random.default_rng(12345), 50_001, stream)
    b = d.sample(np.random.default_rng(12345), 50_001, stream)
    np.testing.assert_array_equal(a, b)
    # A fresh object builds the same tables.
    fresh = make_distribution(CASES[name]).sample(np.random.default_rng(12345), 50_001, stream)
    np.testing.assert_array_equal(a, fresh)
    c = d.sample(np.random.default_rng(54321), 50_001, stream)
    assert not np.array_equal(a, c)


@pytest.mark.parametrize("stream", list(STREAMS))
def test_sample_edge_sizes(stream):
    d = make_distribution(None)
    rng = np.random.default_rng(0)
    assert d.sample(rng, 0, stream).shape == (0,)
    assert d.sample(rng, np.int64(3), stream).shape == (3,)
    with pytest.raises(ValueError, match="n = -1"):
        d.sample(rng, -1, stream)
    with pytest.raises(TypeError, match="Generator"):
        d.sample(np.random.RandomState(0), 3, stream)


@pytest.mark.parametrize("stream", [0, 3, 1.0, "2", True, None])
def test_unknown_stream_is_refused_by_name(stream):
    with pytest.raises(ValueError, match=r"stream = .*: choose a force stream version \(1: .*; 2: "):
        make_distribution(None).sample(np.random.default_rng(0), 3, stream)


@pytest.mark.parametrize("stream", list(STREAMS))
def test_low_acceptance_still_exact(stream):
    # b = 1 on a window at f ~ 0, where the acceptance 1 - e^{-f^2} is ~1e-3.
    d = make_distribution({"family": "mueth", "b": 1.0, "truncate": [0, 0.05]})
    x = d.sample(np.random.default_rng(7), 20_000, stream)
    assert stats.kstest(x, d.cdf).pvalue > 1e-3


@settings(max_examples=25, deadline=None)
@given(
    b=st.floats(0.0, 1.0),
    beta=st.floats(0.05, 20.0),
    lo=st.one_of(st.none(), st.floats(0.0, 2.0)),
    width=st.one_of(st.none(), st.floats(0.1, 5.0)),
)
def test_mueth_moments_property(b, beta, lo, width):
    hi = None if width is None else (lo or 0.0) + width
    d = make_distribution({"family": "mueth", "b": b, "beta": beta, "truncate": [lo, hi]})
    assert d.mean == pytest.approx(1.0, abs=1e-12)
    assert _integral(d, d.pdf) == pytest.approx(1.0, abs=1e-8)
    assert _integral(d, lambda x: x * d.pdf(x)) == pytest.approx(1.0, abs=1e-8)
    assert _central_moment(d, 2) == pytest.approx(d.variance, rel=1e-8, abs=1e-10)


# ---------------------------------------------------------------------------
# Validation
# ---------------------------------------------------------------------------

BAD = [
    ({"family": "mueth", "b": 1.5}, "distribution.b = 1.5: must be in [0, 1] (the pdf becomes negative"),
    ({"family": "mueth", "b": -0.1}, "distribution.b = -0.1: must be in [0, 1]"),
    ({"family": "foo"}, "distribution.family = 'foo': unknown; choose one of mueth, exponential"),
    ({"family": 3}, "distribution.family = 3: must be a string"),
    ({"family": "uniform", "truncate": [5, 6]}, "distribution.truncate = [5, 6]: the interval holds no probability"),
    ({"family": "exponential", "truncate": [60, 61]}, "distribution.truncate = [60, 61]: the interval holds"),
    ({"family": "constant", "truncate": [2, 3]}, "distribution.truncate = [2, 3]: the interval holds no"),
    ({"family": "mueth", "beta": -1}, "distribution.beta = -1: must be > 0"),
    ({"family": "mueth", "beta": 0}, "distribution.beta = 0: must be > 0"),
    ({"family": "mueth", "a": 0}, "distribution.a = 0: must be > 0"),
    ({"family": "gamma", "k": -2}, "distribution.k = -2: must be > 0"),
    ({"family": "uniform", "low": -1}, "distribution.low = -1: must be >= 0"),
    ({"family": "uniform", "low": 2, "high": 1}, "distribution.high = 1: must be > low (= 2)"),
    ({"family": "exponential", "k": 2}, "distribution.k = 2: unknown parameter for family 'exponential'"),
    ({"family": "mueth", "k": 2}, "distribution.k = 2: unknown parameter for family 'mueth' (allowed: a, b"),
    ({"family": "mueth", "b": "x"}, "distribution.b = 'x': must be a number"),
    ({"family": "mueth", "b": True}, "distribution.b = True: must be a number"),
    ({"family": "mueth", "b": None}, "distribution.b = None: must be a number"),
    ({"family": "mueth", "beta": float("nan")}, "distribution.beta = nan: must be finite"),
    ({"family": "mueth", "beta": float("inf")}, "distribution.beta = inf: must be finite"),
    ({"family": "mueth", "truncate": "abc"}, "distribution.truncate = 'abc': must be a pair"),
    ({"family": "mueth", "truncate": [1]}, "distribution.truncate = [1]: must be a pair"),
    ({"family": "mueth", "truncate": [2, 1]}, "distribution.truncate = [2, 1]: f_max must be > f_min"),
    ({"family": "mueth", "truncate": [1, 1]}, "distribution.truncate = [1, 1]: f_max must be > f_min"),
    ({"family": "mueth", "truncate": [-1, 2]}, "distribution.truncate = [-1, 2]: f_min must be >= 0"),
    ({"family": "mueth", "truncate": ["a", 2]}, "distribution.truncate = ['a', 2]: f_min must be a number"),
    (3, "distribution = 3: must be a mapping"),
    # A mapping must name its family (it used to mean mueth silently).
    ({"b": 0.5}, "distribution = {'b': 0.5}: a mapping spec needs a 'family' key; choose one of mueth"),
    ({}, "distribution = {}: a mapping spec needs a 'family' key"),
]


@pytest.mark.parametrize("spec, message", BAD, ids=[f"{i}-{m.split(':')[0]}" for i, (_, m) in enumerate(BAD)])
def test_invalid_spec(spec, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        make_distribution(spec)


def test_key_prefix_in_messages():
    with pytest.raises(ValueError, match=re.escape("scans.cutoff.distribution.b = 2: must be in [0, 1]")):
        make_distribution({"family": "mueth", "b": 2}, key="scans.cutoff.distribution")
    with pytest.raises(ValueError, match=re.escape("scans.cutoff.distribution.truncate = [5, 6]")):
        make_distribution({"family": "uniform", "truncate": [5, 6]}, key="scans.cutoff.distribution")


@pytest.mark.parametrize("truncate", [None, [0.5, None]])
def test_survival_function_keeps_precision_in_the_far_tail(truncate):
    # Where 1 - cdf has rounded to 0, sf must still equal the integral of the pdf.
    from scipy.integrate import quad

    spec = dict(DEFAULT_SPEC) | ({"truncate": truncate} if truncate else {})
    d = make_distribution(spec)
    hi = d.support[1]
    for x in (30.0, 40.0):
        expected, _ = quad(d.pdf, x, min(hi, x + 40.0), epsabs=0.0, epsrel=1e-10, limit=200)
        assert 1.0 - d.cdf(x) == 0.0 and expected > 0.0
        np.testing.assert_allclose(d.sf(x), expected, rtol=1e-7)
