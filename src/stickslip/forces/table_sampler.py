"""An exact table-driven sampler for any force family: force stream version 2.

:class:`TableSampler`, a rejection sampler over a piecewise-constant
majorant of the family's pdf drawn through alias tables: the construction of
the tables and the compiled kernels that draw from them share one layout,
and together define the stream's numbers. A density linear between its
breakpoints is drawn by :class:`stickslip.forces.linear_pieces.LinearPiecesSampler`
instead, with this module's alias table (docs/guide/sampling.md).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["CELLS", "SLACK", "SUBPOINTS", "TAIL_FRACTION", "TableSampler", "vose_alias_table", "window_mass_below"]

#: Equal-probability cells the window is cut into (before splitting at
#: extrema and breakpoints). 2048 keeps the tables (32 bytes a column) in L2
#: and sends about 0.5 % of the draws past the rectangle fast path.
CELLS = 2048

#: Share of an unbounded window's mass left above the grid, drawn by the
#: family's own exact sampler: a few draws per 65 536 forces.
TAIL_FRACTION = 2.0**-14

#: Points per cell at which the pdf is checked for monotonicity.
SUBPOINTS = 16

#: Relative widening of each cell's pdf bounds, against rounding in the pdf
#: (a few ulp) and in the located extrema (second order in ~1e-8).
SLACK = 1e-9

# Kinds of the rest table's components.
_RECT, _WEDGE, _DELEGATED = 0, 1, 2


def vose_alias_table(weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Walker/Vose alias table (threshold, alias) for probabilities proportional to ``weights``.

    Parameters
    ----------
    weights : ndarray, shape (M,)
        Non-negative, not all zero.

    Returns
    -------
    prob : ndarray of float64, shape (M,)
        Column i keeps i when v < prob[i] (v the fraction of M u).
    alias : ndarray of int64, shape (M,)
        The other component of column i.
    """
    m = weights.size
    scaled = weights * (m / weights.sum())
    prob = np.ones(m)
    alias = np.arange(m, dtype=np.int64)
    small = [i for i in range(m) if scaled[i] < 1.0]
    large = [i for i in range(m) if scaled[i] >= 1.0]
    while small and large:
        s, g = small.pop(), large.pop()
        prob[s] = scaled[s]
        alias[s] = g
        scaled[g] -= 1.0 - scaled[s]
        (small if scaled[g] < 1.0 else large).append(g)
    # What is left is 1 up to rounding: those columns keep their own
    # component, unless it has no weight (a padding column left over by
    # rounding), which must never be drawn: it goes whole to the heaviest.
    for i in small + large:
        if weights[i] <= 0.0:
            prob[i] = 0.0
            alias[i] = int(np.argmax(weights))
    return prob, alias


def window_mass_below(raw, window, x):
    """Raw probability of [window.lo, x] (x in the window), from the side that keeps precision (sf in the upper tail)."""
    if window.upper:
        return window.s_lo - raw.sf(x)
    return raw.cdf(x) - window.f_lo


def _next_power_of_two(n: int) -> int:
    return 1 << max(0, (int(n) - 1).bit_length())


def _rest_components(a, w, p_min, p_max, wedge, overflow, pieces) -> tuple[list, ...]:
    """The components of the rest table: the wedges, the rectangles' overflow, then the delegated pieces.

    Returns
    -------
    tuple of list
        Per component: its kind, its cell's left edge and width, the bottom
        and height of its wedge, its delegated piece's index (-1 if none),
        and its area.
    """
    kind, ra, rw, ylo, dy, piece, mass = [], [], [], [], [], [], []

    def add(k, x0, width, y0, height, index, m):
        kind.append(k), ra.append(x0), rw.append(width), ylo.append(y0), dy.append(height)
        piece.append(index), mass.append(m)

    for i in np.flatnonzero(wedge > 0):
        add(_WEDGE, a[i], w[i], p_min[i], p_max[i] - p_min[i], -1, wedge[i])
    for i in np.flatnonzero(overflow > 0):
        add(_RECT, a[i], w[i], 0.0, 0.0, -1, overflow[i])
    for k, (lo, _, m) in enumerate(pieces):
        add(_DELEGATED, lo, 0.0, 0.0, 0.0, k, m)
    if not mass:  # never reached (every q is 1), but the kernel needs a table
        add(_RECT, a[0], w[0], 0.0, 0.0, -1, 1.0)
    return kind, ra, rw, ylo, dy, piece, mass


