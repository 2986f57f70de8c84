"""Integrals of an empirical force law, bin by bin: what the force and empirical-family tests check it against.

On each bin an empirical density is a straight line (it jumps at the edges),
so x^k p(x) for the moments the tests take (k <= 4) is a polynomial of degree
<= 5 there, which Gauss-Legendre with 8 nodes (exact to degree 15) integrates
to rounding, as adaptive quadrature would, without a call of it per bin.
"""

import numpy as np

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(8)


def piecewise_integrals(f, lo, hi):
    """The integral of the vectorised ``f`` over each piece [lo[i], hi[i]]; shape of ``lo``."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    half = (hi - lo) / 2
    return half * (f(((lo + hi) / 2)[:, None] + half[:, None] * _NODES) @ _WEIGHTS)
