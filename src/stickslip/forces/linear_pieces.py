"""Force stream version 2 for a density linear between its breakpoints (the empirical densities).

:class:`LinearPiecesSampler`: an alias table over the pieces
(:func:`stickslip.forces.table_sampler.vose_alias_table`) and the exact
inverse of each piece's linear cdf, one uniform a force and no rejection
(docs/guide/sampling.md).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .table_sampler import vose_alias_table, window_mass_below

__all__ = ["LinearPiecesSampler"]


class LinearPiecesSampler:
    """Exact sampler of a law whose pdf is linear between its breakpoints, on a bounded window.

    The window [lo, hi] is cut at the family's breakpoints into pieces; on
    piece i, of width w_i and probability m_i, the pdf rises or falls
    linearly, p proportional to (1 - s_i) + 2 s_i t at the fraction t of the
    way through it (s_i in [-1, 1], from the pdf one ulp inside its ends).
    One uniform u picks the piece by a Walker/Vose alias table over the m_i
    (column j = floor(K u), kept with probability q_j, else its alias) and
    its remaining fraction v, rescaled to [0, 1), places the force: t solves
    (1 - s) t + s t^2 = v, t = 2 v / ((1 - s) + sqrt((1 - s)^2 + 4 s v)),
    the exact inverse of the piece's cdf in a form without cancellation.
    No rejection and no evaluation of the pdf: one uniform a force.

    Parameters are those of :class:`~stickslip.forces.table_sampler.TableSampler` (``piece_sampler`` is not
    needed: there is no tail).

    Raises
    ------
    ValueError
        If the window is unbounded (a density linear on unbounded pieces has
        no probability).
    """

    def __init__(self, raw, window, inv_scale: float, support, piece_sampler=None, label: str = ""):
        lo, hi = float(window.lo), float(window.hi)
        label = label or raw.name
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise ValueError(f"{label}: a density linear between breakpoints needs a bounded window, got [{lo}, {hi}]")
        inner = np.asarray(raw.breakpoints(lo, hi), dtype=float)
        edges = np.unique(np.concatenate(([lo], inner[(inner > lo) & (inner < hi)], [hi])))
        masses = np.maximum(np.diff(np.asarray(window_mass_below(raw, window, edges), dtype=float)), 0.0)
        with np.errstate(all="ignore"):
            p0 = np.asarray(raw.pdf(np.nextafter(edges[:-1], edges[1:])), dtype=float)
            p1 = np.asarray(raw.pdf(np.nextafter(edges[1:], edges[:-1])), dtype=float)
            slopes = np.where(p0 + p1 > 0, (p1 - p0) / (p0 + p1), 0.0)
        prob, alias = vose_alias_table(masses)
        start, width, slope = edges[:-1] * inv_scale, np.diff(edges) * inv_scale, np.clip(slopes, -1.0, 1.0)
        # One row a column: q; 1/q and the piece's start, width, 1 - s and 4 s;
        # then 1/(1 - q) and the same four of its alias (columns 1-5 and 6-10).
        with np.errstate(divide="ignore"):
            keep_scale = np.where(prob > 0, 1.0 / np.where(prob > 0, prob, 1.0), 0.0)
            alias_scale = np.where(prob < 1, 1.0 / np.where(prob < 1, 1.0 - prob, 1.0), 0.0)
        self._columns = np.column_stack(
            (prob, keep_scale, start, width, 1.0 - slope, 4.0 * slope)
            + (alias_scale, start[alias], width[alias], 1.0 - slope[alias], 4.0 * slope[alias])
        )
        self._lo_final, self._hi_final = float(support[0]), float(support[1])
        #: The pieces and their raw edges, shape (pieces + 1,).
        self.cells = masses.size
        self.edges = edges
        #: Each piece's pdf at its ends, raw units, shape (pieces,) each.
        self.bounds = (np.minimum(p0, p1), np.maximum(p0, p1))
        self.delegated = np.zeros(masses.size, dtype=bool)
        self.rest_probability = 0.0
        self.acceptance = 1.0

    def __call__(self, rng, n: int) -> np.ndarray:
        out = np.empty(n)
        self.fill(rng, out)
        return out

    def fill(self, rng, out: np.ndarray) -> None:
        """Overwrite ``out`` (float64, 1-D, contiguous) with independent draws, final units: one uniform each."""
        # The uniforms go into ``out`` itself: the kernel reads u[r] before it writes out[r].
        rng.random(out=out)
        _linear_pieces(out, self._columns, self._lo_final, self._hi_final, out)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _linear_pieces(u, columns, lo, hi, out):
    """Force r from u[r]: the piece by the alias table, then the inverse of its linear cdf at the rest of u[r]."""
    k = columns.shape[0]
    for r in range(u.size):
        x = u[r] * k
        j = int(x)
        v = x - j
        q = columns[j, 0]
        # The column's own piece or its alias, by an offset rather than a
        # branch: a table of near-equal masses with a light piece at an end
        # (a truncated bin) has a chain of columns with q far from 0 and 1.
        to_alias = v >= q
        o = 5 * to_alias
        v = (v - q * to_alias) * columns[j, 1 + o]
        a, w, c, s4 = columns[j, 2 + o], columns[j, 3 + o], columns[j, 4 + o], columns[j, 5 + o]
        denominator = c + math.sqrt(c * c + s4 * v)
        t = 2.0 * v / denominator if denominator > 0.0 else 0.0
        out[r] = min(max(a + min(t, 1.0) * w, lo), hi)
