"""A point's file name reads back, through the pipeline's wildcard constraints, to the same point."""

from __future__ import annotations

import re

from hypothesis import given
from hypothesis import strategies as st

from stickslip.simulation.grid import POINT_PATTERN, WILDCARD_CONSTRAINTS, Point


def pattern_regex() -> re.Pattern:
    """POINT_PATTERN as Snakemake matches it: each wildcard a named group with its constraint."""
    regex, position = "", 0
    for match in re.finditer(r"\{(\w+)\}", POINT_PATTERN):
        regex += (
            re.escape(POINT_PATTERN[position : match.start()]) + f"(?P<{match[1]}>{WILDCARD_CONSTRAINTS[match[1]]})"
        )
        position = match.end()
    return re.compile(regex + re.escape(POINT_PATTERN[position:]) + "$")


positive = st.floats(min_value=1e-6, max_value=1e6, allow_nan=False, allow_infinity=False)


@given(
    distribution=st.sampled_from(
        ["mueth_a=3.0_b=0.75_beta=1.5", "gamma_k=2.0_cut=0.2-inf", "uniform_high=2.0_low=0.0"]
    ),
    fluctuating=st.sampled_from(["P", "T"]),
    integrator=st.sampled_from(["exact", "euler-0.01", "euler-1e-05"]),
    tau=positive,
    mu=positive,
    intervals=st.integers(1, 10**9),
    burn_in=st.integers(0, 10**6),
    replicas=st.integers(2, 1000),
    seed=st.integers(0, 2**63 - 1),
    T=st.floats(min_value=0.0, max_value=1.0, exclude_max=True),
)
def test_point_path_reads_back_to_the_same_point(**values):
    point = Point(**values)
    match = pattern_regex().match(point.path)
    assert match is not None, point.path
    assert Point.from_wildcards(match.groupdict()) == point


def test_a_points_path_is_kept_on_it_and_takes_no_part_in_what_the_point_is():
    import dataclasses
    import pickle

    from stickslip.simulation.grid import Point, point_fields

    point = Point("mueth_a=3.0", "P", "exact", 1.0, 0.6438, 1000, 20, 4, 7, 0.25, stream=2)
    fresh = Point("mueth_a=3.0", "P", "exact", 1.0, 0.6438, 1000, 20, 4, 7, 0.25, stream=2)
    assert point.path is point.path and point.curve == point.path.rsplit("/", 1)[0]
    assert point == fresh and hash(point) == hash(fresh) and {point: 1}[fresh] == 1
    assert list(point_fields(point)) == [f.name for f in dataclasses.fields(Point)]
    assert point_fields(point) == dataclasses.asdict(fresh)
    # A copy made from its fields, or through pickle, names the same file.
    assert Point(**point_fields(point)).path == point.path == pickle.loads(pickle.dumps(point)).path
    assert dataclasses.replace(point, T=0.5).path == point.path.replace("T0.25.nc", "T0.5.nc")
    assert Point.from_path(f"/x/results/{point.path}") == point
