"""Force stream versions: the table sampler (stream 2) for any family, and versions never mixed.

Stream 1 stays what main gave (tests/unit/test_families.py pins its numbers, the
point names of tests/unit/test_configuration.py stay); stream 2 is reproducible
across T' sets, batches, threads, cores and incremental runs, like stream 1,
and lives in its own points with its own seeds. Statistical tolerances come
from the sampling distribution of the statistic; seeds are fixed.
"""

from __future__ import annotations

import math
import re
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
import yaml
from runs import REPO
from scipy import special, stats

from stickslip.forces import distributions
from stickslip.forces.distributions import DEFAULT_SPEC, make_distribution, window_of
from stickslip.forces.families import Family
from stickslip.forces.linear_pieces import LinearPiecesSampler
from stickslip.forces.table_sampler import TableSampler
from stickslip.simulation.grid import POINT_PATTERN, WILDCARD_CONSTRAINTS, Point, RunGrid
from stickslip.simulation.replicas import (
    CHUNK_INTERVALS,
    SEED_DERIVATION,
    draw_nodes,
    replica_generator,
    run_replicas,
    simulate,
)

Z_BAND = 4.0  # two-sided: a correct sampler fails with probability 6e-5


class _Weibull(Family):
    """A family the package does not know (no ``name``: not registered), given by pdf, cdf, sf, ppf, isf only."""

    k = 1.5

    def pdf(self, y):
        y = np.asarray(y, dtype=float)
        return self.k * y ** (self.k - 1.0) * np.exp(-(y**self.k))

    def cdf(self, y):
        return -np.expm1(-(np.asarray(y, dtype=float) ** self.k))

    def sf(self, y):
        return np.exp(-(np.asarray(y, dtype=float) ** self.k))

    def ppf(self, u):
        return (-np.log1p(-np.asarray(u))) ** (1.0 / self.k)

    def isf(self, q):
        return (-np.log(np.asarray(q))) ** (1.0 / self.k)


def _table(raw, lo=0.0, hi=math.inf, own_sampler=True):
    window = window_of(raw, lo, hi)

    def piece(a, b):
        if not own_sampler:
            return None
        sub = window_of(raw, a, b)
        return lambda rng, n: distributions._inverse_draw(raw, sub, 1.0, a, b, rng, n)

    return TableSampler(raw, window, 1.0, (lo, hi), piece, label="weibull")


def test_a_new_family_needs_nothing_for_the_table_sampler():
    raw = _Weibull()
    sampler = _table(raw)
    assert sampler.acceptance > 0.99 and sampler.rest_probability < 0.01
    n = 10**6
    x = sampler(np.random.default_rng(4), n)
    assert x.min() >= 0.0
    assert stats.kstest(x, raw.cdf).pvalue > 1e-3
    # Weibull(k) moments: E X^j = Gamma(1 + j/k).
    m = [special.gamma(1.0 + j / raw.k) for j in range(5)]
    var = m[2] - m[1] ** 2
    m4 = m[4] - 4 * m[3] * m[1] + 6 * m[2] * m[1] ** 2 - 3 * m[1] ** 4
    assert abs(x.mean() - m[1]) < Z_BAND * math.sqrt(var / n)
    assert abs(x.var() - var) < Z_BAND * math.sqrt((m4 - var**2) / n)


def test_a_window_of_the_new_family_and_its_tail_are_exact():
    raw = _Weibull()
    lo = 1.5
    x = _table(raw, lo=lo)(np.random.default_rng(5), 200_000)
    assert x.min() >= lo
    # Beyond lo, X^k - lo^k is a unit exponential.
    assert stats.kstest(x**raw.k - lo**raw.k, "expon").pvalue > 1e-3
    # The far tail, past the table, is reached and exact as well.
    top = _table(raw, lo=lo).edges[-1]
    assert (x > top).sum() > 0


