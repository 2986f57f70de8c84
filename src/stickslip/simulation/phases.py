"""Stick and slip phases of a long exact trajectory: their durations and the velocity while sliding.

The paper's model alternates between stuck periods (V' = 0) and sliding
ones. :func:`phase_durations` reads the lengths of both from the exact stick
and restart times of a recorded run (:func:`stickslip.simulation.trajectory.recorded_intervals`),
:func:`sliding_velocities` samples V' uniformly in time while the particle
slides, from the exact piecewise-quadratic solution, and :func:`phase_statistics`
gathers their distributions at a few T' into one self-describing dataset
(``results/<run>/phases.nc``, drawn by the figures ``phase_durations`` and
``sliding_velocity``).
"""

from __future__ import annotations

import json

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
    rows = []
    for T in T_values:
        run = recorded_intervals(
            T,
            mu=mu,
            distribution=distribution,
            intervals=intervals,
            burn_in=burn_in,
            seed=seed,
            replica=replica,
            tau=tau,
            fluctuating=fluctuating,
            stream=stream,
        )
        stuck, sliding = phase_durations(run)
        velocities, fraction = sliding_velocities(run, samples_per_interval)
        rows.append((run, stuck, sliding, velocities, fraction))
    run = rows[0][0]

    def per_T(function):
        return np.array([function(*row) for row in rows], dtype=float)

    def mean(values):
        return float(values.mean()) if values.size else np.nan

    def bounds(edges):
        return np.column_stack((edges[:-1], edges[1:]))

    def centres(edges):
        return np.sqrt(edges[:-1] * edges[1:])

    return xr.Dataset(
        {
            "stuck_density": (
                ("T", "duration"),
                np.array([_density(row[1], DURATION_EDGES) for row in rows]),
                {"long_name": "density of the durations of the stuck periods", "units": _ONE},
            ),
            "sliding_density": (
                ("T", "duration"),
                np.array([_density(row[2], DURATION_EDGES) for row in rows]),
                {"long_name": "density of the durations of the sliding periods", "units": _ONE},
            ),
            "velocity_density": (
                ("T", "velocity"),
                np.array([_density(row[3], VELOCITY_EDGES) for row in rows]),
                {"long_name": "density of V' over the time spent sliding", "units": _ONE},
            ),
            "stuck_periods": (
                "T",
                per_T(lambda r, stuck, *_: stuck.size),
                {"long_name": "complete stuck periods", "units": _ONE},
            ),
            "sliding_periods": (
                "T",
                per_T(lambda r, stuck, sliding, *_: sliding.size),
                {"long_name": "complete sliding periods", "units": _ONE},
            ),
            "stuck_mean": (
                "T",
                per_T(lambda r, stuck, *_: mean(stuck)),
                {"long_name": "mean duration of a stuck period, t'", "units": _ONE},
            ),
            "sliding_mean": (
                "T",
                per_T(lambda r, stuck, sliding, *_: mean(sliding)),
                {"long_name": "mean duration of a sliding period, t'", "units": _ONE},
            ),
            "sliding_fraction": (
                "T",
                per_T(lambda *row: row[4]),
                {"long_name": "fraction of the time spent sliding", "units": _ONE},
            ),
            "velocity_sliding_mean": (
                "T",
                per_T(lambda *row: mean(row[3])),
                {"long_name": "mean V' while sliding", "units": _ONE},
            ),
            "duration_bounds": (("duration", "nv"), bounds(DURATION_EDGES)),
            "velocity_bounds": (("velocity", "nv"), bounds(VELOCITY_EDGES)),
        },
        coords={
            "T": ("T", np.array(T_values), {"long_name": "rescaled tangential force T'", "units": _ONE}),
            "duration": (
                "duration",
                centres(DURATION_EDGES),
                {
                    "long_name": "duration of a period, t' (geometric bin centre)",
                    "units": _ONE,
                    "bounds": "duration_bounds",
                },
            ),
            "velocity": (
                "velocity",
                centres(VELOCITY_EDGES),
                {"long_name": "slip velocity V' (geometric bin centre)", "units": _ONE, "bounds": "velocity_bounds"},
            ),
        },
        attrs={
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
        },
    )
