"""The integrators' and the fluctuating force's names, read without loading the compiled kernels.

The configuration checks these names when a call is planned; the kernels
(:mod:`stickslip.model.dynamics`) are compiled by numba, which a planning
process has no use for.

Explained in docs/guide/model.md.
"""

from __future__ import annotations

import math

#: Integrator names: "exact", or "euler-<dt>" with dt > 0 in units of t'.
EXACT = "exact"
EULER_PREFIX = "euler-"


def parse_integrator(name, key: str = "integrator"):
    """The Euler step of an integrator name, None for the exact kernel.

    Parameters
    ----------
    name : str
        ``"exact"`` or ``"euler-<dt>"`` (e.g. ``"euler-0.01"``).
    key : str
        Config path of the value, the prefix of error messages.

    Returns
    -------
    float or None
        dt (> 0, finite) for Euler; None for the exact kernel.
    """
    if name == EXACT:
        return None
    if isinstance(name, str) and name.startswith(EULER_PREFIX):
        try:
            dt = float(name[len(EULER_PREFIX) :])
        except ValueError:
            dt = math.nan
        if math.isfinite(dt) and dt > 0:
            return dt
    raise ValueError(
        f"{key} = {name!r}: choose 'exact' or 'euler-<dt>' with a step dt > 0 in units of t' (e.g. 'euler-0.01')"
    )


def integrator_words(name: str) -> str:
    """An integrator in plain words, for the reports (``"integrated exactly, event by event"``)."""
    dt = parse_integrator(name)
    if dt is None:
        return "integrated exactly, event by event"
    return f"integrated by forward Euler at the step dt = {dt:g}"


#: Which force carries the fluctuation: the normal force P' (the paper) or the
#: tangential force T' (then P' = 1 and T'(t) = T' times the node value).
FLUCTUATING_FORCES = ("P", "T")
