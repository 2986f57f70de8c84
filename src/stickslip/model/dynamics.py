"""Exact, event-driven integration of the stick-slip equation of motion.

In the paper's reduced units the particle obeys

    dV'/dt' = alpha mu (T'(t') - P'(t')),   alpha = 0 while stuck,

where the fluctuating force is piecewise linear between nodes spaced by the
rearrangement time ``tau`` (1 in the paper). Write g(s) = T' - P' = g0 + g1 s
on one interval, s in [0, tau]. While sliding V' is then a quadratic in s, so
a stick is the first positive root of that quadratic and a restart is the
zero of the linear g. An interval holds at most three phases
(slide, stuck, slide), and the time integrals of V' and V'^2 over each phase
are exact polynomial integrals: there is no time step and no discretisation
error, only rounding.

The kernels are compiled with numba (``cache=True``) and allocate nothing in
their loops. :func:`advance` integrates several replicas side by side, one
per lane: the interval step has no branch, so the compiler runs the lanes in
vector instructions, and each lane's numbers are those of the lane alone.
The kernels release the GIL (``nogil=True``), so that groups of a point's
replicas can run on several threads of one process
(:func:`stickslip.simulation.replicas.simulate`, ``threads``). :func:`euler_reference` is a fixed-step integrator on the same
force nodes, kept as an independent check for the tests and the benchmark.

Accumulator layout
------------------
The kernels add into ``acc``, a float64 array of shape (n_T, N_ACC) whose
columns are named by the ``ACC_*`` constants: elapsed time, integral of V',
integral of V'^2, time spent sliding, stick events, integral of P' while
sliding, integral of alpha (T' - P') (whose product with mu equals the
change of V', an exact invariant the tests check), the sums of V' and V'^2
at the force nodes (V' sampled once per rearrangement, at the start of each
interval: the "nodes" estimator), and the number of those nodes.

Integrators
-----------
``"exact"`` (:func:`advance`, the default) or ``"euler-<dt>"``
(:func:`advance_euler`, forward Euler with step dt on the same nodes); the
names are read by :func:`stickslip.model.integrators.parse_integrator`. The
paper does not say how it integrated; Euler at a coarse step is one of the
readings the reconciliation with the paper tests, never the default.

Explained in docs/guide/model.md.
"""

from __future__ import annotations

import math

import numba
import numpy as np

ACC_TIME = 0
ACC_V = 1
ACC_V2 = 2
ACC_SLIDE_TIME = 3
ACC_STICKS = 4
ACC_P_SLIDING = 5
ACC_DRIVE = 6
ACC_V_NODES = 7
ACC_V2_NODES = 8
ACC_NODES = 9
N_ACC = 10

_INF = math.inf


@numba.njit(cache=True, inline="always", error_model="numpy")
def _slide_integrals(c, b, a, x):
    """Integrals over [0, x] of v = c + b s + a s**2 and of v**2."""
    x2 = x * x
    x3 = x2 * x
    int_v = c * x + 0.5 * b * x2 + a * x3 / 3.0
    int_v2 = c * c * x + c * b * x2 + (b * b + 2.0 * a * c) * x3 / 3.0 + 0.5 * a * b * x3 * x + a * a * x3 * x2 / 5.0
    return int_v, int_v2


@numba.njit(cache=True, inline="always", error_model="numpy")
def _restart_integrals(a, x):
    """:func:`_slide_integrals` from rest with no force, ``(0, 0, a, x)``, for a >= 0, without its zero terms.

    The terms it leaves out are +0, and adding +0 to a number >= 0 leaves it
    unchanged: the same floats, with one division fewer.
    """
    x2 = x * x
    x3 = x2 * x
    return a * x3 / 3.0, a * a * x3 * x2 / 5.0


