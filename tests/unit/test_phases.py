"""The stick and slip phases of a long exact trajectory: durations, time sliding and V' while sliding."""

import dataclasses

import numpy as np
import pytest

from stickslip.model import dynamics
from stickslip.simulation import phases
from stickslip.simulation.trajectory import recorded_intervals, trajectory

MU, TAU = 0.6438, 1.0


@pytest.fixture(scope="module", params=[0.2, 0.5, 0.8])
def run(request):
    return recorded_intervals(request.param, mu=MU, intervals=3000, burn_in=200, seed=7, tau=TAU)


@pytest.fixture(scope="module")
def events(run):
    """The run's events from its trajectory (:func:`_events`), computed once for the tests that compare with them."""
    return _events(run)


def _kernel_sums(run):
    """The exact kernel's accumulators over the recorded intervals, started from the record's first velocity."""
    velocity = np.array([[run.v_start[0]]])
    acc = np.zeros((1, 1, dynamics.N_ACC))
    dynamics.advance(run.nodes.reshape(1, -1), np.array([run.T]), run.mu, run.tau, run.tangential, 0, velocity, acc)
    return acc[0, 0]


def _events(run):
    """Times of the sticks and restarts from the trajectory's own event list (another code path)."""
    trace = trajectory(run.T, mu=run.mu, intervals=run.intervals, burn_in=run.burn_in, seed=run.seed, tau=run.tau,
                       samples_per_interval=2)  # fmt: skip
    return trace["event_time"].values, trace["event_kind"].values.astype(str)


def test_durations_of_a_hand_made_record():
    # Interval 0 slides and sticks at 0.25; 1 is stuck; 2 restarts at 0.5;
    # 3 slides through; 4 sticks at 0.75 and restarts at 0.9; 5 sticks at 0.1.
    base = recorded_intervals(0.5, mu=MU, intervals=6, burn_in=0, seed=0)
    run = dataclasses.replace(
        base,
        v_start=np.array([0.3, 0.0, 0.0, 0.2, 0.1, 0.05]),
        slides=np.array([True, False, False, True, True, True]),
        t_stick=np.array([0.25, -1, -1, -1, 0.75, 0.1]),
        t_restart=np.array([-1, -1, 0.5, -1, 0.9, -1]),
    )
    stuck, sliding = phases.phase_durations(run)
    np.testing.assert_allclose(stuck, [2.5 - 0.25, 4.9 - 4.75])
    np.testing.assert_allclose(sliding, [4.75 - 2.5, 5.1 - 4.9])


def test_a_restart_at_a_node_counts_and_events_must_alternate():
    base = recorded_intervals(0.5, mu=MU, intervals=3, burn_in=0, seed=0)
    at_node = dataclasses.replace(
        base,
        v_start=np.array([0.3, 0.0, 0.1]),
        slides=np.array([True, True, True]),
        t_stick=np.array([0.5, 0.5, -1]),
        t_restart=np.array([-1, -1, -1]),
    )
    stuck, sliding = phases.phase_durations(at_node)
    np.testing.assert_allclose(stuck, [0.5])
    np.testing.assert_allclose(sliding, [0.5])
    broken = dataclasses.replace(at_node, v_start=np.array([0.3, 0.2, 0.1]))
    with pytest.raises(RuntimeError, match="alternate"):
        phases.phase_durations(broken)


def test_durations_are_the_gaps_between_the_trajectorys_events(run, events):
    stuck, sliding = phases.phase_durations(run)
    times, kinds = events
    gaps = np.diff(times)
    np.testing.assert_allclose(stuck, gaps[kinds[:-1] == "stick"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(sliding, gaps[kinds[:-1] == "restart"], rtol=1e-12, atol=1e-12)


def test_time_sliding_and_sticks_are_the_exact_kernels(run, events):
    sums = _kernel_sums(run)
    _, sliding = phases.phase_durations(run)
    times, kinds = events
    total = run.intervals * run.tau
    # The periods cut by the record's ends, sliding if the first event is a stick, the last a restart.
    ends = (times[0] if kinds[0] == "stick" else 0.0) + (total - times[-1] if kinds[-1] == "restart" else 0.0)
    assert sliding.sum() + ends == pytest.approx(sums[dynamics.ACC_SLIDE_TIME], rel=1e-9)
    assert np.count_nonzero(kinds == "stick") == sums[dynamics.ACC_STICKS]
    # Sampled on a grid of cells tau/m, the time sliding is off by at most one cell an event.
    m = 20
    velocities, fraction = phases.sliding_velocities(run, m)
    exact = sums[dynamics.ACC_SLIDE_TIME] / sums[dynamics.ACC_TIME]
    assert abs(fraction - exact) <= times.size * (run.tau / m) / total
    assert (velocities >= 0).all()


def test_sliding_velocities_are_the_trajectorys_at_the_same_times(run):
    # trajectory() evaluates V' on j tau / (2 m) (and the event times), interval by interval:
    # its odd j are the middles of the m cells sliding_velocities samples.
    m = 4
    short = dataclasses.replace(run, intervals=200, nodes=run.nodes[:201], v_start=run.v_start[:200],
                                slides=run.slides[:200], t_stick=run.t_stick[:200], t_restart=run.t_restart[:200])  # fmt: skip
    velocities, _ = phases.sliding_velocities(short, m)
    trace = trajectory(run.T, mu=run.mu, intervals=200, burn_in=run.burn_in, seed=run.seed, tau=run.tau,
                       samples_per_interval=2 * m)  # fmt: skip
    t = trace["t"].values
    targets = (np.arange(200)[:, None] * run.tau + (np.arange(m) + 0.5) * run.tau / m).ravel()
    index = np.searchsorted(t, targets - 1e-9)
    assert np.allclose(t[index], targets, rtol=0, atol=1e-9)
    on = trace["sliding"].values[index] == 1
    np.testing.assert_allclose(velocities, trace["velocity"].values[index][on], rtol=1e-9, atol=1e-15)


def test_phase_statistics_dataset():
    ds = phases.phase_statistics([0.3, 0.7], mu=MU, intervals=2000, burn_in=100, seed=3, samples_per_interval=10)
    assert ds["stuck_density"].dims == ("T", "duration") and ds["velocity_density"].dims == ("T", "velocity")
    for name, var in ds.data_vars.items():
        if not name.endswith("_bounds"):
            assert var.attrs["units"] == "1" and var.attrs["long_name"], name
    widths = np.diff(ds["duration_bounds"].values, axis=1)[:, 0]
    # Every complete period falls inside the bins (from 1e-4 to 1e3 t'): the densities integrate to 1.
    np.testing.assert_allclose((ds["stuck_density"] * widths).sum("duration"), 1.0, rtol=1e-12)
    np.testing.assert_allclose((ds["sliding_density"] * widths).sum("duration"), 1.0, rtol=1e-12)
    # More pull, more time sliding.
    assert ds["sliding_fraction"].values[1] > ds["sliding_fraction"].values[0]
    mean_cycle = ds["stuck_mean"] + ds["sliding_mean"]
    # The fraction of time sliding is the mean sliding period over the mean cycle, within a cycle of 2000 t'.
    np.testing.assert_allclose(
        ds["sliding_fraction"], ds["sliding_mean"] / mean_cycle, atol=2 * mean_cycle.max() / 2000
    )
