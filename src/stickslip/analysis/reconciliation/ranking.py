"""The order of the readings: ranked on their point estimates, then tied where their bootstrap spreads overlap.

Readings are ranked by best count (descending), then distance to the paper
(ascending) (:func:`rank`); two readings of the same count whose distances
differ by less than the larger of their bootstrap spreads are tied
(:func:`tied`) and share a rank (:func:`ties`), as described in
:mod:`stickslip.analysis.reconciliation.reconcile`.
"""

from __future__ import annotations

import numpy as np


def rank(readings: list[dict]) -> list[dict]:
    """Readings sorted by best count (descending), then distance (ascending), with ``rank`` 1, 2, ...

    The order of the point estimates; :func:`ties` then gives tied readings one rank.
    """
    ordered = sorted(readings, key=lambda r: (-r["count"], r["distance"], r["name"]))
    for position, reading in enumerate(ordered, start=1):
        reading["rank"] = position
        reading["tied"] = False
    return ordered


def tied(first: dict, other: dict) -> bool:
    """Whether ``other`` ties with ``first``: the same count, distances closer than the larger spread.

    A spread (``distance_spread``, the bootstrap SD of the distance) that is
    unknown (NaN) does not count; with none known, nothing ties. An infinite
    distance (a missing constant) ties with nothing.
    """
    if first["count"] != other["count"]:
        return False
    spreads = [s for s in (first["distance_spread"], other["distance_spread"]) if np.isfinite(s)]
    return bool(spreads) and abs(other["distance"] - first["distance"]) < max(spreads)


def ties(ranked: list[dict], n_tested: int) -> list[list[dict]]:
    """Group the first ``n_tested`` readings of :func:`rank` into ties, and set ``rank`` and ``tied`` on all.

    Walking down the ranking, a reading joins the group of the first reading
    of the current group when :func:`tied` holds between the two (always
    against that first one, so a chain of small steps does not tie readings
    far apart); tied readings share the rank of the group's first position.
    Past ``n_tested`` (readings without a spread) ``rank`` is the position.

    Returns
    -------
    list of list of dict
        The groups in rank order (one reading each past ``n_tested``).
    """
    groups = []
    i = 0
    while i < len(ranked):
        group = [ranked[i]]
        if i < n_tested:
            while i + len(group) < n_tested and tied(ranked[i], ranked[i + len(group)]):
                group.append(ranked[i + len(group)])
        for reading in group:
            reading["rank"] = i + 1
            reading["tied"] = len(group) > 1
        groups.append(group)
        i += len(group)
    return groups
