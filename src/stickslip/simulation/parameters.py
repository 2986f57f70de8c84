"""The checks of a simulation's parameters: each value, or a ValueError naming it and saying why.

:func:`check_parameters` checks every argument of a simulation as
:func:`stickslip.simulation.replicas.simulate` does, :func:`check_value` one
of them and :func:`check_T` the T' values, so that a caller (the command
line, its cost estimate) can refuse a bad value before any work. The bounds
on mu, tau and the seed (:data:`MIN_MU`, :data:`MAX_MU`, :data:`MIN_TAU`,
:data:`MAX_TAU`, :data:`MAX_SEED`) say where the time integrals stay
accurate and the results storable.

Explained in docs/guide/model.md.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from ..model.integrators import FLUCTUATING_FORCES, parse_integrator

#: Largest seed accepted: seeds are stored as signed 64-bit NetCDF attributes.
MAX_SEED = 2**63 - 1

#: Largest rearrangement time and friction coefficient accepted. Over an
#: interval V' grows like mu tau and the integral of V'^2 like mu^2 tau^3, so
#: far above these the accumulators overflow to inf and the averages come out
#: NaN with no warning (tau = 1e300 or mu = 1e300 does); at the bounds mu^2
#: tau^3 is 1e30 per interval, far from overflow for any feasible run. The
#: paper's values are tau = 1 and mu of order 1. config/schema.yaml repeats
#: both bounds.
MAX_TAU = 1e6
MAX_MU = 1e6

#: Smallest rearrangement time and friction coefficient accepted. In units of
#: tau and mu tau the equation of motion is the same for all of them: <V'>
#: scales as mu tau, theta' as (mu tau)^2, the sliding fraction and the
#: sticks per interval not at all. Scanned over decades with
#: :func:`~stickslip.simulation.replicas.simulate` (3 T', 2 replicas x 3000
#: intervals, one seed), the rescaled results match
#: those at mu = tau = 1 to 1e-13 down to mu = 1e-153 (tau = 1), tau = 1e-103
#: (mu = 1) and mu = tau = 1e-61, and break off within a few decades below:
#: there mu^2 (the discriminant of the stick time), tau^3 (the powers of the
#: interval in its integrals) and mu^2 tau^3 (the integral of V'^2 over one
#: interval) underflow, below the smallest normal double 2.2e-308 (mu = 1e-160
#: gives a sliding fraction 0.3 % off and theta' 40 % off; tau = 1e-110 <V'>
#: 38 % off; tau = 1e-300 <V'> = 0 and theta' NaN). The bounds mirror the
#: upper ones: at both, mu^2 tau^3 is 1e-30 per interval, as far from
#: underflow as the upper bounds are from overflow. config/schema.yaml
#: repeats both bounds.
MIN_TAU = 1e-6
MIN_MU = 1e-6


def _positive(name, value, what, low, high):
    """``value`` as a float in [low, high] (low > 0), else ValueError naming ``name`` and the value.

    ``what`` names the quantity in the message (``"the friction coefficient"``).
    """
    # bool is a Real subclass, and a string or None would only fail later
    # inside numpy, with a message naming neither the argument nor the value.
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} = {value!r}: {what} must be a number, got {type(value).__name__}")
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value!r}: {what} must be > 0")
    if value > high:
        raise ValueError(
            f"{name} = {value!r}: {what} must be at most {high:g}; beyond that the time integrals "
            "of V' and V'^2 overflow and the averages come out NaN"
        )
    if value < low:
        raise ValueError(
            f"{name} = {value!r}: {what} must be at least {low:g}; below that the time integrals "
            "of V' and V'^2 underflow and the averages come out wrong or NaN"
        )
    return value


def check_integer(name, value, low, high=None):
    """``value`` as an int in [low, high], else ValueError naming ``name`` and the value.

    Integer-valued floats (``2.0``) are accepted; ``1.5``, NaN, inf, None and
    bools are not (``int()`` would truncate 1.5 to 1 silently).
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} = {value!r}: must be an integer, got {type(value).__name__}")
    if isinstance(value, numbers.Integral):
        value = int(value)
    elif math.isfinite(value) and float(value).is_integer():
        value = int(value)
    else:
        raise ValueError(f"{name} = {value!r}: must be an integer")
    if value < low or (high is not None and value > high):
        bound = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise ValueError(f"{name} = {value!r}: must be an integer {bound}")
    return value


