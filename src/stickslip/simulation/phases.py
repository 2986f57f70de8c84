"""Stick and slip phases of a long exact trajectory: their durations and the velocity while sliding.

The paper's model alternates between stuck periods (V' = 0) and sliding
ones. :func:`phase_durations` reads the lengths of both from the exact stick
and restart times of a recorded run (:func:`stickslip.simulation.trajectory.recorded_intervals`),
:func:`sliding_velocities` samples V' uniformly in time while the particle
slides, from the exact piecewise-quadratic solution, and :func:`phase_statistics`
gathers their distributions at a few T' into one self-describing dataset
(``results/<run>/phases.nc``, drawn by the figures ``phase_durations`` and
``sliding_velocity``).

Explained in docs/guide/reproducing.md.
"""

from __future__ import annotations

import json
from typing import NamedTuple

import numpy as np

from ..defaults import DEFAULT_MU, DEFAULT_STREAM
from ..model import dynamics
from .parameters import check_integer
from .trajectory import RecordedIntervals, recorded_intervals

_ONE = "1"

#: Bin edges of the durations, t' (log-spaced: they span decades), and of V' while sliding.
DURATION_EDGES = np.geomspace(1e-4, 1e3, 71)
VELOCITY_EDGES = np.geomspace(1e-6, 1e2, 81)


def phase_durations(run: RecordedIntervals) -> tuple[np.ndarray, np.ndarray]:
    """The durations of the complete stuck and sliding periods of a recorded run, in t'.

    A stuck period runs from a stick to the next restart, a sliding one from
    a restart to the next stick; the first and the last period, cut by the
    ends of the record, are left out. A particle at rest at a node that
    slides from it restarts there (time 0 of the interval).

    Parameters
    ----------
    run : RecordedIntervals
        A recorded run (:func:`stickslip.simulation.trajectory.recorded_intervals`).

    Returns
    -------
    stuck, sliding : ndarray
        The durations, t', in the order they occur.

    Raises
    ------
    RuntimeError
        If the events do not alternate, stick and restart (a kernel fault).
    """
    start = np.arange(run.slides.size) * run.tau
    sticks = start[run.t_stick >= 0] + run.t_stick[run.t_stick >= 0]
    at_node = run.slides & (run.v_start == 0.0) & (run.t_restart < 0)
    restarts = np.concatenate((start[run.t_restart >= 0] + run.t_restart[run.t_restart >= 0], start[at_node]))
    times = np.concatenate((sticks, restarts))
    is_restart = np.concatenate((np.zeros(sticks.size, bool), np.ones(restarts.size, bool)))
    order = np.argsort(times, kind="stable")
    times, is_restart = times[order], is_restart[order]
    if np.any(is_restart[1:] == is_restart[:-1]):
        raise RuntimeError("stick and restart events do not alternate")
    durations = np.diff(times)
    return durations[~is_restart[:-1]], durations[is_restart[:-1]]


def sliding_velocities(run: RecordedIntervals, samples_per_interval: int) -> tuple[np.ndarray, float]:
    """V' at times uniform in t' (the middles of ``samples_per_interval`` cells an interval) where it slides.

    Parameters
    ----------
    run : RecordedIntervals
        A recorded run.
    samples_per_interval : int
        Sample times per interval (>= 1).

    Returns
    -------
    velocities : ndarray
        V' at the sample times at which the particle slides: a sample of V'
        weighted by time while sliding.
    sliding_fraction : float
        The fraction of the sample times at which it slides.
    """
    samples_per_interval = check_integer("samples_per_interval", samples_per_interval, 1)
    g0, g1, _, _ = dynamics.drive_coefficients.py_func(run.nodes[:-1], run.nodes[1:], run.T, run.tau, run.tangential)
    s = (np.arange(samples_per_interval) + 0.5) * run.tau / samples_per_interval
    g0, g1, v0 = g0[:, None], g1[:, None], run.v_start[:, None]
    stick = np.where(run.t_stick >= 0, run.t_stick, np.inf)[:, None]
    restart = np.where(run.t_restart >= 0, run.t_restart, np.inf)[:, None]
    first = run.slides[:, None] & (s < stick)
    after = s >= restart
    v = np.where(first, np.maximum(v0 + run.mu * (g0 * s + 0.5 * g1 * s**2), 0.0), 0.0)
    v = np.where(after, 0.5 * run.mu * g1 * (s - restart) ** 2, v)
    sliding = first | after
    return v[sliding], float(sliding.mean())