@numba.njit(cache=True, inline="always", error_model="numpy")
def interval_step(v0, g0, g1, p0, dp, h, mu):
    """Advance one interval of length ``h`` exactly.

    Parameters
    ----------
    v0 : float
        Velocity V' >= 0 at the start of the interval.
    g0, g1 : float
        Net driving force T' - P' at the start and its slope in time (per unit t').
    p0, dp : float
        Normal force P' at the start and its slope (for the mean P' while sliding).
    h : float
        Interval length in t'.
    mu : float
        Friction coefficient.

    Returns
    -------
    tuple
        (v_end, int_v, int_v2, slide_time, sticks, int_p_sliding, int_drive,
        sliding_at_start, t_stick, t_restart): the velocity at the end, the
        integrals over the interval (int_drive is the integral of
        alpha (T' - P')), whether the particle slides from s = 0, and the
        times within the interval of a stick and of a restart (-1 if none).

    Notes
    -----
    Both phases (slide from s = 0, then restart from rest) are computed
    every time and the outcome is selected, without a branch: stick or slide
    is close to a coin toss at the paper's T', so branches would be
    mispredicted, and a body without branches lets :func:`advance` run
    several replicas in the lanes of one vector instruction. Every value
    selected is the one the phase-by-phase reasoning gives, operation for
    operation; the discarded lanes may hold inf or nan, which is why the
    kernels use ``error_model="numpy"``.
    """
    sliding = v0 > 0.0 or g0 > 0.0 or (g0 == 0.0 and g1 > 0.0)
    # Sliding from s = 0: V' = v0 + b s + a s^2. It sticks at the first
    # positive root; the smaller-magnitude root is taken as
    # 2 v0 / (sqrt(disc) - b), a sum of two positive terms, so that no root
    # is the difference of two close numbers. No root: it never stops here.
    b = mu * g0
    a = 0.5 * mu * g1
    disc = b * b - 4.0 * a * v0
    root = math.sqrt(disc)
    decelerating = b < 0.0
    numerator = 2.0 * v0 if decelerating else b + root
    denominator = root - b if decelerating else -2.0 * a
    x_stick = numerator / denominator
    never_stops = (decelerating and disc < 0.0) or not (decelerating or a < 0.0)
    x_stick = _INF if never_stops else x_stick
    x = x_stick if x_stick < h else h
    slides_through = sliding and x_stick >= h
    v_through = v0 + b * h + a * h * h
    # The root sits at h to rounding: the particle sticks at the node.
    stops_at_node = v_through <= 0.0
    iv, iv2 = _slide_integrals(v0, b, a, x)
    int_v = iv if sliding else 0.0
    int_v2 = iv2 if sliding else 0.0
    slide = x if sliding else 0.0
    int_p = p0 * x + 0.5 * dp * x * x if sliding else 0.0
    drive = g0 * x + 0.5 * g1 * x * x if sliding else 0.0
    s_rest = x if sliding else 0.0  # at rest from here on, if it is
    # At rest from s_rest on, where g <= 0. It restarts where g crosses zero
    # upwards; there g is exactly 0, so the restart phase starts with b = 0
    # rather than with a rounded g that could stop it again at once.
    s_zero = -g0 / g1
    s_r = s_zero if s_zero > s_rest else s_rest
    restarts = not slides_through and g1 > 0.0 and s_r < h
    x_r = h - s_r
    iv, iv2 = _restart_integrals(a, x_r)
    int_v = int_v + iv if restarts else int_v
    int_v2 = int_v2 + iv2 if restarts else int_v2
    slide = slide + x_r if restarts else slide
    int_p = int_p + ((p0 + dp * s_r) * x_r + 0.5 * dp * x_r * x_r) if restarts else int_p
    drive = drive + 0.5 * g1 * x_r * x_r if restarts else drive
    if slides_through:
        v = 0.0 if stops_at_node else v_through
        sticks = 1.0 if stops_at_node else 0.0
        t_stick = h if stops_at_node else -1.0
    else:
        v = a * x_r * x_r if restarts else (0.0 if sliding else v0)
        sticks = 1.0 if sliding else 0.0
        t_stick = x if sliding else -1.0
    t_restart = s_r if restarts else -1.0
    return v, int_v, int_v2, slide, sticks, int_p, drive, sliding, t_stick, t_restart


@numba.njit(cache=True, inline="always", error_model="numpy")
def drive_coefficients(n0, n1, T, tau, tangential):
    """g0, g1, p0, dp of one interval whose fluctuating force has node values n0, n1."""
    if tangential:
        return T * n0 - 1.0, T * (n1 - n0) / tau, 1.0, 0.0
    # dP'/dt = (n1 - n0)/tau = -g1 exactly: a - b = -(b - a) in IEEE
    # arithmetic, so one division serves both.
    g1 = (n0 - n1) / tau
    return T - n0, g1, n0, -g1


