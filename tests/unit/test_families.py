"""The force families' registry: one class per family, the wrapper family-independent, streams unchanged.

The pinned values below were printed by the code of main at 8852704, before
the families became classes (``python -c`` on ``make_distribution``,
``grid.distribution_id`` and ``simulation.replica_generator``): a point's
file name and its random stream must not change with the refactoring.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from runs import REPO
from scipy import stats

from stickslip.forces import families
from stickslip.forces.distributions import DEFAULT_SPEC, ForceDistribution, Window, make_distribution, window_of
from stickslip.forces.families import FAMILIES, Family
from stickslip.simulation.grid import distribution_id
from stickslip.simulation.replicas import replica_generator

#: (spec, replica) -> (distribution id, first draws of replica_generator(20080101, d, replica)) on main,
#: force stream 1 (the default then; asked for by name since the default is the pipeline's stream 2).
PINNED = [
    (
        DEFAULT_SPEC,
        0,
        "mueth_a=3.0_b=0.75_beta=1.5",
        [
            0.06443696368765137,
            0.17571500020408487,
            0.9442496321898656,
            0.04214375156457727,
            1.5450036225671362,
            0.12144985833888489,
        ],
    ),
    (
        {"family": "gamma", "k": 2.0, "truncate": [0.5, 2.0]},
        1,
        "gamma_k=2.0_cut=0.5-2.0",
        [0.4921793525122823, 1.2196711930254809, 0.5897094504651136, 0.7877222513553849],
    ),
    (
        {"family": "mueth", "normalisation": "as-written", "truncate": [None, 3.0]},
        2,
        "mueth_a=3.0_b=0.75_beta=1.5_normalisation=as-written_cut=0.0-3.0",
        [0.5462263378669849, 0.7602783187678953, 2.3061807636992846, 1.3239058520410834],
    ),
]


@pytest.mark.parametrize("spec, replica, ident, draws", PINNED, ids=[p[2] for p in PINNED])
def test_ids_and_streams_are_those_of_main(spec, replica, ident, draws):
    d = make_distribution(spec)
    assert distribution_id(d) == ident
    drawn = d.sample(replica_generator(20080101, d, replica, stream=1), len(draws), stream=1)
    # Bit for bit: the same floats, not close ones (the unit-mean scale of
    # mueth included, which its special functions and moments set).
    assert drawn.tolist() == draws


def test_the_registry_is_every_family_class_in_order():
    assert list(FAMILIES) == ["mueth", "exponential", "uniform", "gamma", "halfnormal", "constant", "empirical"]
    for name, cls in FAMILIES.items():
        assert issubclass(cls, Family) and cls.name == name
    # The schema keeps no list of its own: the registry is the only one.
    spec_schema = yaml.safe_load((REPO / "config/schema.yaml").read_text())["properties"]["grid"]["properties"][
        "distribution"
    ]["additionalProperties"]
    assert "enum" not in spec_schema["properties"]["family"]
    with pytest.raises(ValueError, match="choose one of " + ", ".join(FAMILIES) + "$"):
        make_distribution({"family": "nope"})


def test_the_wrapper_keeps_no_family_state():
    d = make_distribution({"family": "exponential", "truncate": [20.0, None]})
    assert not hasattr(d, "_key")
    assert not any(hasattr(d, name) for name in ("_upper", "_s_lo", "_s_hi", "_f_lo", "_prop_c", "_accept"))
    raw = FAMILIES["exponential"]()
    # window_of is a function of its arguments: it returns the window and changes nothing.
    first, again = window_of(raw, 20.0, math.inf), window_of(raw, 20.0, math.inf)
    assert isinstance(first, Window) and first == again
    assert first.upper and first.mass == pytest.approx(math.exp(-20.0), rel=1e-14)
    assert window_of(raw, 2.0, 1.0) == Window(2.0, 1.0, 0.0)


@pytest.fixture
def triangular_family():
    """A family added in the test: p(y) = 2 (1 - y) on [0, 1], with nothing but its class."""

    class Triangular(Family):
        name = "triangular-test"
        parameters = {"width": 1.0}

        @classmethod
        def check(cls, params, fail):
            if params["width"] <= 0:
                fail("width", "must be > 0")

        def __init__(self, width):
            self.w, self.hi = width, width

        def pdf(self, y):
            y = np.asarray(y, dtype=float)
            return np.where((y >= 0) & (y <= self.w), 2.0 * (1.0 - y / self.w) / self.w, 0.0)

        def cdf(self, y):
            t = np.clip(np.asarray(y, dtype=float) / self.w, 0.0, 1.0)
            return t * (2.0 - t)

        def sf(self, y):
            t = np.clip(np.asarray(y, dtype=float) / self.w, 0.0, 1.0)
            return (1.0 - t) ** 2

        def ppf(self, u):
            return self.w * (1.0 - np.sqrt(1.0 - u))

        def isf(self, q):
            return self.w * (1.0 - np.sqrt(q))

        def moment(self, k, a, b):
            a, b = max(a, 0.0), min(b, self.w)
            w = self.w
            return float(
                2.0 / w * ((b ** (k + 1) - a ** (k + 1)) / (k + 1) - (b ** (k + 2) - a ** (k + 2)) / ((k + 2) * w))
            )

        def small_force_exponent(self):
            return 1.0, "triangular: p(0) > 0"

    yield Triangular
    del FAMILIES[Triangular.name]


def test_a_new_family_is_one_class(triangular_family):
    d = make_distribution({"family": "triangular-test", "width": 3.0})
    # Mean w/3, variance w^2/18: unit mean and variance 1/2 after rescaling.
    assert d.raw_mean == pytest.approx(1.0, rel=1e-14) and d.variance == pytest.approx(0.5, rel=1e-12)
    assert d.support == pytest.approx((0.0, 3.0))
    x = d.sample(np.random.default_rng(5), 100_000)
    assert stats.kstest(x, d.cdf).pvalue > 1e-3
    # Truncation, the normalisations and the checks come with it.
    cut = make_distribution({"family": "triangular-test", "width": 3.0, "truncate": [0.5, None]})
    assert cut.mean == pytest.approx(1.0, abs=1e-12) and cut.support[0] > 0
    written = make_distribution({"family": "triangular-test", "width": 3.0, "normalisation": "as-written"})
    assert written.mean == pytest.approx(1.0, rel=1e-14)
    with pytest.raises(ValueError, match=r"distribution\.width = -1: must be > 0"):
        make_distribution({"family": "triangular-test", "width": -1})
    assert d.small_force_exponent() == (1.0, "triangular: p(0) > 0")
    assert d.label == "triangular-test(width=3)"


def test_each_family_knows_its_small_force_exponent():
    from stickslip.model.asymptotics import small_force_exponent

    assert small_force_exponent(DEFAULT_SPEC)["k"] == 1.0
    assert small_force_exponent({"family": "mueth", "b": 1.0})["k"] == 3.0
    assert small_force_exponent({"family": "gamma", "k": 2.5})["k"] == 2.5
    for name in ("exponential", "halfnormal", "uniform"):
        assert small_force_exponent({"family": name})["k"] == 1.0
    with pytest.raises(ValueError, match="no small-force exponent for family 'constant'"):
        make_distribution("constant").small_force_exponent()


def test_module_layout():
    # The families' numerics live in stickslip.forces.families, the wrapper in stickslip.forces.distributions.
    assert isinstance(make_distribution(None), ForceDistribution)
    assert families.Mueth.parameters == {k: v for k, v in DEFAULT_SPEC.items() if k != "family"}
