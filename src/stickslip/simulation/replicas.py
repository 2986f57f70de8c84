"""Replicated stick-slip simulations, returned as self-describing xarray datasets.

A replica is one long run of the fluctuating force, drawn from its own random
stream. The stream is derived from (base seed, force distribution, replica
index, force stream version) and from nothing else, so every T' and every mu of a replica sees the
same forces (common random numbers): V'(T') is then smooth and monotone within
a replica, and a point of a parameter scan is the same number whichever scan
asks for it. Standard errors come from the spread across replicas.

Replicas are independent. :func:`run_replicas` integrates up to
:data:`LANES` of them side by side, one per lane of the kernel's vector
instructions, and :func:`simulate` can run such groups on several threads
(``threads``): the kernels and the force sampler release the GIL, each replica
still draws from its own stream in its own order, and the results are stacked
in replica order, so the output is bit-identical whatever the thread count.

The parameters are checked in :mod:`stickslip.simulation.parameters`; a
recorded trajectory of one replica is :mod:`stickslip.simulation.trajectory`'s.

Explained in docs/guide/model.md.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING, Any

import numpy as np

from ..defaults import DEFAULT_MU, DEFAULT_STREAM
from ..forces.distributions import STREAMS, ForceDistribution, check_stream, make_distribution
from ..model import dynamics
from ..model.integrators import parse_integrator
from .parameters import check_integer, check_parameters

if TYPE_CHECKING:
    import xarray as xr
    from numpy.typing import ArrayLike

#: Intervals drawn per batch. Part of the definition of a replica's force
#: sequence (a rejection sampler's output can depend on the batch size), so it
#: is fixed here rather than a parameter.
CHUNK_INTERVALS = 1 << 16

#: Replicas integrated side by side, in the lanes of the kernel's vector
#: instructions (:func:`run_replicas`): four vector instructions' worth on a
#: 256-bit SIMD core (4 doubles each), for 8 MB of force batches a group.
#: It changes no number: lanes are independent.
LANES = 16

#: A group of at least this many replicas (and fewer than LANES) runs padded
#: to LANES with idle lanes (a constant force). The compiled lane loop takes
#: its vector path only from about 12 lanes (LLVM's choice). Below that it
#: runs the scalar path, at well under half the rate of 16 vector lanes, so
#: padding pays from about 7 replicas; ``python -m stickslip.benchmarks``
#: measures both rates.
PAD_FROM = 7

SEED_DERIVATION = (
    "numpy.random.SeedSequence(entropy=seed, spawn_key=(w0, w1, w2, w3, replica)) with "
    "w0..w3 the first 16 bytes (little-endian uint32) of sha256 of the distribution spec "
    "without its normalisation key, as JSON with sorted keys; PCG64 bit generator"
)


def seed_derivation(stream: int = DEFAULT_STREAM) -> str:
    """How a replica's generator derives from the point (the ``seed_derivation`` attribute of its file).

    Stream 1 is :data:`SEED_DERIVATION`, as every file before stream 2 says;
    a later stream adds its version to the spawn key and names its sampler.
    """
    if check_stream(stream) == 1:
        return SEED_DERIVATION
    return (
        SEED_DERIVATION.replace("replica))", f"replica, {stream}))", 1)
        + f"; force stream version {stream}: {STREAMS[stream]}"
    )


_ONE = "1"


def replica_generator(
    seed: int, distribution: ForceDistribution, replica: int, stream: int = DEFAULT_STREAM
) -> np.random.Generator:
    """The random generator of one replica (see :func:`seed_derivation`).

    ``stream`` (a key of :data:`stickslip.forces.distributions.STREAMS`) is in the spawn
    key from version 2 on, so that two versions never share a generator;
    version 1 keeps the key it always had.
    """
    digest = distribution.stream_digest
    words = [int(w) for w in np.frombuffer(digest[:16], dtype="<u4")]
    key = (*words, int(replica)) if check_stream(stream) == 1 else (*words, int(replica), int(stream))
    sequence = np.random.SeedSequence(entropy=int(seed), spawn_key=key)
    return np.random.Generator(np.random.PCG64(sequence))


def force_batches(rng, distribution, n_intervals, stream=DEFAULT_STREAM, buffer=None):
    """Node arrays of consecutive batches; each shares its first node with the last of the one before.

    Every batch draws CHUNK_INTERVALS nodes (the last one keeps what it
    needs), so the nodes are a function of the generator and the stream only.
    A sampler that fills an array in place draws into ``buffer`` (shape
    (CHUNK_INTERVALS + 1,), contiguous) if one is given, and every batch is
    then a view of it.
    """
    sample = distribution.sampler(stream)
    fill = getattr(sample, "fill", None)
    previous = sample(rng, 1)
    remaining = n_intervals
    if fill is None:
        while remaining > 0:
            fresh = sample(rng, CHUNK_INTERVALS)[: min(remaining, CHUNK_INTERVALS)]
            nodes = np.concatenate((previous, fresh))
            yield nodes
            previous = nodes[-1:]
            remaining -= fresh.size
        return
    # A sampler that fills an array in place (stream 2) draws straight into
    # the batch after its shared first node: no copy of the batch. The kernel
    # is done with a batch before the next is asked for, so one buffer serves.
    nodes = np.empty(CHUNK_INTERVALS + 1) if buffer is None else buffer
    nodes[0] = previous[0]
    while remaining > 0:
        fill(rng, nodes[1:])
        keep = min(remaining, CHUNK_INTERVALS)
        yield nodes[: keep + 1]
        nodes[0] = nodes[keep]
        remaining -= keep


def draw_nodes(rng, distribution, n_intervals, stream=DEFAULT_STREAM):
    """The ``n_intervals + 1`` first nodes of a stream, exactly as :func:`run_replicas` sees them."""
    batches = [b.copy() for b in force_batches(rng, distribution, n_intervals, stream)]
    return np.concatenate([batches[0]] + [b[1:] for b in batches[1:]])


def run_replicas(
    T,
    mu,
    distribution,
    intervals,
    burn_in,
    seed,
    replicas,
    tau=1.0,
    fluctuating="P",
    integrator="exact",
    stream=DEFAULT_STREAM,
):
    """Accumulators of the given replicas for every T', integrated side by side.

    Each replica draws its own stream (:func:`replica_generator`), batch by
    batch, and the batches become the lanes of one kernel call
    (:func:`stickslip.model.dynamics.advance`), so a replica's numbers do not
    depend on which replicas run beside it. ``integrator`` is ``"exact"`` or
    ``"euler-<dt>"`` (:func:`stickslip.model.integrators.parse_integrator`); both see
    the same forces. ``stream`` is the force stream version
    (:data:`stickslip.forces.distributions.STREAMS`).

    Parameters
    ----------
    replicas : sequence of int
        Replica indices, at most :data:`LANES` of them.

    Returns
    -------
    ndarray, shape (len(replicas), n_T, dynamics.N_ACC)
        Time integrals after the burn-in, columns as in :mod:`stickslip.model.dynamics`.
    """
    T = np.asarray(T, dtype=float)
    replicas = list(replicas)
    if not 1 <= len(replicas) <= LANES:
        raise ValueError(f"replicas = {replicas!r}: give 1 to {LANES} replica indices")
    dt = parse_integrator(integrator)
    lanes = LANES if dt is None and len(replicas) >= PAD_FROM else len(replicas)
    # One row per lane; a sampler that fills in place (stream 2) draws straight
    # into its row. Idle lanes keep P' (or T') = 1 throughout: always stuck.
    nodes = np.ones((lanes, CHUNK_INTERVALS + 1))
    lane_batches = [
        force_batches(
            replica_generator(seed, distribution, r, stream), distribution, burn_in + intervals, stream, nodes[lane]
        )
        for lane, r in enumerate(replicas)
    ]
    velocity = np.zeros((lanes, T.size))
    acc = np.zeros((lanes, T.size, dynamics.N_ACC))
    done = 0
    # Every replica's batches have the same lengths: they depend on the interval count only.
    for batches in zip(*lane_batches):
        m = batches[0].size
        for lane, batch in enumerate(batches):
            if not np.shares_memory(batch, nodes):
                nodes[lane, :m] = batch
        n_skip = min(max(burn_in - done, 0), m - 1)
        # A copy for the last, shorter batch, so that the kernels are only ever compiled for C-contiguous rows.
        these = nodes if m == nodes.shape[1] else np.ascontiguousarray(nodes[:, :m])
        if dt is None:
            dynamics.advance(these, T, float(mu), float(tau), fluctuating == "T", n_skip, velocity, acc)
        else:
            dynamics.advance_euler(these, T, float(mu), float(tau), fluctuating == "T", n_skip, dt, velocity, acc)
        done += m - 1
    return acc[: len(replicas)]


_VARIABLES = {
    "velocity_mean": ("time-averaged slip velocity <V'>", _ONE),
    "velocity_square_mean": ("time average of the squared velocity <V'^2>", _ONE),
    "temperature": ("wall granular temperature theta' = <V'^2> - <V'>^2", _ONE),
    "sliding_fraction": ("fraction of time sliding", _ONE),
    "stick_count": ("number of stick events", _ONE),
    "stick_rate": ("stick events per unit rescaled time", _ONE),
    "normal_force_sliding_mean": ("mean normal force P' while sliding", _ONE),
    "duration": ("averaging time after burn-in, t'", _ONE),
    "velocity_mean_nodes": ("mean of V' sampled at the force nodes", _ONE),
    "velocity_square_mean_nodes": ("mean of V'^2 sampled at the force nodes", _ONE),
    "velocity_mean_sliding": ("time average of V' over the time spent sliding", _ONE),
    "velocity_square_mean_sliding": ("time average of V'^2 over the time spent sliding", _ONE),
}


def statistics_from_accumulators(acc):
    """Per-replica statistics from accumulators of shape (..., N_ACC), as a dict of arrays."""
    time = acc[..., dynamics.ACC_TIME]
    slide = acc[..., dynamics.ACC_SLIDE_TIME]
    velocity_mean = acc[..., dynamics.ACC_V] / time
    velocity_square_mean = acc[..., dynamics.ACC_V2] / time
    nodes = acc[..., dynamics.ACC_NODES]
    with np.errstate(invalid="ignore", divide="ignore"):
        p_sliding = np.where(slide > 0, acc[..., dynamics.ACC_P_SLIDING] / slide, np.nan)
        # Never sliding: the particle is at rest, so its mean velocity over the
        # (empty) sliding time is taken as 0 rather than undefined.
        v_sliding = np.where(slide > 0, acc[..., dynamics.ACC_V] / slide, 0.0)
        v2_sliding = np.where(slide > 0, acc[..., dynamics.ACC_V2] / slide, 0.0)
    return {
        "velocity_mean": velocity_mean,
        "velocity_square_mean": velocity_square_mean,
        "temperature": velocity_square_mean - velocity_mean**2,
        "sliding_fraction": slide / time,
        "stick_count": acc[..., dynamics.ACC_STICKS].astype(np.int64),
        "stick_rate": acc[..., dynamics.ACC_STICKS] / time,
        "normal_force_sliding_mean": p_sliding,
        "duration": time,
        "velocity_mean_nodes": acc[..., dynamics.ACC_V_NODES] / nodes,
        "velocity_square_mean_nodes": acc[..., dynamics.ACC_V2_NODES] / nodes,
        "velocity_mean_sliding": v_sliding,
        "velocity_square_mean_sliding": v2_sliding,
    }


#: The one statistic that is NaN by definition at times: the mean P' while
#: sliding, for a replica that never slides.
_MAY_BE_NAN = ("normal_force_sliding_mean",)


def _check_finite_statistics(stats: dict, T, **parameters) -> None:
    """Refuse statistics that came out NaN or infinite: results that would be written as if they were valid.

    Within the bounds on mu and tau every other statistic is finite; a
    non-finite one is a time integral that over- or underflowed anyway (a
    force node far out in a distribution's tail, say), and a point file of
    NaN would pass every later step as data.
    """
    bad = [name for name, values in stats.items() if name not in _MAY_BE_NAN and not np.isfinite(values).all()]
    if bad:
        rows = np.flatnonzero(~np.isfinite(stats[bad[0]]).all(axis=-1))
        where = ", ".join(f"{key} = {value!r}" for key, value in parameters.items())
        raise ValueError(
            f"{', '.join(bad)} came out NaN or infinite at T' = {[float(T[i]) for i in rows]} ({where}): "
            "the time integrals of V' and V'^2 over- or underflowed; no result is returned"
        )


def simulate(
    T: ArrayLike,
    *,
    mu: float = DEFAULT_MU,
    distribution: Mapping[str, Any] | str | ForceDistribution | None = None,
    intervals: int = 100_000,
    burn_in: int = 1_000,
    replicas: int = 8,
    seed: int = 0,
    tau: float = 1.0,
    fluctuating: str = "P",
    integrator: str = "exact",
    threads: int = 1,
    stream: int = DEFAULT_STREAM,
) -> xr.Dataset:
    """Simulate every T' for every replica: per-replica time averages, as an ``xarray.Dataset``.

    Each replica is one long run of the fluctuating force from its own random
    stream; all T' of a replica see the same forces. The defaults are those
    of the pipeline's paper run (``config/config.yaml``) but for the counts:
    its point at T' = 0.5 is ``simulate(0.5, intervals=4_000_000,
    replicas=16, seed=20080101)``. Everything is in the paper's reduced
    units (dimensionless): forces over the mean normal force <P>, the
    rescaled time t', velocities V' = V sqrt(m/(<P> d)).

    Parameters
    ----------
    T : float or array_like of float, shape (n_T,)
        Mean rescaled tangential forces T' = T/(mu <P>), each in [0, 1)
        (1 is the Coulomb limit, where no steady state exists).
    mu : float, default :data:`stickslip.defaults.DEFAULT_MU`
        Particle-wall friction coefficient, in [``MIN_MU``, ``MAX_MU``].
        The default is the pipeline's (the paper does not state its mu).
    distribution : str, mapping or ForceDistribution, optional
        Distribution of the fluctuating force's nodes, rescaled to unit mean:
        a family name (``"exponential"``) or a spec such as ``{"family":
        "mueth", "b": 0.75}`` (:func:`stickslip.forces.distributions.make_distribution`);
        default: Mueth et al. (1998), the paper's.
    intervals : int, default 100000
        Rearrangement intervals averaged over per replica, after the burn-in, >= 1.
    burn_in : int, default 1000
        Leading intervals discarded (the run starts at rest), >= 0.
    replicas : int, default 8
        Independent replicas, >= 1 (standard errors need >= 2).
    seed : int, default 0
        Base seed in [0, 2**63 - 1]; the replicas' streams derive from it
        (:func:`seed_derivation`).
    tau : float, default 1.0
        Rearrangement time in t' (1 in the paper), in [``MIN_TAU``, ``MAX_TAU``].
    fluctuating : {"P", "T"}, default "P"
        Which force fluctuates: the normal force (the paper) or the
        tangential force, whose mean is then T' while P' = 1.
    integrator : str, default "exact"
        ``"exact"`` (the event-driven kernel) or ``"euler-<dt>"`` (forward
        Euler with step dt in t').
    threads : int, default 1
        Threads (>= 1), each running a group of replicas side by side; the
        result is bit-identical for every value.
    stream : int, default :data:`stickslip.forces.distributions.DEFAULT_STREAM`
        Force stream version (:data:`stickslip.forces.distributions.STREAMS`): 2, the
        default and that of every shipped run, the table-driven sampler; 1
        the family's own samplers, of the points made before version 2 (ask
        for it to reproduce one). Part of the seed derivation, so the
        versions give different numbers.

    Returns
    -------
    xarray.Dataset
        Dims (T, replica): the variables of ``_VARIABLES`` (``velocity_mean``
        <V'>, ``temperature`` theta', ``sliding_fraction`` ...), each with
        ``long_name`` and ``units`` ("1", dimensionless); scalar coordinate
        ``mu``; the run's parameters in the attributes.

    Raises
    ------
    ValueError
        If an argument is invalid; the message reads ``name = value: reason``.

    See Also
    --------
    simulate_dict : the same without xarray, as a batch writes each point.
    stickslip.simulation.pooling.pooled_statistics : <V'>, theta' and their standard errors over replicas.
    """
    contents = simulate_dict(
        T,
        mu=mu,
        distribution=distribution,
        intervals=intervals,
        burn_in=burn_in,
        replicas=replicas,
        seed=seed,
        tau=tau,
        fluctuating=fluctuating,
        integrator=integrator,
        threads=threads,
        stream=stream,
    )
    return _as_dataset(contents)


def _as_dataset(contents: dict) -> xr.Dataset:
    """The ``xarray.Dataset`` of :func:`simulate_dict`'s ``contents``, its variables in a point file's order."""
    import xarray as xr

    def variables(kind):
        return {name: (var["dims"], var["data"], var["attrs"]) for name, var in contents[kind].items()}

    # Not Dataset.from_dict, which puts the coordinates first: the variables
    # keep the order a point file has.
    return xr.Dataset(variables("data_vars"), coords=variables("coords"), attrs=contents["attrs"])


def simulate_dict(
    T: ArrayLike,
    *,
    mu: float = DEFAULT_MU,
    distribution: Mapping[str, Any] | str | ForceDistribution | None = None,
    intervals: int = 100_000,
    burn_in: int = 1_000,
    replicas: int = 8,
    seed: int = 0,
    tau: float = 1.0,
    fluctuating: str = "P",
    integrator: str = "exact",
    threads: int = 1,
    stream: int = DEFAULT_STREAM,
) -> dict:
    """Simulate every T' for every replica: per-replica time averages, in xarray's dict form.

    What a batch writes for each point, with :func:`stickslip.netcdf.write_numeric_dataset`,
    without importing xarray (and pandas with it), a sizeable part of a job's start;
    :func:`simulate` gives the same dataset as an ``xarray.Dataset``.

    Parameters
    ----------
    T : array_like, shape (n_T,)
        Mean rescaled tangential forces T' = T/(mu <P>), each in [0, 1).
    mu : float
        Particle-wall friction coefficient, in [``MIN_MU``, ``MAX_MU``]
        (default :data:`stickslip.defaults.DEFAULT_MU`).
    distribution : mapping or ForceDistribution, optional
        Distribution of the fluctuating force's nodes (unit mean); a spec such
        as ``{"family": "mueth", "b": 0.75}``; default: Mueth et al.
    intervals : int
        Rearrangement intervals averaged over per replica, after the burn-in.
    burn_in : int
        Leading intervals discarded (the run starts at rest).
    replicas : int
        Independent replicas.
    seed : int
        Base seed in [0, 2**63 - 1]; replica streams derive from it
        (``SEED_DERIVATION``).
    tau : float
        Rearrangement time in t' (1 in the paper), in [``MIN_TAU``, ``MAX_TAU``].
    fluctuating : {"P", "T"}
        Which force fluctuates: the normal force (the paper) or the
        tangential force, whose mean is then T' while P' = 1.
    integrator : str
        ``"exact"`` (the event-driven kernel) or ``"euler-<dt>"`` (forward
        Euler with step dt, one of the readings of the paper's method).
    threads : int
        Threads (>= 1), each running a group of replicas side by side. The
        result is bit-identical for every value; more threads than replicas
        are not used.
    stream : int
        Force stream version (:data:`stickslip.forces.distributions.STREAMS`): 2, the
        default (:data:`stickslip.forces.distributions.DEFAULT_STREAM`), the table-driven
        sampler; 1 the family's own samplers. Part of the seed derivation,
        so the versions give different numbers.

    Returns
    -------
    dict
        In the form of ``xarray.Dataset.to_dict(data="array")``: dims (T,
        replica); the variables of ``_VARIABLES`` (the estimators of
        :data:`stickslip.simulation.pooling.ESTIMATORS` among them), each with
        ``long_name`` and ``units``; scalar coordinate ``mu``; the run's
        parameters in the attributes.

    Raises
    ------
    ValueError
        If an argument is invalid (not a number, out of range, a non-integer
        count, seed or thread count); the message reads ``name = value: reason``.
    """
    distribution = make_distribution(distribution)
    T, checked = check_parameters(T, mu, intervals, burn_in, replicas, tau, fluctuating, integrator, seed)
    mu, intervals, burn_in, replicas, tau, seed = (
        checked[name] for name in ("mu", "intervals", "burn_in", "replicas", "tau", "seed")
    )
    threads = check_integer("threads", threads, 1)
    stream = check_stream(stream)

    acc = _accumulated(
        T, mu, distribution, intervals, burn_in, replicas, seed, tau, fluctuating, integrator, threads, stream
    )
    stats = statistics_from_accumulators(acc)
    _check_finite_statistics(stats, T, mu=mu, tau=tau, integrator=integrator, distribution=distribution.label)

    def variable(dims, data, long_name, units=_ONE):
        return {"dims": dims, "data": data, "attrs": {"long_name": long_name, "units": units}}

    return {
        "data_vars": {name: variable(("T", "replica"), values, *_VARIABLES[name]) for name, values in stats.items()},
        "coords": {
            "T": variable(("T",), T, "rescaled tangential force T' = T/(mu <P>)"),
            "replica": variable(("replica",), np.arange(int(replicas)), "replica index"),
            "mu": variable((), np.float64(mu), "particle-wall friction coefficient mu"),
        },
        "attrs": _point_attributes(
            distribution, fluctuating, integrator, tau, intervals, burn_in, replicas, seed, stream
        ),
    }


def _accumulated(
    T, mu, distribution, intervals, burn_in, replicas, seed, tau, fluctuating, integrator, threads, stream
):
    """The accumulators of every replica, shape (n_T, replicas, N_ACC), run in groups on ``threads`` threads.

    The arguments are :func:`simulate_dict`'s, checked. Groups of replicas
    run side by side in the kernel's lanes: at most LANES, and small enough
    that every thread has a group.
    """
    size = min(LANES, -(-replicas // threads))
    groups = [range(first, min(first + size, replicas)) for first in range(0, replicas, size)]

    def run_group(group):
        return run_replicas(T, mu, distribution, intervals, burn_in, seed, group, tau, fluctuating, integrator, stream)

    if threads == 1 or len(groups) == 1:
        per_group = [run_group(group) for group in groups]
    else:
        # map returns in replica order whatever order the threads finish in.
        with ThreadPoolExecutor(max_workers=min(threads, len(groups)), thread_name_prefix="replicas") as pool:
            per_group = list(pool.map(run_group, groups))
    return np.concatenate(per_group, axis=0).transpose(1, 0, 2)


def _point_attributes(distribution, fluctuating, integrator, tau, intervals, burn_in, replicas, seed, stream) -> dict:
    """The global attributes of a point (:func:`simulate_dict`): its settings, checked."""
    return {
        "title": "Stick-slip of one particle under a fluctuating force: per-replica time averages",
        # Compact: an empirical density's table is stored apart, once (stickslip.forces.tables).
        "distribution": json.dumps(distribution.compact_spec, sort_keys=True),
        "distribution_label": distribution.label,
        "distribution_variance": distribution.variance,
        "fluctuating_force": fluctuating,
        "integrator": integrator,
        "tau": float(tau),
        "intervals": int(intervals),
        "burn_in": int(burn_in),
        "replicas": int(replicas),
        "seed": int(seed),
        "seed_derivation": seed_derivation(stream),
        "chunk_intervals": CHUNK_INTERVALS,
        # Stream 1 files never had this attribute; they stay byte for byte as they were.
        **({"force_stream": stream} if stream != 1 else {}),
    }