def test_a_tail_without_an_exact_sampler_is_refused_by_name():
    with pytest.raises(ValueError, match=r"weibull: the table sampler needs the family's exact sampler on \[.*, inf\]"):
        _table(_Weibull(), own_sampler=False)
    # A bounded window needs none (the pdf is monotone on every cell).
    assert _table(_Weibull(), hi=3.0, own_sampler=False).cells == 2048


class _Ramp(Family):
    """Linear between its breakpoints: p = y/2 on [0, 1] (rising from 0), 1/2 on [1, 2], (3 - y)/2 on [2, 3]."""

    linear_between_breakpoints = True
    lo, hi = 0.0, 3.0

    def pdf(self, y):
        y = np.asarray(y, dtype=float)
        return np.where((y < 0) | (y > 3), 0.0, 0.5 * np.minimum(np.minimum(y, 1.0), 3.0 - y))

    def cdf(self, y):
        y = np.clip(np.asarray(y, dtype=float), 0.0, 3.0)
        rise = 0.25 * np.minimum(y, 1.0) ** 2
        flat = 0.5 * np.clip(y - 1.0, 0.0, 1.0)
        t = np.clip(y - 2.0, 0.0, 1.0)
        return rise + flat + 0.5 * t - 0.25 * t * t

    def sf(self, y):
        return 1.0 - self.cdf(y)

    def breakpoints(self, lo, hi):
        return (1.0, 2.0)


def test_a_density_linear_between_breakpoints_is_drawn_by_one_uniform_per_force():
    raw = _Ramp()
    assert float(raw.cdf(3.0)) == 1.0
    for lo, hi in ((0.0, 3.0), (0.5, 2.5)):  # whole, and cut inside the first and the last piece
        window = window_of(raw, lo, hi)
        sampler = LinearPiecesSampler(raw, window, 1.0, (lo, hi))
        assert sampler.cells == 3 and sampler.acceptance == 1.0 and sampler.rest_probability == 0.0
        rng = np.random.default_rng(11)
        x = sampler(rng, 10**6)
        # One uniform a force: the generator is where drawing 10^6 uniforms leaves it.
        after = np.random.default_rng(11)
        after.random(10**6)
        assert rng.random() == after.random()
        assert lo <= x.min() and x.max() <= hi
        mass = float(raw.cdf(hi) - raw.cdf(lo))
        assert stats.kstest(x, lambda y, lo=lo, mass=mass: (raw.cdf(y) - raw.cdf(lo)) / mass).pvalue > 1e-3


def test_a_density_linear_between_breakpoints_needs_a_bounded_window():
    raw = _Ramp()
    raw.hi = math.inf
    with pytest.raises(ValueError, match=r"ramp: a density linear between breakpoints needs a bounded window"):
        LinearPiecesSampler(raw, window_of(raw, 0.0, math.inf), 1.0, (0.0, math.inf), label="ramp")


def test_the_empirical_family_uses_the_linear_pieces_sampler():
    d = make_distribution({"family": "empirical", "file": str(REPO / "config/data/mueth-samples.txt")})
    sampler = d.sampler(2)
    assert isinstance(sampler, LinearPiecesSampler) and sampler.cells == d._raw.bins


@pytest.mark.parametrize(
    "spec",
    [
        DEFAULT_SPEC,
        {"family": "mueth", "b": 1.0},
        {"family": "gamma", "k": 0.7},
        {"family": "halfnormal", "truncate": [0.5, 2.5]},
    ],
    ids=lambda s: str(s)[:40],
)
def test_the_tables_bound_the_pdf_on_every_cell(spec):
    # On a grid 16 times denser than the construction's, the pdf lies within each cell's bounds.
    d = make_distribution(spec)
    sampler = d.sampler(2)
    edges, (p_min, p_max), delegated = sampler.edges, sampler.bounds, sampler.delegated
    t = np.linspace(0.0, 1.0, 257)[1:-1]
    x = edges[:-1, None] + np.diff(edges)[:, None] * t
    p = d._raw.pdf(x)
    kept = ~delegated
    assert kept.mean() > 0.99
    assert np.all(p[kept] <= p_max[kept, None]) and np.all(p[kept] >= p_min[kept, None])