class TableSampler:
    """Exact sampler of a family's law on a window (see the module docstring).

    Parameters
    ----------
    raw : stickslip.forces.families.Family
        The law, raw units.
    window : stickslip.forces.distributions.Window
        The raw window [lo, hi] and its mass.
    inv_scale : float
        Final units per raw unit.
    support : (float, float)
        The final support; samples are clipped to it.
    piece_sampler : callable (lo, hi) -> (callable (rng, n) -> ndarray) or None
        The family's exact sampler of the raw sub-window [lo, hi], in final
        units (None if the family has none); used for the tail and the
        delegated cells.
    label : str
        The distribution's label, for error messages.

    Raises
    ------
    ValueError
        If a piece needs the family's own sampler and it has none.
    """

    def __init__(self, raw, window, inv_scale: float, support, piece_sampler, label: str = ""):
        self._raw = raw
        self._inv_scale = float(inv_scale)
        self._hi_final = float(support[1])
        self._label = label or raw.name
        lo, hi = float(window.lo), float(window.hi)
        self._window = window

        pieces = []  # (lo, hi, mass) of the delegated pieces, raw units
        top = hi
        if math.isinf(hi):
            top = self._grid_top(lo, window.mass * TAIL_FRACTION)
            pieces.append((top, hi, float(self._mass_above(top))))
        inner = np.asarray(raw.breakpoints(lo, top), dtype=float)
        inner = inner[(inner > lo) & (inner < top)]
        cells = CELLS
        for _ in range(3):
            edges = self._equal_mass_edges(np.unique(np.concatenate(([lo], inner, [top]))), cells)
            edges, delegated = self._monotone_cells(edges)
            # Breakpoints, extrema and split cells add to the equal-mass ones.
            # Aim the total at a power of two N with cells of about 1/N each
            # (a cell above 1/N spills into the rest): a few extra cells are
            # made up by fewer equal-mass ones; many, by more of them, up to
            # the next power of two.
            count = edges.size - 1
            target = CELLS if count - CELLS < CELLS // 2 else _next_power_of_two(count)
            if count == target or cells + target - count < 1:
                break
            cells += target - count
        edges, delegated = self._power_of_two(edges, delegated)
        can_delegate = piece_sampler(lo, top) is not None
        self._build_tables(edges, delegated, can_delegate, pieces, piece_sampler)

    # -- masses from the family's cdf / sf ---------------------------------

    def _mass_below(self, x):
        """Raw probability of [lo, x] (x in the window), from the side that keeps precision."""
        return window_mass_below(self._raw, self._window, x)

    def _mass_above(self, x):
        """Raw probability of [x, hi]."""
        return self._raw.sf(x) - self._window.s_hi

    def _grid_top(self, lo: float, tail: float) -> float:
        """x_t > lo with probability ``tail`` above it (bisection; the window is unbounded)."""
        step = 1.0
        b = max(lo, 0.0) + step
        while float(self._mass_above(b)) > tail:
            step *= 2.0
            b = max(lo, 0.0) + step
            if step > 1e300:
                raise ValueError(f"{self._label}: no finite force above which the mass is {tail:g}")
        a = lo
        for _ in range(200):
            mid = 0.5 * (a + b)
            if mid <= a or mid >= b:
                break
            if float(self._mass_above(mid)) > tail:
                a = mid
            else:
                b = mid
        return b

    def _equal_mass_edges(self, joins: np.ndarray, cells: int) -> np.ndarray:
        """Edges of about ``cells`` cells of equal probability, each within one piece between ``joins``.

        Each piece [joins[i], joins[i+1]] (the window cut at the family's
        breakpoints) gets cells in proportion to its probability, at least
        one, so that no cell straddles a join and the cells' probabilities
        stay about equal however many joins there are (vectorised bisection).
        """
        below = np.asarray(self._mass_below(joins), dtype=float)
        masses = np.maximum(np.diff(below), 0.0)
        counts = np.maximum(1, np.rint(masses / masses.sum() * cells)).astype(np.int64)
        piece = np.repeat(np.arange(masses.size), counts - 1)
        within = np.arange(piece.size) - np.repeat(np.cumsum(counts - 1) - (counts - 1), counts - 1)
        target = below[piece] + masses[piece] * (within + 1) / counts[piece]
        a, b = joins[piece].astype(float), joins[piece + 1].astype(float)
        for _ in range(64):
            mid = 0.5 * (a + b)
            low = self._mass_below(mid) < target
            a = np.where(low, mid, a)
            b = np.where(low, b, mid)
        edges = np.unique(np.concatenate((joins, 0.5 * (a + b))))
        return edges[np.concatenate(([True], np.diff(edges) > 0))]

    # -- monotone cells --------------------------------------------------------

    def _subgrid(self, edges):
        """Points and pdf, SUBPOINTS + 1 a cell with its ends one ulp inside; shape (cells, SUBPOINTS + 1) each."""
        a, b = edges[:-1], edges[1:]
        t = np.linspace(0.0, 1.0, SUBPOINTS + 1)
        x = a[:, None] + (b - a)[:, None] * t[None, :]
        x[:, 0] = np.nextafter(a, b)
        x[:, -1] = np.nextafter(b, a)
        with np.errstate(all="ignore"):
            return x, np.asarray(self._raw.pdf(x), dtype=float)

    @staticmethod
    def _not_monotone(p):
        """Cells whose sampled pdf goes both up and down (beyond rounding)."""
        d = np.diff(p, axis=1)
        tol = 1e-13 * np.max(np.abs(p), axis=1, keepdims=True)
        return (d > tol).any(axis=1) & (d < -tol).any(axis=1)

    def _locate_extrema(self, x, p, cells):
        """Interior extremum of each of ``cells`` (golden-section search around its sampled extremum)."""
        rows = x[cells], p[cells]
        xs, ps = rows
        imax, imin = np.argmax(ps, axis=1), np.argmin(ps, axis=1)
        interior_max = (imax > 0) & (imax < SUBPOINTS)
        i = np.where(interior_max, imax, imin)
        i = np.clip(i, 1, SUBPOINTS - 1)
        sign = np.where(interior_max, -1.0, 1.0)  # minimise sign * pdf
        lo = xs[np.arange(len(cells)), i - 1]
        hi = xs[np.arange(len(cells)), i + 1]
        g = 0.5 * (math.sqrt(5.0) - 1.0)
        c, d = hi - g * (hi - lo), lo + g * (hi - lo)
        with np.errstate(all="ignore"):
            fc, fd = sign * self._raw.pdf(c), sign * self._raw.pdf(d)
            for _ in range(80):
                left = fc < fd
                hi = np.where(left, d, hi)
                lo = np.where(left, lo, c)
                c, d = hi - g * (hi - lo), lo + g * (hi - lo)
                fc, fd = sign * self._raw.pdf(c), sign * self._raw.pdf(d)
        return 0.5 * (lo + hi)

    def _monotone_cells(self, edges):
        """Edges with each cell split at its extrema, and the cells left delegated (bool per cell)."""
        for _ in range(3):
            x, p = self._subgrid(edges)
            bad = self._not_monotone(p)
            if not bad.any():
                break
            cuts = self._locate_extrema(x, p, np.flatnonzero(bad))
            inside = (cuts > edges[:-1][bad]) & (cuts < edges[1:][bad])
            edges = np.unique(np.concatenate((edges, cuts[inside])))
        # Halve, where the pdf is finite, the cells whose majorant would hold
        # more than twice their mass while the pdf is positive on them (the
        # last cells before the tail, where it falls by a large factor), and
        # those whose wedge alone would hold more than a quarter of an average
        # cell's probability (where the pdf falls to 0 inside a cell, as at
        # the ends of an empirical bin with the greatest tilt): a few more
        # cells, instead of many draws past the fast path or by the family's
        # slower sampler.
        average = float(self._mass_below(edges[-1])) / CELLS
        for _ in range(8):
            x, p = self._subgrid(edges)
            w = np.diff(edges)
            with np.errstate(all="ignore"):
                p_min, p_max = np.min(p, axis=1), np.max(p, axis=1)
                loose = np.isfinite(p).all(axis=1) & (
                    ((p_min > 0) & (w * p_max > 2.0 * np.diff(self._mass_below(edges))))
                    | (w * (p_max - p_min) > 0.25 * average)
                )
            if not loose.any():
                break
            edges = np.unique(np.concatenate((edges, 0.5 * (edges[:-1][loose] + edges[1:][loose]))))
        x, p = self._subgrid(edges)
        delegated = self._not_monotone(p) | ~np.isfinite(p).all(axis=1)
        return edges, delegated

    def _power_of_two(self, edges, delegated):
        """Halve the most probable cells until there are a power of two of them."""
        n = edges.size - 1
        extra = _next_power_of_two(n) - n
        if extra:
            # At most one split per cell: extra < n.
            masses = np.diff(self._mass_below(edges))
            split = np.sort(np.argsort(masses, kind="stable")[::-1][:extra])
            mids = 0.5 * (edges[split] + edges[split + 1])
            order = np.argsort(np.concatenate((edges, mids)), kind="stable")
            edges = np.concatenate((edges, mids))[order]
            delegated = np.insert(delegated, split + 1, delegated[split])
        if not np.all(np.diff(edges) > 0):
            raise ValueError(f"{self._label}: the table's cells are too narrow to split (window too small)")
        return edges, delegated

    # -- tables ------------------------------------------------------------

    def _build_tables(self, edges, delegated, can_delegate, pieces, piece_sampler):
        n = edges.size - 1
        a, w = edges[:-1], np.diff(edges)
        _, p = self._subgrid(edges)
        cell_mass = np.diff(self._mass_below(edges))
        # A cell whose majorant holds more than twice its mass (next to a
        # singularity of the pdf, such as gamma with k < 1 at 0, where the
        # bound one ulp inside is finite but huge) is better drawn by the family.
        with np.errstate(invalid="ignore", over="ignore"):
            loose = w * np.max(p, axis=1) > 2.0 * cell_mass
        if can_delegate:
            delegated = delegated | loose
        with np.errstate(invalid="ignore"):
            p_min = np.where(delegated, 0.0, np.min(p, axis=1) * (1.0 - SLACK))
            p_max = np.where(delegated, 0.0, np.max(p, axis=1) * (1.0 + SLACK))
        p_min = np.maximum(p_min, 0.0)
        rect = w * p_min
        wedge = w * (p_max - p_min)
        for i in np.flatnonzero(delegated):
            pieces.append((edges[i], edges[i + 1], float(cell_mass[i])))
        self._set_pieces(pieces, piece_sampler)

        total = rect.sum() + wedge.sum() + sum(m for _, _, m in self._pieces)
        column = total / n
        q = np.minimum(rect / column, 1.0)
        overflow = rect - q * column

        kind, ra, rw, ylo, dy, piece, mass = _rest_components(a, w, p_min, p_max, wedge, overflow, self._pieces)
        size = _next_power_of_two(len(mass))
        pad = size - len(mass)
        weights = np.concatenate((np.asarray(mass, dtype=float), np.zeros(pad)))
        prob, alias = vose_alias_table(weights)

        def padded(values, fill, dtype):
            return np.concatenate((np.asarray(values, dtype=dtype), np.full(pad, fill, dtype=dtype)))

        self._columns = np.empty((n, 4))
        self._columns[:, 0] = q
        self._columns[:, 1] = a * self._inv_scale
        self._columns[:, 2] = np.where(q > 0, w / np.where(q > 0, q, 1.0), 0.0) * self._inv_scale
        self._columns[:, 3] = 0.0
        self._rest = np.empty((size, 5))
        self._rest[:, 0] = prob
        self._rest[:, 1] = padded(ra, 0.0, float)
        self._rest[:, 2] = padded(rw, 0.0, float)
        self._rest[:, 3] = padded(ylo, 0.0, float)
        self._rest[:, 4] = padded(dy, 0.0, float)
        self._rest_alias = alias
        self._rest_kind = padded(kind, _RECT, np.int64)
        self._rest_piece = padded(piece, -1, np.int64)
        #: Probability that a draw leaves the rectangle fast path.
        self.rest_probability = float(np.mean(1.0 - q))
        #: Probability that a candidate is accepted (true mass / total area).
        self.acceptance = float((cell_mass[~delegated].sum() + sum(m for _, _, m in self._pieces)) / total)
        #: Cells of the table, and their raw edges, shape (cells + 1,).
        self.cells = n
        self.edges = edges
        #: Each cell's pdf bounds (p_min, p_max), raw units, shape (cells,) each (0 where delegated).
        self.bounds = (p_min, p_max)
        #: Cells drawn by the family's own sampler, bool, shape (cells,).
        self.delegated = delegated

    def _set_pieces(self, pieces, piece_sampler) -> None:
        """Keep the delegated pieces (lo, hi, mass) and the family's exact sampler of each."""
        self._pieces = [(lo, hi, mass) for lo, hi, mass in pieces]
        self._piece_samplers = []
        for lo, hi, _ in self._pieces:
            sampler = piece_sampler(lo, hi)
            if sampler is None:
                raise ValueError(
                    f"{self._label}: the table sampler needs the family's exact sampler on [{lo:g}, {hi:g}] "
                    "(a ppf/isf or a window_sampler), and it has none"
                )
            self._piece_samplers.append(sampler)

    # -- drawing -----------------------------------------------------------

    def _uniforms_for(self, slots: int) -> int:
        """Uniforms drawn for ``slots`` slots of the rest: the expected use plus 6 standard deviations."""
        # 2 (rectangle overflow, delegated) or 3 (wedge) each.
        return int(3.0 * slots + 6.0 * math.sqrt(3.0 * slots) + 16)

    def __call__(self, rng, n: int) -> np.ndarray:
        out = np.empty(n)
        self.fill(rng, out)
        return out

    def fill(self, rng, out: np.ndarray) -> None:
        """Overwrite ``out`` (float64, 1-D, contiguous) with independent draws, final units.

        Each round draws one uniform per slot for the fast path, then fresh
        uniforms for the slots that left it, in slot order; a slot whose
        wedge point is rejected is drawn again in the next round, from
        scratch. Delegated slots are filled by the family's sampler after
        each round's uniforms.
        """
        n = out.size
        slots = np.empty(0, dtype=np.int64)  # empty: every slot of out, in order
        todo = n
        rest_slots = np.empty(n, dtype=np.int64)
        while todo:
            n_rest = _fast(rng.random(todo), slots, self._columns, self._hi_final, out, rest_slots)
            done = n_pend = n_piece = 0
            pend_slot = np.empty(n_rest, dtype=np.int64)
            pend_x = np.empty(n_rest)
            pend_y = np.empty(n_rest)
            piece_slot = np.empty(n_rest, dtype=np.int64)
            piece_id = np.empty(n_rest, dtype=np.int64)
            while done < n_rest:
                done, n_pend, n_piece = _rest(
                    rng.random(self._uniforms_for(n_rest - done)),
                    rest_slots,
                    n_rest,
                    done,
                    self._rest,
                    self._rest_alias,
                    self._rest_kind,
                    self._rest_piece,
                    self._inv_scale,
                    self._hi_final,
                    out,
                    pend_slot,
                    pend_x,
                    pend_y,
                    n_pend,
                    piece_slot,
                    piece_id,
                    n_piece,
                )
            rejected = np.empty(0, dtype=np.int64)
            if n_pend:
                x = pend_x[:n_pend]
                keep = pend_y[:n_pend] <= self._raw.pdf(x)
                kept = pend_slot[:n_pend][keep]
                out[kept] = np.minimum(x[keep] * self._inv_scale, self._hi_final)
                rejected = pend_slot[:n_pend][~keep]
            if n_piece:
                slot, ident = piece_slot[:n_piece], piece_id[:n_piece]
                for k, sampler in enumerate(self._piece_samplers):
                    where = slot[ident == k]
                    if where.size:
                        out[where] = sampler(rng, where.size)
            # Each rejected slot is drawn again from scratch, in slot order.
            slots = np.sort(rejected)
            todo = slots.size


