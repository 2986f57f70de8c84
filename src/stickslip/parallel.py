"""Independent pieces of work (a run's curves) spread over processes, results in order and as one process gives them.

The per-curve analyses (fits with their bootstrap, the limits) hold the
interpreter's lock most of the time, so threads would not run them side by
side: each worker is a process. Each piece is computed by the same code on
the same inputs whichever process runs it, so the results are bit-identical
to one process's, whatever the number of workers.
"""

from __future__ import annotations

import math
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor


def map_ordered(function, items, workers: int) -> list:
    """``[function(item) for item in items]``, over up to ``workers`` processes.

    Parameters
    ----------
    function : callable
        A module-level function (it is sent to the workers by name), of one
        argument, whose result can be pickled.
    items : sequence
        Its arguments; each worker takes a contiguous share.
    workers : int
        Processes to use (at least 1); one, or one item, runs in this process.

    Returns
    -------
    list
        The results, in the order of ``items``.
    """
    items = list(items)
    workers = min(int(workers), len(items))
    if workers <= 1:
        return [function(item) for item in items]
    # Forked workers inherit the loaded modules and start at once; where fork is
    # not offered, spawned ones import them again.
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() and os.name == "posix" else "spawn"
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context(method)) as pool:
        return list(pool.map(function, items, chunksize=math.ceil(len(items) / workers)))