def _check_seed(name, value):
    """A seed as an int in [0, MAX_SEED] (numpy's SeedSequence and NetCDF attributes take no other)."""
    try:
        return check_integer(name, value, 0, MAX_SEED)
    except ValueError as error:
        raise ValueError(f"{error} (2**63 - 1: seeds are stored as 64-bit NetCDF attributes)") from None


def check_T(T) -> np.ndarray:
    """T' values as a non-empty 1-D float array, each in [0, 1), else ValueError naming the value."""
    raw = np.atleast_1d(np.asarray(T))
    # asarray(..., dtype=float) would turn '0.5' into 0.5; refuse non-numbers instead.
    if raw.dtype.kind not in "iuf":
        raise ValueError(f"T = {T!r}: must be numbers (T' values), got {raw.dtype}")
    T = raw.astype(float)
    if T.ndim != 1 or T.size == 0:
        raise ValueError(f"T = {T!r}: must be a non-empty 1-D array of T' values")
    bad = T[~np.isfinite(T) | (T < 0) | (T >= 1)]
    if bad.size:
        raise ValueError(
            f"T = {float(bad[0])!r}: T' must be in [0, 1); at T' >= 1 the mean force drives "
            "the particle and it accelerates without bound (no steady state)"
        )
    return T


def check_value(name: str, value):
    """One parameter checked as :func:`~stickslip.simulation.replicas.simulate` checks it: the value, or ValueError.

    Parameters
    ----------
    name : {"mu", "intervals", "burn_in", "replicas", "tau", "seed", "fluctuating", "integrator"}
        The keyword of :func:`~stickslip.simulation.replicas.simulate`.
    value
        Its value.

    Returns
    -------
    float, int or str
        The value as :func:`~stickslip.simulation.replicas.simulate` uses it (``2.0`` intervals become 2).

    Raises
    ------
    ValueError
        Reading ``name = value: reason``.
    """
    if name == "mu":
        return _positive("mu", value, "the friction coefficient", MIN_MU, MAX_MU)
    if name == "tau":
        return _positive("tau", value, "the rearrangement time", MIN_TAU, MAX_TAU)
    if name in ("intervals", "replicas"):
        return check_integer(name, value, 1)
    if name == "burn_in":
        return check_integer(name, value, 0)
    if name == "seed":
        return _check_seed("seed", value)
    if name == "fluctuating":
        if not isinstance(value, str) or value not in FLUCTUATING_FORCES:
            raise ValueError(f"fluctuating = {value!r}: choose one of {FLUCTUATING_FORCES}")
        return value
    if name == "integrator":
        parse_integrator(value)
        return value
    raise KeyError(name)


def check_parameters(T, mu, intervals, burn_in, replicas, tau, fluctuating, integrator="exact", seed=0):
    """The validated parameters of a simulation: (T as a 1-D float array, and a dict of the rest).

    :func:`~stickslip.simulation.replicas.simulate_dict` checks its arguments
    so; a caller that must check them before it decides to run (the CLI's
    cost estimate) calls it first.

    Raises
    ------
    ValueError
        If a parameter is invalid; every message reads ``name = value: reason``.
    """
    T = check_T(T)
    given = {"mu": mu, "intervals": intervals, "burn_in": burn_in, "replicas": replicas, "tau": tau, "seed": seed}
    checked = {name: check_value(name, value) for name, value in given.items()}
    check_value("fluctuating", fluctuating)
    check_value("integrator", integrator)
    return T, checked