def test_stream_two_has_its_own_seeds_and_numbers():
    d = make_distribution(DEFAULT_SPEC)
    one = replica_generator(7, d, 0, stream=1).random(4)
    np.testing.assert_array_equal(one, replica_generator(7, d, 0, stream=1).random(4))
    assert not np.array_equal(one, replica_generator(7, d, 0, stream=2).random(4))
    a = draw_nodes(replica_generator(7, d, 0, 2), d, 1000, stream=2)
    np.testing.assert_array_equal(a, draw_nodes(replica_generator(7, d, 0, 2), d, 1000, stream=2))
    assert not np.array_equal(a, draw_nodes(replica_generator(7, d, 0, 1), d, 1000, stream=1))


def test_stream_two_simulates_the_same_law_with_other_numbers_than_stream_one():
    # Reproducibility across T' sets, per stream: tests/unit/test_dynamics.py.
    kw = dict(mu=0.6, intervals=5_000, burn_in=100, replicas=3, seed=9)
    a = simulate([0.3, 0.5, 0.7], **kw, stream=2)
    assert a.attrs["force_stream"] == 2 and "replica, 2))" in a.attrs["seed_derivation"]
    v1 = simulate([0.3, 0.5, 0.7], **kw, stream=1)
    assert "force_stream" not in v1.attrs and v1.attrs["seed_derivation"] == SEED_DERIVATION
    assert not np.array_equal(a.velocity_mean.values, v1.velocity_mean.values)
    # Both are exact: the same law, so the same <V'> within the replicas' spread.
    se = np.hypot(a.velocity_mean.std("replica"), v1.velocity_mean.std("replica")) / math.sqrt(3)
    assert (abs(a.velocity_mean.mean("replica") - v1.velocity_mean.mean("replica")) < 5 * se).all()


def test_stream_two_batches_join_without_a_seam():
    d = make_distribution(DEFAULT_SPEC)
    n = 2 * CHUNK_INTERVALS + 123
    nodes = draw_nodes(replica_generator(2, d, 1, 2), d, n, stream=2)
    assert nodes.size == n + 1
    # The batches are drawn in place into one buffer: run_replicas sees these nodes.
    from stickslip.model import dynamics

    acc = run_replicas([0.4], 1.0, d, n - 10, 10, seed=2, replicas=[1], stream=2)[0]
    whole = np.zeros((1, 1, dynamics.N_ACC))
    dynamics.advance(nodes.reshape(1, -1), np.array([0.4]), 1.0, 1.0, False, 10, np.zeros((1, 1)), whole)
    whole = whole[0]
    # Sums split over batches round differently from one long sum: rtol, and an atol for the
    # drive integral, a sum of ~1e5 terms of order 1 that cancel to ~1e-3 (rounding ~1e-11).
    np.testing.assert_allclose(acc, whole, rtol=1e-13, atol=1e-9)


def test_stream_two_is_the_same_on_threads_sharing_one_distribution():
    # Replicas on threads (as simulate(threads=...) runs them) share the distribution and its tables.
    d = make_distribution({"family": "gamma", "k": 0.7, "truncate": [None, 4.0]})

    def replica(r):
        return run_replicas([0.3, 0.6], 0.6, d, 3 * CHUNK_INTERVALS, 10, seed=3, replicas=[r], stream=2)

    serial = [replica(r) for r in range(6)]
    with ThreadPoolExecutor(max_workers=3) as pool:
        threaded = list(pool.map(replica, range(6)))
    for a, b in zip(serial, threaded):
        np.testing.assert_array_equal(a, b)


