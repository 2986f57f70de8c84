"""A short recorded trajectory of one replica: the forces, V'(t'), the sliding flag and the exact events (figure 2).

:func:`trajectory` runs the forces of one replica's stream
(:mod:`stickslip.simulation.replicas`) through the exact kernel and samples
its piecewise-quadratic solution, with the stick and restart times added to
the grid so that no kink is cut.

Explained in docs/guide/reproducing.md.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..defaults import DEFAULT_MU, DEFAULT_STREAM
from ..forces.distributions import check_stream, make_distribution
from ..model import dynamics
from .parameters import check_integer, check_parameters
from .replicas import draw_nodes, replica_generator

if TYPE_CHECKING:
    import xarray as xr

_ONE = "1"


@dataclass(frozen=True)
class RecordedIntervals:
    """One replica's intervals after its burn-in, run through the exact kernel at one T'.

    Attributes
    ----------
    T, mu, tau : float
        The checked parameters.
    distribution : ForceDistribution
        The force distribution.
    tangential : bool
        Whether T' fluctuates (else P').
    intervals, burn_in, seed, replica, stream : int
        The checked settings.
    nodes : ndarray, shape (intervals + 1,)
        The fluctuating force at the nodes of the recorded intervals.
    v_start : ndarray, shape (intervals,)
        V' at the start of each interval.
    slides : ndarray of bool, shape (intervals,)
        Whether it slides from the start of the interval.
    t_stick, t_restart : ndarray, shape (intervals,)
        Time within the interval of its stick and of its restart, t' (-1: none).
    """

    T: float
    mu: float
    tau: float
    distribution: object
    tangential: bool
    intervals: int
    burn_in: int
    seed: int
    replica: int
    stream: int
    nodes: np.ndarray
    v_start: np.ndarray
    slides: np.ndarray
    t_stick: np.ndarray
    t_restart: np.ndarray


def recorded_intervals(
    T: float,
    *,
    mu: float = DEFAULT_MU,
    distribution=None,
    intervals: int = 20,
    burn_in: int = 100,
    seed: int = 0,
    replica: int = 0,
    tau: float = 1.0,
    fluctuating: str = "P",
    stream: int = DEFAULT_STREAM,
) -> RecordedIntervals:
    """One replica's forces run through the exact kernel: each interval's start, stick and restart.

    The arguments are those of :func:`trajectory` (checked the same way);
    ``burn_in`` intervals are run first, from rest, and not recorded.
    """
    distribution = make_distribution(distribution)
    T_arr, checked = check_parameters(T, mu, intervals, burn_in, 1, tau, fluctuating, seed=seed)
    if T_arr.size != 1:
        raise ValueError(f"T = {T!r}: must be one T' value")
    T = float(T_arr[0])
    mu, intervals, burn_in, tau, seed = (checked[name] for name in ("mu", "intervals", "burn_in", "tau", "seed"))
    replica = check_integer("replica", replica, 0)
    stream = check_stream(stream)
    nodes = draw_nodes(
        replica_generator(seed, distribution, replica, stream), distribution, burn_in + intervals, stream
    )
    tangential = fluctuating == "T"
    velocity = np.zeros((1, 1))
    acc = np.zeros((1, 1, dynamics.N_ACC))
    burn = nodes[: burn_in + 1].reshape(1, -1)
    dynamics.advance(burn, np.array([T]), float(mu), float(tau), tangential, burn_in, velocity, acc)
    recorded = nodes[burn_in:]
    v_start, slides, t_stick, t_restart = dynamics.record(
        recorded, T, float(mu), float(tau), tangential, velocity[0, 0]
    )
    return RecordedIntervals(
        T,
        float(mu),
        float(tau),
        distribution,
        tangential,
        intervals,
        burn_in,
        seed,
        replica,
        stream,
        recorded,
        v_start,
        slides,
        t_stick,
        t_restart,
    )


def trajectory(
    T: float,
    *,
    mu: float = DEFAULT_MU,
    distribution=None,
    intervals: int = 20,
    burn_in: int = 100,
    seed: int = 0,
    replica: int = 0,
    tau: float = 1.0,
    fluctuating: str = "P",
    samples_per_interval: int = 200,
    stream: int = DEFAULT_STREAM,
) -> xr.Dataset:
    """A short recorded trajectory: P'(t), V'(t), the sliding flag and the exact events.

    The forces are those of ``replica``'s stream; ``burn_in`` intervals are run
    first so that the record starts in the steady state. V'(t) is evaluated
    from the exact piecewise-quadratic solution on a uniform grid of
    ``samples_per_interval`` points per interval, with the stick and restart
    times added to the grid so that no kink is cut. The arguments are those
    of :func:`~stickslip.simulation.replicas.simulate` (one T' value),
    checked the same way, plus ``replica`` (an integer >= 0),
    ``samples_per_interval`` (>= 2) and ``stream`` (the force stream version,
    as in :func:`~stickslip.simulation.replicas.simulate`).

    Returns
    -------
    xarray.Dataset
        Dims ``t`` (the sampled rescaled time t'), ``event`` and ``node`` as
        described in the data contract. The time dimension is not called
        ``time``: t' is dimensionless, not a CF time coordinate (whose units
        are "<unit> since <epoch>"), and CF tools take a ``time`` for one.
    """
    samples_per_interval = check_integer("samples_per_interval", samples_per_interval, 2)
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
    sampled = _sampled(run, samples_per_interval)
    import xarray as xr  # as in simulate: loaded only once the work is done

    return xr.Dataset(
        _variables(run, sampled, fluctuating),
        coords={
            "t": (
                "t",
                sampled.times,
                {"long_name": "rescaled time t' (from the end of the burn-in)", "units": _ONE},
            )
        },
        attrs={
            "title": "Stick-slip of one particle under a fluctuating force: a recorded trajectory",
            "T": run.T,
            "mu": float(run.mu),
            "tau": float(run.tau),
            "fluctuating_force": fluctuating,
            # Compact: an empirical density's table is stored apart, once (stickslip.forces.tables).
            "distribution": json.dumps(run.distribution.compact_spec, sort_keys=True),
            "distribution_label": run.distribution.label,
            "seed": int(run.seed),
            "replica": int(run.replica),
            "burn_in": int(run.burn_in),
            **({"force_stream": stream} if stream != 1 else {}),
        },
    )


@dataclass(frozen=True)
class _Sampled:
    """A recorded run sampled in time (:func:`_sampled`): each array of shape (samples,) or (events,)."""

    times: np.ndarray
    fluctuating: np.ndarray
    velocity: np.ndarray
    sliding: np.ndarray
    event_time: np.ndarray
    event_kind: np.ndarray


def _sampled(run: RecordedIntervals, samples_per_interval: int) -> _Sampled:
    """V', the fluctuating force and the sliding flag on each interval's grid, its stick and restart times added."""
    T, mu, tau, recorded = run.T, run.mu, run.tau, run.nodes
    v_start, slides, t_stick, t_restart = run.v_start, run.slides, run.t_stick, run.t_restart
    grid = np.linspace(0.0, tau, samples_per_interval, endpoint=False)
    times, fluctuating_values, velocities, sliding = [], [], [], []
    event_time, event_kind = [], []
    for i in range(run.intervals):
        g0, g1, _, _ = dynamics.drive_coefficients(recorded[i], recorded[i + 1], T, tau, run.tangential)
        s = np.union1d(grid, [x for x in (t_stick[i], t_restart[i]) if 0.0 <= x < tau])
        first_phase = slides[i] & (s <= (t_stick[i] if t_stick[i] >= 0 else np.inf))
        after_restart = (s >= t_restart[i]) if t_restart[i] >= 0 else np.zeros(s.size, dtype=bool)
        v = np.zeros_like(s)
        v[first_phase] = np.maximum(v_start[i] + mu * (g0 * s[first_phase] + 0.5 * g1 * s[first_phase] ** 2), 0.0)
        v[after_restart] = 0.5 * mu * g1 * (s[after_restart] - t_restart[i]) ** 2
        times.append(i * tau + s)
        fluctuating_values.append(recorded[i] + (recorded[i + 1] - recorded[i]) * s / tau)
        velocities.append(v)
        sliding.append(first_phase | after_restart)
        for x, kind in ((t_stick[i], "stick"), (t_restart[i], "restart")):
            if x >= 0:
                event_time.append(i * tau + x)
                event_kind.append(kind)
    return _Sampled(
        np.concatenate(times),
        np.concatenate(fluctuating_values),
        np.concatenate(velocities),
        np.concatenate(sliding),
        np.asarray(event_time, dtype=float),
        np.asarray(event_kind, dtype=str),
    )


def _variables(run: RecordedIntervals, sampled: _Sampled, fluctuating: str) -> dict:
    """The data variables of :func:`trajectory`: the forces, V', the sliding flag, the events and the nodes."""
    T, values = run.T, sampled.fluctuating
    normal = np.ones_like(values) if run.tangential else values
    tangential_force = T * values if run.tangential else np.full_like(values, T)
    return {
        "normal_force": ("t", normal, {"long_name": "normal force P'", "units": _ONE}),
        "tangential_force": ("t", tangential_force, {"long_name": "tangential force T'", "units": _ONE}),
        "velocity": ("t", sampled.velocity, {"long_name": "slip velocity V'", "units": _ONE}),
        "sliding": (
            "t",
            sampled.sliding.astype(np.int8),
            {"long_name": "1 while sliding, 0 while stuck", "units": _ONE},
        ),
        "event_time": ("event", sampled.event_time, {"long_name": "time of a stick or restart, t'", "units": _ONE}),
        "event_kind": ("event", sampled.event_kind, {"long_name": "event kind (stick or restart)"}),
        "node_time": (
            "node",
            np.arange(run.intervals + 1) * run.tau,
            {"long_name": "node time of the fluctuating force, t'", "units": _ONE},
        ),
        "node_force": (
            "node",
            run.nodes,
            {"long_name": f"fluctuating force {fluctuating}' at the nodes (over its mean for T)", "units": _ONE},
        ),
    }