# Intervals per block of advance's interval-major buffer: (257, lanes) floats, 33 kB for 16 lanes.
_BLOCK = 256


@numba.njit(cache=True, nogil=True, error_model="numpy")
def advance(nodes, T_values, mu, tau, tangential, n_skip, velocity, acc):
    """Integrate every T' over the intervals between consecutive ``nodes``, for every lane.

    A lane is one replica: its own column of nodes, velocities and
    accumulators. The lanes are independent and the innermost loop runs over
    them, so that the compiler integrates several replicas in one vector
    instruction; each lane's result is bit-identical to the same lane run
    alone. The T' values are independent too: each block of nodes is read
    once and integrated for every T' while it is in cache, and the result at
    each T' is bit-identical to that T' run alone.

    Parameters
    ----------
    nodes : ndarray, shape (lanes, n + 1)
        Node values of the fluctuating force (unit mean), one row per lane;
        interval i of lane r runs from ``nodes[r, i]`` to ``nodes[r, i + 1]``.
    T_values : ndarray, shape (n_T,)
        Mean rescaled tangential forces T'.
    mu : float
        Friction coefficient.
    tau : float
        Rearrangement time (interval length) in t'.
    tangential : bool
        True if T' fluctuates (P' = 1), False if P' does (the paper).
    n_skip : int
        Number of leading intervals integrated but not accumulated (burn-in).
    velocity : ndarray, shape (lanes, n_T)
        Velocities V' at the first node; updated in place to those at the last.
    acc : ndarray, shape (lanes, n_T, N_ACC)
        Accumulators (see the module docstring), added to in place.
    """
    lanes, n, n_T = nodes.shape[0], nodes.shape[1] - 1, T_values.shape[0]
    # Per T': its lanes' velocities and their sums of the columns before
    # ACC_NODES, by ACC_* column, kept across the blocks (the node count is
    # the number of kept intervals, added at the end).
    v = np.empty((n_T, lanes))
    sums = np.zeros((n_T, ACC_NODES, lanes))
    for j in range(n_T):
        v[j, :] = velocity[:, j]
    # The lanes' nodes, interval-major, one block at a time: the vector loop
    # then reads them contiguously from a buffer that stays in L1 while
    # every T' is integrated over it.
    block = np.empty((_BLOCK + 1, lanes))
    for start in range(0, n, _BLOCK):
        stop = min(start + _BLOCK, n)
        for r in range(lanes):
            for i in range(start, stop + 1):
                block[i - start, r] = nodes[r, i]
        for j in range(n_T):
            T = T_values[j]
            v_of_T = v[j]
            sums_of_T = sums[j]
            # The block's burn-in intervals, then its kept ones, each in a loop
            # of its own: with no test of the burn-in in the lane loop, the
            # compiler vectorises it better, and the sums are the same.
            kept_from = min(max(n_skip, start), stop)
            for i in range(start, kept_from):
                k = i - start
                for r in range(lanes):
                    g0, g1, p0, dp = drive_coefficients(block[k, r], block[k + 1, r], T, tau, tangential)
                    v1, _, _, _, _, _, _, _, _, _ = interval_step(v_of_T[r], g0, g1, p0, dp, tau, mu)
                    v_of_T[r] = v1
            for i in range(kept_from, stop):
                k = i - start
                for r in range(lanes):
                    g0, g1, p0, dp = drive_coefficients(block[k, r], block[k + 1, r], T, tau, tangential)
                    v0 = v_of_T[r]
                    sums_of_T[ACC_V_NODES, r] += v0
                    sums_of_T[ACC_V2_NODES, r] += v0 * v0
                    v1, int_v, int_v2, slide, sticks, int_p, drive, _, _, _ = interval_step(v0, g0, g1, p0, dp, tau, mu)
                    v_of_T[r] = v1
                    sums_of_T[ACC_TIME, r] += tau
                    sums_of_T[ACC_V, r] += int_v
                    sums_of_T[ACC_V2, r] += int_v2
                    sums_of_T[ACC_SLIDE_TIME, r] += slide
                    sums_of_T[ACC_STICKS, r] += sticks
                    sums_of_T[ACC_P_SLIDING, r] += int_p
                    sums_of_T[ACC_DRIVE, r] += drive
    for j in range(n_T):
        for r in range(lanes):
            velocity[r, j] = v[j, r]
            for column in range(ACC_NODES):
                acc[r, j, column] += sums[j, column, r]
            acc[r, j, ACC_NODES] += max(n - n_skip, 0)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def record(nodes, T, mu, tau, tangential, v0):
    """Run one T' over the nodes and keep, per interval, what a trajectory needs.

    Returns
    -------
    tuple of ndarray, each of shape (n,)
        Velocity at the start of each interval, whether it slides from the
        start, and the stick and restart times within it (-1 if none).
    """
    n = nodes.shape[0] - 1
    v_start = np.empty(n)
    slides = np.empty(n, dtype=np.bool_)
    t_stick = np.empty(n)
    t_restart = np.empty(n)
    v = v0
    for i in range(n):
        g0, g1, p0, dp = drive_coefficients(nodes[i], nodes[i + 1], T, tau, tangential)
        v_start[i] = v
        v, _, _, _, _, _, _, sliding, stick_at, restart_at = interval_step(v, g0, g1, p0, dp, tau, mu)
        slides[i] = sliding
        t_stick[i] = stick_at
        t_restart[i] = restart_at
    return v_start, slides, t_stick, t_restart