def test_point_names_keep_stream_one_and_mark_stream_two():
    values = dict(
        distribution="mueth_a=3.0_b=0.75_beta=1.5",
        fluctuating="P",
        integrator="exact",
        tau=1.0,
        mu=0.6438,
        intervals=4000000,
        burn_in=1000,
        replicas=16,
        seed=20080101,
        T=0.5,
    )
    one, two = Point(**values), Point(**values, stream=2)
    assert one.path == (
        "points/mueth_a=3.0_b=0.75_beta=1.5/P_exact_tau1.0_mu0.6438_n4000000_burn1000_rep16_seed20080101/T0.5.nc"
    )
    assert two.path == one.path.replace("seed20080101/", "seed20080101_stream2/")
    # Each name reads back, through Snakemake's wildcard constraints, to its point.
    regex = re.escape(POINT_PATTERN)
    for name, constraint in WILDCARD_CONSTRAINTS.items():
        regex = regex.replace(re.escape("{" + name + "}"), f"(?P<{name}>{constraint})", 1)
    for point in (one, two):
        match = re.fullmatch(regex, point.path)
        assert Point.from_wildcards(match.groupdict()) == point


def _run_config(**extra):
    config = yaml.safe_load((REPO / "config/test.yaml").read_text()) | extra
    config.setdefault("name", "test")
    return config


def test_the_run_key_sets_every_point_and_is_checked_by_name():
    from stickslip.workflow.configuration import ConfigError, check_run

    grid = check_run(_run_config(stream=2), REPO / "config/schema.yaml", "config/test.yaml")
    assert {p.stream for p in grid.points()} == {2}
    default = check_run(_run_config(), REPO / "config/schema.yaml", "config/test.yaml")
    assert {p.stream for p in default.points()} == {1}
    for bad in (3, "2", 1.5):
        with pytest.raises(ConfigError, match=r"config/test.yaml: .*stream"):
            check_run(_run_config(stream=bad), REPO / "config/schema.yaml", "config/test.yaml")
    checked = _run_config()
    check_run(checked, REPO / "config/schema.yaml", "config/test.yaml")
    with pytest.raises(ValueError, match=r"run: stream = 3: choose a force stream version"):
        RunGrid(checked | {"stream": 3}, key="run")


def test_the_alias_table_never_draws_a_component_without_weight():
    from stickslip.forces.table_sampler import vose_alias_table

    rng = np.random.default_rng(8)
    for size in (1, 2, 7, 64, 1000):
        weights = np.concatenate((rng.random(size) ** 8, np.zeros(_next_pow2(size) - size)))
        prob, alias = vose_alias_table(weights)
        # Column i gives i with probability prob[i], else alias[i]: the total of each component is its weight.
        total = prob.copy()
        np.add.at(total, alias, 1.0 - prob)
        np.testing.assert_allclose(total / total.sum(), weights / weights.sum(), atol=1e-12)
        zero = weights == 0
        assert np.all(prob[zero] == 0) and np.all(weights[alias[prob < 1]] > 0)


def _next_pow2(n):
    return 1 << max(0, (n - 1).bit_length())


#: (spec, replica) -> (first nodes, exactly rounded sum of the first 70 001) of stream 2 with seed
#: 20080101, printed by this branch when stream 2 was introduced. Two batches, the tail and the
#: delegated cell of gamma k = 0.7 included. A change of the table sampler that changes these is
#: a new stream version, not an edit of version 2.
PINNED_STREAM_2 = [
    (
        DEFAULT_SPEC,
        0,
        [0.08872443495098022, 0.12408263787686534, 1.6942594973934357, 1.7765824022618524],
        70057.51534198469,
    ),
    (
        {"family": "gamma", "k": 2.0, "truncate": [0.5, 2.0]},
        1,
        [0.9235041808884835, 0.8797400597635563, 0.8472902302879163, 1.269326766220496],
        69994.63459836185,
    ),
    (
        {"family": "gamma", "k": 0.7},
        2,
        [0.24938910353074992, 0.07450207580294708, 3.3221685813812343, 0.08427276949258893],
        70226.7863542423,
    ),
]


@pytest.mark.parametrize("spec, replica, first, total", PINNED_STREAM_2, ids=["mueth", "gamma-trunc", "gamma-k0.7"])
def test_stream_two_is_pinned(spec, replica, first, total):
    d = make_distribution(spec)
    nodes = draw_nodes(replica_generator(20080101, d, replica, 2), d, 70_000, stream=2)
    assert nodes[:4].tolist() == first
    assert math.fsum(nodes) == total