@numba.njit(cache=True, nogil=True)
def _fast(u, slots, columns, hi, out, rest_slots):
    """The rectangle fast path: slot r from u[r] alone; returns how many slots need the rest (listed in ``rest_slots``).

    ``slots`` empty means slot r is out[r], else slots[r]. Each slot takes
    exactly one uniform, so the loop carries no dependence from one slot to
    the next, and it has no branch: the value is stored whatever the test
    says, and the slot is listed (by a store that the count then keeps or
    overwrites) when v >= q_j. A listed slot's value is drawn again by
    :func:`_rest`.
    """
    n_col = columns.shape[0]
    all_slots = slots.size == 0
    n = u.size if all_slots else slots.size
    n_rest = 0
    for r in range(n):
        slot = r if all_slots else slots[r]
        t = u[r] * n_col
        j = int(t)
        v = t - j
        out[slot] = min(columns[j, 1] + v * columns[j, 2], hi)
        rest_slots[n_rest] = slot
        n_rest += v >= columns[j, 0]
    return n_rest


@numba.njit(cache=True, nogil=True)
def _rest(
    u,
    rest_slots,
    todo,
    done,
    rest,
    rest_alias,
    rest_kind,
    rest_piece,
    inv_scale,
    hi,
    out,
    pend_slot,
    pend_x,
    pend_y,
    n_pend,
    piece_slot,
    piece_id,
    n_piece,
):
    """Draw the slots ``rest_slots[done:todo]`` from the rest table with the uniforms ``u``; (done, n_pend, n_piece).

    Stops early when fewer than three uniforms (a wedge's) are left (the
    caller draws more). Rectangle overflow is written to ``out`` (final
    units); wedge points go to ``pend_*`` for the pdf test, delegated slots
    to ``piece_*``.
    """
    n_rest = rest.shape[0]
    m = u.size
    pos = 0
    i = done
    while i < todo and pos + 3 <= m:
        slot = rest_slots[i]
        i += 1
        t = u[pos] * n_rest
        pos += 1
        k = int(t)
        if t - k >= rest[k, 0]:
            k = rest_alias[k]
        kind = rest_kind[k]
        if kind == 2:
            piece_slot[n_piece] = slot
            piece_id[n_piece] = rest_piece[k]
            n_piece += 1
            continue
        x = rest[k, 1] + u[pos] * rest[k, 2]
        pos += 1
        if kind == 0:
            out[slot] = min(x * inv_scale, hi)
            continue
        pend_slot[n_pend] = slot
        pend_x[n_pend] = x
        pend_y[n_pend] = rest[k, 3] + u[pos] * rest[k, 4]
        pos += 1
        n_pend += 1
    return i, n_pend, n_piece