@numba.njit(cache=True, nogil=True, error_model="numpy")
def advance_euler(nodes, T_values, mu, tau, tangential, n_skip, dt, velocity, acc):
    """Fixed-step forward Euler on the same nodes, with the signature of :func:`advance` plus ``dt``.

    Each step takes the force at the start of the step. The particle is stuck
    while V' = 0 and the force does not drive it; a step that would make V'
    negative ends at V' = 0 as a stick. Integrals use the trapezoidal rule.
    It shares only the node-to-force mapping with the exact kernel, so it is
    also the tests' independent check. The lanes run one after the other:
    Euler is a reading to compare with, not the production integrator.

    Parameters
    ----------
    nodes, T_values, mu, tau, tangential, n_skip, velocity, acc
        As in :func:`advance`; ``velocity`` and ``acc`` are updated in place.
    dt : float
        Requested step in t'; the step used is tau / round(tau / dt) (at least
        one step per interval), so that steps end on the nodes.
    """
    m = max(1, round(tau / dt))
    step = tau / m
    for r, j in np.ndindex(nodes.shape[0], T_values.shape[0]):
        T = T_values[j]
        v = velocity[r, j]
        for i in range(nodes.shape[1] - 1):
            g0, g1, p0, dp = drive_coefficients(nodes[r, i], nodes[r, i + 1], T, tau, tangential)
            keep = i >= n_skip
            if keep:
                acc[r, j, ACC_NODES] += 1.0
                acc[r, j, ACC_V_NODES] += v
                acc[r, j, ACC_V2_NODES] += v * v
            for k in range(m):
                s = k * step
                g = g0 + g1 * s
                if v == 0.0 and g <= 0.0:
                    continue
                v_new = v + mu * g * step
                stuck = v_new < 0.0
                if stuck:
                    v_new = 0.0
                if keep:
                    acc[r, j, ACC_V] += 0.5 * (v + v_new) * step
                    acc[r, j, ACC_V2] += 0.5 * (v * v + v_new * v_new) * step
                    acc[r, j, ACC_SLIDE_TIME] += step
                    acc[r, j, ACC_P_SLIDING] += (p0 + dp * s) * step
                    acc[r, j, ACC_DRIVE] += g * step
                    if stuck:
                        acc[r, j, ACC_STICKS] += 1.0
                v = v_new
            if keep:
                acc[r, j, ACC_TIME] += tau
        velocity[r, j] = v


@numba.njit(cache=True, nogil=True, error_model="numpy")
def euler_reference(nodes, T, mu, tau, tangential, n_skip, dt):
    """:func:`advance_euler` for one T' from rest, returning its accumulators.

    Parameters
    ----------
    nodes : ndarray, shape (n + 1,)
    T, mu, tau : float
    tangential : bool
    n_skip : int
        Leading intervals not accumulated.
    dt : float
        Requested step (see :func:`advance_euler`).

    Returns
    -------
    ndarray, shape (N_ACC,)
        Accumulators as in :func:`advance`, for this one T'.
    """
    velocity = np.zeros((1, 1))
    acc = np.zeros((1, 1, N_ACC))
    advance_euler(nodes.reshape(1, -1), np.array([T]), mu, tau, tangential, n_skip, dt, velocity, acc)
    return acc[0, 0]