def _density(values: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Counts over (number of values x bin width): a density whose integral is the fraction inside the edges."""
    counts, _ = np.histogram(values, bins=edges)
    return counts / (max(values.size, 1) * np.diff(edges))


def phase_statistics(
    T_values,
    *,
    mu: float = DEFAULT_MU,
    distribution=None,
    intervals: int = 20000,
    burn_in: int = 1000,
    seed: int = 0,
    replica: int = 0,
    tau: float = 1.0,
    fluctuating: str = "P",
    samples_per_interval: int = 20,
    stream: int = DEFAULT_STREAM,
):
    """The distributions of the stuck and sliding durations and of V' while sliding, at each T'.

    Each T' runs one replica's forces (the same at every T') over
    ``intervals`` intervals after ``burn_in``, exactly, as
    :func:`stickslip.simulation.trajectory.trajectory` does.

    Parameters
    ----------
    T_values : sequence of float
        The T' values, each in [0, 1).
    mu, distribution, intervals, burn_in, seed, replica, tau, fluctuating, stream
        As for :func:`stickslip.simulation.trajectory.trajectory`.
    samples_per_interval : int
        Sample times of V' per interval (:func:`sliding_velocities`).

    Returns
    -------
    xarray.Dataset
        Dims ``T``, ``duration`` (log-spaced bins of t', bounds ``duration_bounds``)
        and ``velocity`` (log-spaced bins of V', bounds ``velocity_bounds``):
        ``stuck_density`` and ``sliding_density`` (T, duration), densities of the
        durations of complete periods; ``velocity_density`` (T, velocity), the
        density of V' over the time spent sliding; per T' the numbers of periods,
        their mean durations, the fraction of time sliding and the mean V' while sliding.
    """
    import xarray as xr  # as in simulate: loaded only once the work is done

    T_values = [float(T) for T in np.atleast_1d(np.asarray(T_values, dtype=float))]
    settings = {
        "mu": mu,
        "distribution": distribution,
        "intervals": intervals,
        "burn_in": burn_in,
        "seed": seed,
        "replica": replica,
        "tau": tau,
        "fluctuating": fluctuating,
        "stream": stream,
    }
    phases = [_phases_at(T, samples_per_interval, settings) for T in T_values]
    variables = {
        name: (
            ("T", bins),
            np.array([_density(getattr(one, field), _EDGES[bins]) for one in phases]),
            {"long_name": long_name, "units": _ONE},
        )
        for name, (bins, field, long_name) in _DENSITIES.items()
    }
    variables |= {
        name: ("T", np.array([value(one) for one in phases], dtype=float), {"long_name": long_name, "units": _ONE})
        for name, (long_name, value) in _PER_T.items()
    }
    variables |= {f"{bins}_bounds": ((bins, "nv"), np.column_stack((e[:-1], e[1:]))) for bins, e in _EDGES.items()}
    coords = {"T": ("T", np.array(T_values), {"long_name": "rescaled tangential force T'", "units": _ONE})}
    coords |= {
        bins: (
            bins,
            np.sqrt(e[:-1] * e[1:]),
            {"long_name": _CENTRE_NAMES[bins], "units": _ONE, "bounds": f"{bins}_bounds"},
        )
        for bins, e in _EDGES.items()
    }
    return xr.Dataset(variables, coords=coords, attrs=_attributes(phases[0].run, fluctuating, samples_per_interval))


class _Phases(NamedTuple):
    """One T' of :func:`phase_statistics`: its recorded run, the durations of its periods and V' while sliding."""

    run: RecordedIntervals
    stuck: np.ndarray
    sliding: np.ndarray
    velocities: np.ndarray
    sliding_fraction: float


def _phases_at(T: float, samples_per_interval: int, settings: dict) -> _Phases:
    """Record the run at ``T`` (:func:`stickslip.simulation.trajectory.recorded_intervals`) and read its phases."""
    run = recorded_intervals(T, **settings)
    stuck, sliding = phase_durations(run)
    velocities, fraction = sliding_velocities(run, samples_per_interval)
    return _Phases(run, stuck, sliding, velocities, fraction)


def _mean(values: np.ndarray) -> float:
    return float(values.mean()) if values.size else np.nan


#: The bins of :func:`phase_statistics`' densities: their dimension -> edges.
_EDGES = {"duration": DURATION_EDGES, "velocity": VELOCITY_EDGES}

#: The long names of the bins' (geometric) centres, by dimension.
_CENTRE_NAMES = {
    "duration": "duration of a period, t' (geometric bin centre)",
    "velocity": "slip velocity V' (geometric bin centre)",
}

#: The densities of :func:`phase_statistics`: name -> (bins, the field of :class:`_Phases` binned, long name).
_DENSITIES = {
    "stuck_density": ("duration", "stuck", "density of the durations of the stuck periods"),
    "sliding_density": ("duration", "sliding", "density of the durations of the sliding periods"),
    "velocity_density": ("velocity", "velocities", "density of V' over the time spent sliding"),
}

#: The numbers of :func:`phase_statistics` per T': name -> (long name, its value at one T').
_PER_T = {
    "stuck_periods": ("complete stuck periods", lambda one: one.stuck.size),
    "sliding_periods": ("complete sliding periods", lambda one: one.sliding.size),
    "stuck_mean": ("mean duration of a stuck period, t'", lambda one: _mean(one.stuck)),
    "sliding_mean": ("mean duration of a sliding period, t'", lambda one: _mean(one.sliding)),
    "sliding_fraction": ("fraction of the time spent sliding", lambda one: one.sliding_fraction),
    "velocity_sliding_mean": ("mean V' while sliding", lambda one: _mean(one.velocities)),
}


def _attributes(run: RecordedIntervals, fluctuating: str, samples_per_interval: int) -> dict:
    """The global attributes of :func:`phase_statistics`: the settings of its runs."""
    return {
        "title": "Stick-slip of one particle: durations of the stuck and sliding periods, and V' while sliding",
        "mu": run.mu,
        "tau": run.tau,
        "fluctuating_force": fluctuating,
        "distribution": json.dumps(run.distribution.compact_spec, sort_keys=True),
        "distribution_label": run.distribution.label,
        "intervals": run.intervals,
        "burn_in": run.burn_in,
        "seed": run.seed,
        "replica": run.replica,
        "samples_per_interval": int(samples_per_interval),
        **({"force_stream": run.stream} if run.stream != 1 else {}),
    }
