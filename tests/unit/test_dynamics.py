"""The exact stick-slip kernel against invariants, limits and independent integrators."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from stickslip.forces.distributions import DEFAULT_SPEC, STREAMS, make_distribution
from stickslip.model import dynamics
from stickslip.simulation.replicas import draw_nodes, replica_generator, simulate
from stickslip.simulation.trajectory import trajectory

EPS = np.finfo(float).eps


def default_nodes(n, seed=0):
    # Force stream 1, the default when these seeds were chosen (the tolerances are set on its nodes).
    distribution = make_distribution(DEFAULT_SPEC)
    return draw_nodes(replica_generator(seed, distribution, 0, stream=1), distribution, n, stream=1)


def run(nodes, T, mu=1.0, tau=1.0, tangential=False, n_skip=0):
    """One lane of the kernel: velocities (n_T,) and accumulators (n_T, N_ACC)."""
    T = np.atleast_1d(np.asarray(T, dtype=float))
    velocity = np.zeros((1, T.size))
    acc = np.zeros((1, T.size, dynamics.N_ACC))
    dynamics.advance(nodes.reshape(1, -1), T, mu, tau, tangential, n_skip, velocity, acc)
    return velocity[0], acc[0]


@pytest.mark.parametrize("tangential", [False, True])
@pytest.mark.parametrize("mu", [0.3, 1.0])
def test_drive_integral_equals_velocity_change(tangential, mu):
    # mu * integral of alpha (T' - P') is V'(end) - V'(start) = V'(end): each
    # interval adds a few roundings of O(1) terms, hence the n * 16 eps bound.
    n = 20_000
    nodes = default_nodes(n, seed=3)
    T = np.array([0.05, 0.3, 0.6, 0.9, 0.99])
    velocity, acc = run(nodes, T, mu=mu, tangential=tangential)
    scale = np.maximum(1.0, velocity)
    assert np.all(np.abs(mu * acc[:, dynamics.ACC_DRIVE] - velocity) <= n * 16 * EPS * scale)
    assert (acc[:, dynamics.ACC_STICKS] > 0).sum() >= 3  # the runs exercise sticks and restarts


def _reference_interval(v0, p0, p1, T, mu, h):
    """The same interval by scipy's adaptive RK with event location (no shared code).

    The interval is cut where the force g = T' - P' changes sign, and each
    piece is integrated on its own, so that within a piece V' is monotone:
    it only rises where g > 0, and it can only stop where g < 0. A slide that
    starts from rest and ends a moment later, however short, is then a start
    at one piece's first point and a stop inside the next (an event solver
    started on a root would take that root for the stop, a slide of length 0).
    Each piece is solved in its own units of time and velocity, so a slide
    of 1e-7 or of 1e-16 is resolved as well as one of 1: a decelerating piece
    takes the time the initial deceleration needs to stop the particle.
    """
    slope = (p0 - p1) / h  # dg/ds

    def g(s):
        return T - (p0 + (p1 - p0) * s / h)

    breaks = [0.0, h]
    if slope != 0:
        s_zero = (T - p0) / -slope
        if 0.0 < s_zero < h:
            breaks = [0.0, s_zero, h]
    v, int_v, int_v2, slide = v0, 0.0, 0.0, 0.0
    for start, end in itertools.pairwise(breaks):
        g_mid = g(0.5 * (start + end))
        if v == 0 and g_mid <= 0:
            continue  # at rest and not driven on this piece
        length = end - start
        g_start = g(start)
        time_unit = length
        if g_mid < 0:  # decelerating: the stop, if any, comes after about v / (mu |g|)
            time_unit = v / (mu * -g_start) if g_start < 0 else math.sqrt(2 * v / (mu * abs(slope)))
            time_unit = min(time_unit, length)
        velocity_unit = max(v, mu * max(abs(g_start), abs(g(end))) * time_unit)

        def rhs(u, y, start=start, time_unit=time_unit, velocity_unit=velocity_unit):
            # y = (V'/velocity_unit, and the integrals of it, of its square and of 1 over u)
            return [mu * time_unit / velocity_unit * g(start + time_unit * u), y[0], y[0] ** 2, 1.0]

        def stops(u, y):
            return y[0]

        stops.terminal, stops.direction = True, -1
        sol = solve_ivp(
            rhs,
            (0.0, length / time_unit),
            [v / velocity_unit, 0, 0, 0],
            events=stops if g_mid < 0 else None,
            rtol=1e-12,
            atol=1e-14,
        )
        y = sol.y[:, -1]
        int_v += velocity_unit * time_unit * y[1]
        int_v2 += velocity_unit**2 * time_unit * y[2]
        slide += time_unit * y[3]
        v = 0.0 if sol.status == 1 else velocity_unit * y[0]
    return np.array([v, int_v, int_v2, slide])


def _zero_or_between(low, high):
    # Both codes are double-precision arithmetic on quantities of order 1:
    # below 1e-100 their products (V'^2, the discriminant of the stick
    # quadratic) underflow, which is outside what either is meant to resolve.
    return st.one_of(st.just(0.0), st.floats(low, high))


forces = _zero_or_between(1e-100, 4.0)


@settings(max_examples=300, deadline=None)
@given(
    p0=forces,
    p1=forces,
    v0=_zero_or_between(1e-100, 3.0),
    T=_zero_or_between(1e-100, 0.999),
    mu=st.floats(0.1, 2.0),
    tie=st.sampled_from(["none", "T=P0", "P0=P1"]),
)
# A slide from rest shorter than any step an adaptive solver would take first
# (V' rises and falls back to 0 within 2.4e-7 around the node).
@example(p0=0.0, p1=1.0, v0=0.0, T=1.192092896e-07, mu=1.0, tie="none")
def test_single_interval_matches_solve_ivp(p0, p1, v0, T, mu, tie):
    if tie == "T=P0":
        p0 = T
    elif tie == "P0=P1":
        p1 = p0
    h = 1.0
    g0, g1 = T - p0, (p0 - p1) / h
    # A velocity that only grazes zero is ill-conditioned for any integrator:
    # keep the minimum of the sliding quadratic clear of 0.
    if g1 > 0 and g0 < 0 and v0 > 0:
        s_min = -g0 / g1
        if s_min < h:
            assume(abs(v0 + mu * (g0 * s_min + 0.5 * g1 * s_min**2)) > 1e-6)
    v_end, int_v, int_v2, slide, *_ = dynamics.interval_step(v0, g0, g1, p0, (p1 - p0) / h, h, mu)
    ref = _reference_interval(v0, p0, p1, T, mu, h)
    assert v_end >= 0.0
    np.testing.assert_allclose([v_end, int_v, int_v2, slide], ref, rtol=1e-8, atol=1e-10)


def test_euler_converges_to_exact_kernel():
    nodes = default_nodes(2_000, seed=5)
    for T in (0.3, 0.6, 0.9):
        _, acc = run(nodes, T)
        exact = acc[0, dynamics.ACC_V] / acc[0, dynamics.ACC_TIME]
        errors = []
        for dt in (1e-3, 1e-4):
            euler = dynamics.euler_reference(nodes, T, 1.0, 1.0, False, 0, dt)
            errors.append(abs(euler[dynamics.ACC_V] / euler[dynamics.ACC_TIME] / exact - 1))
        assert errors[0] < 1e-5
        # It converges rather than happening to agree: a tenfold smaller step
        # cuts the error at least threefold (even first order would give ten).
        assert errors[1] < errors[0] / 3


def test_constant_force_limits():
    nodes = np.ones(1_001)
    velocity, acc = run(nodes, [0.2, 0.999])
    assert np.all(velocity == 0) and np.all(acc[:, dynamics.ACC_V] == 0)
    # Above the Coulomb threshold the particle accelerates uniformly: V' = mu (T' - 1) t'.
    mu, T, n = 0.7, 1.5, 1_000
    velocity, acc = run(nodes, T, mu=mu)
    np.testing.assert_allclose(velocity[0] / n, mu * (T - 1), rtol=1e-12)
    np.testing.assert_allclose(acc[0, dynamics.ACC_V] / acc[0, dynamics.ACC_TIME], mu * (T - 1) * n / 2, rtol=1e-12)


def test_velocity_nonnegative_and_finite_along_a_long_record():
    nodes = default_nodes(100_000, seed=11)
    for T in (0.1, 0.5, 0.95):
        v_start, _slides, t_stick, t_restart = dynamics.record(nodes, T, 1.0, 1.0, False, 0.0)
        assert np.all(np.isfinite(v_start)) and np.all(v_start >= 0)
        assert np.all((t_stick == -1) | ((t_stick > 0) & (t_stick <= 1)))
        assert np.all((t_restart == -1) | ((t_restart >= 0) & (t_restart < 1)))


def test_mean_velocity_increases_with_T_within_each_replica():
    ds = simulate(np.linspace(0.05, 0.95, 19), mu=0.6, intervals=20_000, burn_in=100, replicas=4, seed=1)
    v = ds.velocity_mean.values
    for name in ds.data_vars:
        finite = np.isfinite(ds[name].values)
        if name == "normal_force_sliding_mean":  # undefined only if it never slid
            finite |= ds.sliding_fraction.values == 0
        assert finite.all(), name
    assert np.all(v >= 0)
    assert np.all(np.diff(v, axis=0) > 0)


@pytest.mark.parametrize("fluctuating", ["P", "T"])
def test_velocity_over_mu_does_not_depend_on_mu(fluctuating):
    T = [0.2, 0.5, 0.8]
    kw = dict(intervals=20_000, burn_in=50, replicas=2, seed=4, fluctuating=fluctuating)
    a = simulate(T, mu=0.25, **kw)
    b = simulate(T, mu=1.7, **kw)
    np.testing.assert_allclose(a.velocity_mean / 0.25, b.velocity_mean / 1.7, rtol=1e-11)
    np.testing.assert_allclose(a.temperature / 0.25**2, b.temperature / 1.7**2, rtol=1e-9)
    np.testing.assert_allclose(a.sliding_fraction, b.sliding_fraction, rtol=1e-11)
    np.testing.assert_array_equal(a.stick_count, b.stick_count)


@pytest.mark.parametrize("stream", list(STREAMS))
def test_results_are_bit_reproducible_and_common_across_T_sets(stream):
    kw = dict(mu=0.6, intervals=5_000, burn_in=100, replicas=3, seed=9, stream=stream)
    a = simulate([0.3, 0.5, 0.7], **kw)
    b = simulate([0.5], **kw)
    c = simulate([0.3, 0.5, 0.7], **kw)
    for name in a.data_vars:
        np.testing.assert_array_equal(a[name].values, c[name].values)
        np.testing.assert_array_equal(a[name].sel(T=[0.5]).values, b[name].values)
    assert not np.array_equal(a.velocity_mean.isel(replica=0), a.velocity_mean.isel(replica=1))
    if stream != 1:  # stream 1 keeps the attributes and seeds it always had
        assert a.attrs["force_stream"] == stream and f"replica, {stream}))" in a.attrs["seed_derivation"]


@pytest.mark.parametrize(
    "spec, fluctuating, integrator",
    [
        (DEFAULT_SPEC, "P", "exact"),
        ({"family": "gamma", "k": 2.0, "truncate": [0.2, 3.0]}, "T", "exact"),
        ({"family": "exponential"}, "P", "euler-0.25"),
    ],
)
def test_threads_give_bit_identical_results(spec, fluctuating, integrator):
    # Replicas run on a thread pool must give the serial result exactly, in
    # replica order: 9 replicas on 2 and 3 threads (uneven shares), and more
    # threads than replicas; runs longer than one force batch. One thread runs
    # the 9 as one group padded with idle lanes, two as groups of 5 and 4
    # that are not padded.
    from stickslip.simulation.replicas import CHUNK_INTERVALS, PAD_FROM

    assert 5 < PAD_FROM <= 9

    kw = dict(
        mu=0.6,
        distribution=spec,
        intervals=CHUNK_INTERVALS + 500,
        burn_in=50,
        replicas=9,
        seed=4,
        fluctuating=fluctuating,
        integrator=integrator,
    )
    serial = simulate([0.3, 0.7], threads=1, **kw)
    for threads in (2, 3, 8):
        threaded = simulate([0.3, 0.7], threads=threads, **kw)
        assert set(threaded.data_vars) == set(serial.data_vars)
        for name in serial.data_vars:
            assert np.array_equal(serial[name].values, threaded[name].values, equal_nan=True), (threads, name)
        assert threaded.attrs == serial.attrs


@pytest.mark.parametrize("tangential", [False, True])
@pytest.mark.parametrize("lanes", [1, 3, 7, 16])
def test_each_lane_is_bit_identical_to_the_same_lane_run_alone(lanes, tangential):
    # Lane counts that are not a multiple of the vector width run their last
    # lanes in the loop's scalar remainder: both paths must round the same.
    distribution = make_distribution(DEFAULT_SPEC)
    nodes = np.stack([draw_nodes(replica_generator(4, distribution, r), distribution, 3_000) for r in range(lanes)])
    T = np.array([0.05, 0.35, 0.6, 0.95])
    for kernel, extra in ((dynamics.advance, ()), (dynamics.advance_euler, (0.05,))):
        velocity = np.zeros((lanes, T.size))
        acc = np.zeros((lanes, T.size, dynamics.N_ACC))
        kernel(nodes, T, 0.7, 1.0, tangential, 50, *extra, velocity, acc)
        for r in range(lanes):
            alone_v = np.zeros((1, T.size))
            alone = np.zeros((1, T.size, dynamics.N_ACC))
            kernel(nodes[r : r + 1], T, 0.7, 1.0, tangential, 50, *extra, alone_v, alone)
            assert np.array_equal(acc[r], alone[0]) and np.array_equal(velocity[r], alone_v[0]), (kernel, r)


@pytest.mark.parametrize("tangential", [False, True])
@pytest.mark.parametrize("n_skip", [0, 1, 255, 256, 257, 600, 699, 700, 703])
def test_the_burn_in_is_the_same_as_integrating_it_apart(n_skip, tangential):
    # The kernel integrates a block's burn-in intervals and its kept ones in
    # loops of their own: wherever the burn-in ends (in a block of 256, on its
    # edge, past the end), the result must be that of integrating the burn-in
    # first and accumulating from where it left the particle.
    distribution = make_distribution(DEFAULT_SPEC)
    nodes = np.stack([draw_nodes(replica_generator(6, distribution, r), distribution, 700) for r in range(3)])
    T = np.array([0.3, 0.8])
    velocity, acc = np.zeros((3, T.size)), np.zeros((3, T.size, dynamics.N_ACC))
    dynamics.advance(nodes, T, 0.7, 1.0, tangential, n_skip, velocity, acc)
    apart_v, apart = np.zeros((3, T.size)), np.zeros((3, T.size, dynamics.N_ACC))
    burnt = min(n_skip, 700)
    # Contiguous, as the kernel's other callers pass them (no compilation for another layout).
    head, tail = np.ascontiguousarray(nodes[:, : burnt + 1]), np.ascontiguousarray(nodes[:, burnt:])
    dynamics.advance(head, T, 0.7, 1.0, tangential, burnt, apart_v, apart)
    assert not apart.any()
    dynamics.advance(tail, T, 0.7, 1.0, tangential, 0, apart_v, apart)
    assert np.array_equal(velocity, apart_v) and np.array_equal(acc, apart)
    assert np.all(acc[:, :, dynamics.ACC_NODES] == 700 - burnt)


@pytest.mark.parametrize("replicas", [[4, 0, 2], list(range(9))])
def test_replicas_side_by_side_are_the_replicas_run_one_by_one(replicas):
    from stickslip.simulation.replicas import LANES, PAD_FROM, run_replicas

    assert 3 < PAD_FROM <= 9  # so that three replicas run unpadded and nine padded with idle lanes
    distribution = make_distribution(DEFAULT_SPEC)
    args = ([0.2, 0.7], 0.6, distribution, 5_000, 100, 9)
    together = run_replicas(*args, replicas=replicas)
    assert together.shape == (len(replicas), 2, dynamics.N_ACC)
    for lane, r in enumerate(replicas):
        assert np.array_equal(together[lane], run_replicas(*args, replicas=[r])[0]), r
    for bad in ([], list(range(LANES + 1))):
        with pytest.raises(ValueError, match=f"replicas = .*1 to {LANES}"):
            run_replicas(*args, replicas=bad)


def test_kernels_release_the_gil():
    # Without nogil the replica threads of simulate() would run one at a time.
    for kernel in (dynamics.advance, dynamics.advance_euler, dynamics.record):
        assert kernel.targetoptions.get("nogil") is True, kernel.__name__


def test_batches_join_without_a_seam():
    # Runs longer than one batch must see a continuous force: the same result
    # as integrating one long node array.
    from stickslip.simulation.replicas import CHUNK_INTERVALS, run_replicas

    distribution = make_distribution(DEFAULT_SPEC)
    n = 2 * CHUNK_INTERVALS + 123
    # Stream 1, where rtol 1e-13 was set (stream 2's seam: tests/unit/test_streams.py).
    acc = run_replicas([0.4], 1.0, distribution, n - 10, 10, seed=2, replicas=[1], stream=1)[0]
    nodes = draw_nodes(replica_generator(2, distribution, 1, stream=1), distribution, n, stream=1)
    _, whole = run(nodes, 0.4, n_skip=10)
    np.testing.assert_allclose(acc, whole, rtol=1e-13)


def test_trajectory_is_consistent_with_its_events():
    tr = trajectory(0.5, mu=0.6, intervals=15, burn_in=20, seed=0)
    v, sliding = tr.velocity.values, tr.sliding.values.astype(bool)
    assert np.all(v >= 0) and np.all(np.isfinite(v))
    assert np.all(sliding[v > 0])
    assert np.all(np.diff(tr.t.values) > 0)
    assert set(tr.event_kind.values) <= {"stick", "restart"} and tr.event.size > 0
    stuck = ~sliding
    # stuck only where the particle cannot be driven: P' >= T' (to rounding)
    assert np.all(tr.normal_force.values[stuck] >= 0.5 - 1e-9)
    for name in tr.data_vars:
        assert "long_name" in tr[name].attrs


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(T=[0.5, 1.0]), "T' must be in"),
        (dict(T=[-0.1]), "T' must be in"),
        (dict(mu=0.0), "mu = 0.0"),
        (dict(replicas=0), "replicas = 0"),
        (dict(tau=-1.0), "tau = -1.0"),
        (dict(fluctuating="Q"), "fluctuating = 'Q'"),
        (dict(threads=0), "threads = 0"),
        (dict(threads=1.5), "threads = 1.5"),
    ],
)
def test_bad_parameters_are_refused_by_name(kwargs, match):
    args = dict(T=[0.5], mu=0.5, intervals=10, burn_in=0, replicas=2, seed=0) | kwargs
    with pytest.raises(ValueError, match=match):
        simulate(**args)


def test_mean_velocity_approaches_the_coulomb_limit():
    # Near T' = 1 the particle hardly sticks: V' is a random walk with drift
    # -mu (1 - T') reflected at 0, so <V'>(1 - T') -> mu tau sigma^2 / 2. Each
    # replica's three points (a whole curve, same forces) are extrapolated
    # linearly to T' = 1; the mean intercept must match within 4 standard
    # errors of the replica spread (about 1.4 % of the limit here).
    #
    # Where the points sit: V' relaxes in sigma^2/(1 - T')^2 intervals, so a
    # point's variance grows as 1/((1 - T')^2 n). From T' = 0.95-0.97 the
    # intercept's variance is sum_i w_i^2/(1 - T'_i)^2 = 7.2e3/n (w: the
    # extrapolation's weights, 7/3, 1/3, -5/3), against 1.9e4/n from
    # 0.97-0.99: 3.2e6 intervals here are as precise as 8e6 there (measured:
    # more precise still, the points being correlated). The longer
    # extrapolation leaves of a term c2 (1 - T')^2 an error -1.5e-3 c2: for
    # the c2 = 0.4 (+- 2) these points show, a seventh of a standard error.
    from stickslip.model import laws

    T = np.array([0.95, 0.96, 0.97])
    replicas = 8
    # burn-in: many relaxation times sigma^2/(1 - T')^2 < 1e3 intervals
    ds = simulate(T, mu=1.0, intervals=3_200_000, burn_in=50_000, replicas=replicas, seed=3)
    product = ds.velocity_mean.values * (1 - T)[:, None]
    intercept = np.linalg.lstsq(np.column_stack((np.ones(T.size), 1 - T)), product, rcond=None)[0][0]
    se = intercept.std(ddof=1) / np.sqrt(replicas)
    limit = laws.coulomb_limit(1.0, make_distribution(DEFAULT_SPEC).variance)
    assert abs(intercept.mean() - limit) < 4 * se
    assert se < 0.03 * limit  # the test has the precision it claims
