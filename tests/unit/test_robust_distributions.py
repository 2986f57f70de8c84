"""Extreme force-distribution parameters: refused naming their key, in the CLI, a config and the API.

A family's parameters are bounded where its moments and samplers hold in
double precision (``Family.bounds``); the schema repeats the bounds, and any
law the bounds miss whose moments still do not come out as finite doubles
is refused naming its key (a property test over extreme floats, every
family). At the bounds themselves the law is right: its variance matches an
independent computation and both force streams' samples match its cdf.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from runs import REPO
from scipy import integrate, stats

from stickslip.cli import main
from stickslip.forces.distributions import FAMILIES, make_distribution
from stickslip.workflow.configuration import ConfigError, check_run

SCHEMA = REPO / "config/schema.yaml"
TEST_CONFIG = yaml.safe_load((REPO / "config/test.yaml").read_text())

#: The values that crashed (ZeroDivisionError, OverflowError) with a traceback naming no key.
CRASHED = [
    ({"family": "gamma", "k": 1e-300}, "k"),
    ({"family": "mueth", "beta": 1e-300}, "beta"),
    ({"family": "mueth", "beta": 1e300}, "beta"),
    ({"family": "uniform", "high": 1e-300}, "high"),
    ({"family": "uniform", "low": 1e300, "high": 2e300}, "low"),
    ({"family": "uniform", "high": 1e300}, "high"),
    ({"family": "uniform", "high": 1e308}, "high"),
]
#: Values that passed silently with wrong numbers: a variance 0 and samples of mean 0.25 (mueth), NaN (gamma).
WRONG = [({"family": "mueth", "beta": 1e4}, "beta"), ({"family": "gamma", "k": 1e300}, "k")]


@pytest.mark.parametrize("spec, name", CRASHED + WRONG)
def test_the_api_refuses_naming_the_key(spec, name):
    with pytest.raises(ValueError, match=rf"^grid\.distribution\.x\.{name} = .*: must be in \["):
        make_distribution(spec, key="grid.distribution.x")


@pytest.mark.parametrize("spec, name", CRASHED)
def test_the_cli_exits_2_naming_the_key(spec, name, capsys):
    import json

    with pytest.raises(SystemExit) as exit_:
        main(["simulate", "0.5", "--distribution", json.dumps(spec)])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert f"argument --distribution: distribution.{name} = " in err and "must be in [" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("spec, name", CRASHED)
def test_a_config_is_refused_naming_the_file_and_key(spec, name):
    config = copy.deepcopy(TEST_CONFIG)
    config["grid"]["distribution"] = {"x": spec}
    with pytest.raises(ConfigError, match=rf"^bad\.yaml: grid\.distribution\.x\.{name} = "):
        check_run(config, SCHEMA, "bad.yaml")


def test_the_schema_repeats_every_familys_bounds():
    schema = yaml.safe_load(SCHEMA.read_text())
    spec = schema["properties"]["grid"]["properties"]["distribution"]["additionalProperties"]["properties"]
    bounded = {name: (low, high) for family in FAMILIES.values() for name, (low, high) in family.bounds.items()}
    assert bounded, "no family declares bounds"
    for name, (low, high) in bounded.items():
        assert (spec[name]["minimum"], spec[name]["maximum"]) == (low, high), name
    # Every bound has its reasons, below and above.
    for family in FAMILIES.values():
        assert set(family.bounds) == set(family.bounds_reasons), family.name


# ---------------------------------------------------------------------------
# Any float: refused naming the key, or a law of finite moments
# ---------------------------------------------------------------------------

EXTREME = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False, allow_subnormal=True),
    st.sampled_from([0.0, 5e-324, 1e-308, 1e-300, 1e-200, 1e-100, 1e-7, 1e7, 1e100, 1e200, 1e300, 1.7e308]),
    st.floats(min_value=1e-9, max_value=1e9),
)


@st.composite
def specs(draw):
    family = draw(st.sampled_from([name for name, cls in FAMILIES.items() if not cls.reads_data]))
    spec = {"family": family}
    for name in FAMILIES[family].parameters:
        if draw(st.booleans()):
            spec[name] = draw(EXTREME)
    if draw(st.booleans()):
        spec["truncate"] = [draw(st.none() | EXTREME), draw(st.none() | EXTREME)]
    if draw(st.booleans()):
        spec["normalisation"] = "as-written"
    return spec


def _law_or_refusal(spec, key="grid.distribution.x"):
    try:
        law = make_distribution(spec, key=key)
    except ValueError as error:
        assert str(error).startswith(key), error
        return None
    assert math.isfinite(law.mean) and law.mean > 0, law
    assert math.isfinite(law.variance) and law.variance >= 0, law
    lo, hi = law.support
    assert math.isfinite(lo) and lo >= 0 and hi >= lo, law
    if law.normalisation == "unit-mean":
        assert abs(law.mean - 1.0) < 1e-9, law
    return law


@settings(max_examples=300, deadline=None)
@given(specs())
def test_any_parameters_give_a_finite_law_or_a_refusal_naming_the_key(spec):
    _law_or_refusal(spec)


@settings(max_examples=100, deadline=None)
@given(st.lists(EXTREME, min_size=2, max_size=6, unique=True), st.lists(st.floats(0.01, 1.0), min_size=5, max_size=5))
def test_an_empirical_table_of_any_scale_gives_a_finite_law_or_a_refusal(edges, masses):
    # A table written in a spec, as a data file's values would give it: edges at any scale.
    edges = sorted(abs(e) for e in edges)
    if len(set(edges)) < 2:
        return
    edges = sorted(set(edges))
    _law_or_refusal({"family": "empirical", "edges": edges, "masses": masses[: len(edges) - 1]})


def test_an_empirical_table_far_from_1_is_refused_naming_the_key_and_the_remedy():
    with pytest.raises(ValueError, match=r"^distribution: the law empirical.*give the data in units"):
        make_distribution({"family": "empirical", "edges": [0.0, 1e-300], "masses": [1.0]})


# ---------------------------------------------------------------------------
# At the bounds, the law is right
# ---------------------------------------------------------------------------


def _mueth_variance(b: float, beta: float) -> float:
    """Variance of the unit-mean Mueth law, by quadrature in u = beta y, 1 - b e^(-y^2) written without cancellation."""

    def moment(k):
        weight = lambda u: u**k * math.exp(-u) * ((1.0 - b) - b * math.expm1(-((u / beta) ** 2)))  # noqa: E731
        return integrate.quad(weight, 0, np.inf, epsabs=0, epsrel=1e-13, limit=500)[0]

    m0, m1, m2 = moment(0), moment(1), moment(2)
    return m2 * m0 / m1**2 - 1.0


def _uniform_variance(low, high):
    return (high - low) ** 2 / 12.0 / ((low + high) / 2.0) ** 2


AT_BOUNDS = [
    ({"family": "gamma", "k": 1e-6}, 1e6),
    ({"family": "gamma", "k": 1e5}, 1e-5),
    ({"family": "mueth", "b": 0.75, "beta": 1e-100}, 1.0),  # an exponential law, up to 1e-100
    ({"family": "mueth", "b": 0.75, "beta": 100.0}, _mueth_variance(0.75, 100.0)),
    ({"family": "mueth", "b": 1.0, "beta": 100.0}, _mueth_variance(1.0, 100.0)),
    ({"family": "uniform", "low": 0.0, "high": 1e-100}, _uniform_variance(0.0, 1.0)),
    ({"family": "uniform", "low": 0.5e100, "high": 1e100}, _uniform_variance(0.5, 1.0)),
]


@pytest.mark.parametrize("spec, variance", AT_BOUNDS)
def test_at_the_bounds_the_variance_is_right(spec, variance):
    law = make_distribution(spec)
    # The closed forms and quadratures agree to rounding; the family's own quadrature to 1e-12.
    assert law.variance == pytest.approx(variance, rel=1e-10)


def _chi2_pvalue(law, x):
    """P-value of x against the law's cdf, over 20 bins of equal probability (bins that underflow to 0 merged)."""
    lo, hi = law.support[0], min(law.support[1], 1e300)
    edges = []
    for p in np.linspace(0.05, 0.95, 19):
        a, b = lo, hi
        for _ in range(300):  # bisection, geometric while the bracket spans decades
            mid = 0.5 * (a + b) if b < 4 * max(a, 1e-300) else math.sqrt(max(a, 1e-300) * b)
            a, b = (mid, b) if law.cdf(mid) < p else (a, mid)
        edges.append(b)
    edges = np.unique([lo, *edges, np.inf])
    expected = np.diff(np.concatenate([[0.0], law.cdf(edges[1:-1]), [1.0]])) * x.size
    counts = np.histogram(x, edges)[0]
    return stats.chi2.sf(((counts - expected) ** 2 / expected).sum(), counts.size - 1)


@pytest.mark.parametrize("stream", [1, 2])
@pytest.mark.parametrize("spec", [s for s, _ in AT_BOUNDS if s.get("b") != 1.0])
def test_at_the_bounds_both_streams_sample_the_law(spec, stream):
    law = make_distribution(spec)
    x = law.sample(np.random.default_rng(7), 20_000, stream=stream)
    assert np.isfinite(x).all()
    # Seeded: the same draws every run; a wrong sampler (or cdf) gives p far below this.
    assert _chi2_pvalue(law, x) > 1e-4
