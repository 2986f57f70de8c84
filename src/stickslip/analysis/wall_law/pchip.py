"""The monotone cubic Hermite interpolant (PCHIP) of the wall law, in numpy: its value, slope and exact inverse.

Only numpy: a solver that reads a wall law loads no scipy. Why a monotone
interpolant, and how its end slopes join the exact limits, is in the guide
(``docs/guide/wall-law.md``, "How the law is built").
"""

from __future__ import annotations

import numpy as np

#: Most passes of the inverse of :meth:`WallLaw.tangential_force`: Newton
#: converges in a handful, and a bisection step (where Newton would leave the
#: bracket) halves it, so 2^-100 of a segment of width <= 1 bounds the worst case.
_MAX_NEWTON = 100


def pchip_slopes(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The node slopes of PCHIP (Fritsch & Butland; scipy's PchipInterpolator, whose formulas these are).

    Interior: the weighted harmonic mean of the two secants, 0 where they
    differ in sign or one is 0. Ends: the one-sided three-point estimate,
    kept between 0 and 3 times the end secant (Moler, Numerical Computing
    with MATLAB, 3.6).
    """
    h = np.diff(x)
    m = np.diff(y) / h
    if x.size == 2:
        return np.array([m[0], m[0]])
    d = np.zeros_like(y)
    flat = (np.sign(m[1:]) != np.sign(m[:-1])) | (m[1:] == 0) | (m[:-1] == 0)
    w1 = 2 * h[1:] + h[:-1]
    w2 = h[1:] + 2 * h[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        mean = (w1 / m[:-1] + w2 / m[1:]) / (w1 + w2)
    d[1:-1] = np.where(flat, 0.0, 1.0 / np.where(flat, 1.0, mean))

    def edge(h0, h1, m0, m1):
        e = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
        if np.sign(e) != np.sign(m0):
            return 0.0
        if np.sign(m0) != np.sign(m1) and abs(e) > 3.0 * abs(m0):
            return 3.0 * m0
        return e

    d[0] = edge(h[0], h[1], m[0], m[1])
    d[-1] = edge(h[-1], h[-2], m[-1], m[-2])
    return d


class HermiteInterpolant:
    """A cubic Hermite interpolant in numpy: value, slope and exact inverse on [x_0, x_n].

    Coefficients per segment as scipy's CubicHermiteSpline makes them, so that
    it gives the numbers the scipy construction gave.
    """

    def __init__(self, x: np.ndarray, y: np.ndarray, slopes: np.ndarray):
        self.x, self.y, self.slopes = x, y, slopes
        h = np.diff(x)
        secant = np.diff(y) / h
        t = (slopes[:-1] + slopes[1:] - 2 * secant) / h
        self._c = (y[:-1], slopes[:-1], (secant - slopes[:-1]) / h - t, t / h)  # powers 0..3 of x - x_k

    def _segment(self, x: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self.x, x, side="right") - 1, 0, self.x.size - 2)

    def _poly(self, k, u):
        c0, c1, c2, c3 = (c[k] for c in self._c)
        return c0 + c1 * u + c2 * (u * u) + c3 * (u * u * u)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        k = self._segment(x)
        return self._poly(k, x - self.x[k])

    def slope(self, x: np.ndarray) -> np.ndarray:
        k = self._segment(x)
        u = x - self.x[k]
        _, c1, c2, c3 = (c[k] for c in self._c)
        return c1 + u * (2 * c2 + 3 * c3 * u)

    def inverse(self, y: np.ndarray) -> np.ndarray:
        """sup{x: p(x) <= y} for a non-decreasing interpolant p and y in [y_0, y_n].

        Safeguarded Newton within each y's segment: from the secant's guess,
        a Newton step where it stays inside the bracket, else bisection, to
        the last bit of x. Vectorised over ``y``: a few passes over the
        values that have not converged.
        """
        xn, yn = self.x, self.y
        # side="right": at y equal to a run of equal nodes (no-slip zeros) the last of them, the supremum
        k = np.clip(np.searchsorted(yn, y, side="right") - 1, 0, xn.size - 2)
        x0, width, rise = xn[k], xn[k + 1] - xn[k], yn[k + 1] - yn[k]
        c0, c1, c2, c3 = (c[k] for c in self._c)
        target = y - c0
        # First guess: the inverse's own cubic Hermite on the segment (values 0 and the width, slopes
        # 1/p' at its ends, kept monotone), within O(width^4) of the root: Newton needs a few steps only.
        d0, d1 = self.slopes[k], self.slopes[k + 1]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(rise > 0, np.clip(target / rise, 0.0, 1.0), 0.0)
            m0 = np.minimum(rise / d0, 3 * width)  # dx/dt at the ends, d = 0 giving inf, then 3 widths
            m1 = np.minimum(rise / d1, 3 * width)
        t2 = t * t
        u = np.clip(width * (3 * t2 - 2 * t2 * t) + m0 * (t2 * t - 2 * t2 + t) + m1 * (t2 * t - t2), 0.0, width)
        u = np.where(rise > 0, u, 0.0)
        out = x0 + u
        # Only the values of a rising segment move; each pass keeps those not yet converged.
        active = np.flatnonzero(rise > 0)
        lo, hi = np.zeros(active.size), width[active]
        u, target, x0 = u[active], target[active], x0[active]
        c1, c2, c3 = c1[active], c2[active], c3[active]
        for _ in range(_MAX_NEWTON):
            if active.size == 0:
                break
            residual = u * (c1 + u * (c2 + u * c3)) - target
            below = residual <= 0
            lo = np.where(below, u, lo)
            hi = np.where(below, hi, u)
            slope = c1 + u * (2 * c2 + 3 * c3 * u)
            with np.errstate(divide="ignore", invalid="ignore"):
                # Halley's step (cubic convergence; the cubic's second derivative is at hand)
                step = u - 2 * residual * slope / (2 * slope * slope - residual * (2 * c2 + 6 * c3 * u))
            # Converged: a step within the spacing of doubles at x (rounding, which may point
            # out of the bracket: no bisection then), or an exact hit, or a bracket that narrow.
            tolerance = 2 * np.spacing(np.abs(x0) + np.abs(u))
            close = (np.abs(step - u) <= tolerance) | (residual == 0)
            inside = (step > lo) & (step < hi)  # False for NaN
            new = np.where(close, u, np.where(inside, step, 0.5 * (lo + hi)))
            done = close | (hi - lo <= tolerance)
            out[active[done]] = x0[done] + new[done]
            keep = ~done
            active, u, lo, hi, target, x0 = active[keep], new[keep], lo[keep], hi[keep], target[keep], x0[keep]
            c1, c2, c3 = c1[keep], c2[keep], c3[keep]
        return np.where(y >= yn[-1], xn[-1], out)


def monotone_hermite(x, y, *, slope_first=None, slope_last=None) -> HermiteInterpolant:
    """PCHIP through (x, y), with the slopes at the ends replaced by those of the laws that continue it.

    Fritsch & Carlson (1980): a cubic Hermite segment with secant s > 0 is
    monotone when both end slopes lie in [0, 3 s]; PCHIP's own slopes do, and
    a replaced slope is clipped to that range. With the continuing law's
    slope the whole law is continuously differentiable at the junction
    unless clipped (:attr:`WallLaw.slope_jumps` lists where it is); PCHIP's
    one-sided end formula does not give it (it often sets the slope to 0
    there, a flat spot where the inverse is ill-conditioned).
    """
    slopes = pchip_slopes(x, y)
    for end, slope, secant in (
        (0, slope_first, (y[1] - y[0]) / (x[1] - x[0])),
        (-1, slope_last, (y[-1] - y[-2]) / (x[-1] - x[-2])),
    ):
        if slope is not None and secant > 0:
            slopes[end] = min(max(float(slope), 0.0), 3.0 * secant)
    return HermiteInterpolant(x, y, slopes)
