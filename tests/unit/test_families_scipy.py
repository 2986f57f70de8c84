"""The mueth family's normalisation, cdf, sf and partial moments against a reference that shares no code with them.

The family computes them from scipy (erfcx, the regularised incomplete gamma
and an adaptive quadrature of the Gaussian part). The reference integrates
the raw density e^(-beta y) ((1 - b) - b expm1(-y^2)), a sum of positive
terms, by composite 20-point Gauss-Legendre in numpy, on panels narrow
enough that 20 nodes are exact to rounding. The tolerances are a few ulp of
each formula's condition number: the size of the terms it differences over
the result.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stickslip.forces.families import Mueth

EPS = np.finfo(float).eps
NODES, WEIGHTS = np.polynomial.legendre.leggauss(20)

#: (b, beta): the default, b = 1 (p ~ f^2 at 0), a flat and a steep law.
LAWS = [(0.75, 1.5), (1.0, 1.5), (0.25, 0.2), (0.9, 5.0), (0.5, 30.0)]
WINDOWS = [(0.0, math.inf), (0.0, 0.3), (1e-6, 0.01), (0.2, 3.0), (2.0, 8.0), (5.0, math.inf)]


def _integral(f, beta, lo, hi):
    """int_lo^hi f(y) dy of f(y) = g(y) e^(-beta y), g smooth, by composite Gauss-Legendre."""
    # Past lo + 60/beta + 10 the factor e^(-beta y) is below e^-60 of its value at lo.
    hi = min(hi, lo + 60.0 / beta + 10.0)
    panels = math.ceil((hi - lo) / min(0.25, 1.0 / beta))
    edges = np.linspace(lo, hi, panels + 1)
    half = 0.5 * np.diff(edges)[:, None]
    y = 0.5 * (edges[:-1] + edges[1:])[:, None] + half * NODES
    return float(np.sum(half * WEIGHTS * f(y)))


def _raw(b, beta, k=0):
    return lambda y: y**k * np.exp(-beta * y) * ((1.0 - b) - b * np.expm1(-y * y))


def _terms(b, beta, k, lo, hi):
    """The two integrals that the family's formulas difference: of y^k e^(-beta y) and of b y^k e^(-y^2 - beta y)."""
    return (
        _integral(lambda y: y**k * np.exp(-beta * y), beta, lo, hi),
        b * _integral(lambda y: y**k * np.exp(-y * (y + beta)), beta, lo, hi),
    )


def _z_condition(b, beta):
    expo, gauss = _terms(b, beta, 0, 0.0, math.inf)
    return (expo + gauss) / _integral(_raw(b, beta), beta, 0.0, math.inf)


@pytest.mark.parametrize("b, beta", LAWS)
def test_normalisation_cdf_and_sf_match_the_integrated_density(b, beta):
    law = Mueth(b, beta)
    z = _integral(_raw(b, beta), beta, 0.0, math.inf)
    kz = _z_condition(b, beta)
    assert abs(law.Z / z - 1.0) <= 16 * EPS * kz
    y = np.concatenate([np.linspace(0.0, 8.0, 81), np.geomspace(1e-8, 40.0, 40)])
    cdf = np.array([_integral(_raw(b, beta), beta, 0.0, x) for x in y]) / z
    sf = np.array([_integral(_raw(b, beta), beta, x, math.inf) for x in y]) / z
    # The cdf differences terms of size kz (it is below 1): an absolute error of a few ulp of kz.
    assert np.max(np.abs(law.cdf(y) - cdf)) <= 16 * EPS * kz
    # The sf keeps its relative precision in the tail: Z's and the inner
    # difference's conditions (at most kz each) and exp(-beta y) of a rounded product.
    normal = sf > 1e-290
    ulps = np.abs(law.sf(y) - sf)[normal] / sf[normal] / (EPS * (2.0 * kz + beta * y[normal]))
    assert np.max(ulps) <= 16
    assert abs(law.cdf(math.inf) - 1.0) <= 16 * EPS * kz and law.sf(math.inf) == 0.0


@pytest.mark.parametrize("b, beta", LAWS)
@pytest.mark.parametrize("k", [0, 1, 2])
def test_partial_moments_match_the_integrated_density(b, beta, k):
    law = Mueth(b, beta)
    z = _integral(_raw(b, beta), beta, 0.0, math.inf)
    kz = _z_condition(b, beta)
    for lo, hi in WINDOWS:
        expected = _integral(_raw(b, beta, k), beta, lo, hi) / z
        expo, gauss = _terms(b, beta, k, lo, hi)
        # The difference expo - gauss and Z, a few ulp each of their conditions;
        # exp(-y^2) at a rounded lo; and the quadrature's asked relative accuracy
        # of the Gaussian part, 1e-13, over the difference.
        kappa = (expo + gauss) / (z * expected) + kz + lo * (2.0 * lo + beta)
        tolerance = 16 * EPS * kappa + 1e-13 * gauss / (z * expected)
        assert law.moment(k, lo, hi) == pytest.approx(expected, rel=tolerance, abs=0), (lo, hi)
