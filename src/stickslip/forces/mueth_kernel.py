"""The compiled accept/reject loop of the Mueth family's exact sampler (stream 1).

Kept apart from :mod:`stickslip.forces.families` so that reading a force law
(what every planned call does) does not load numba; only building a sampler
(:meth:`stickslip.forces.families.Mueth.window_sampler`) imports it.

Explained in docs/guide/sampling.md.
"""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True, nogil=True)
def mueth_accept(p, u, bounded, lo, c, inv_beta, b, inv_scale, hi, out, filled):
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
