"""The planning and job-start benchmarks measure what they say (no timed assertions)."""

from __future__ import annotations

import pytest

from stickslip.cli import main
from stickslip.workflow import pipeline_benchmark


@pytest.mark.parametrize("n_points", [0, 19, 30, -20])
def test_synthetic_grid_refuses_sizes_it_cannot_make(n_points):
    with pytest.raises(ValueError, match=f"points = {n_points}: must be a positive multiple of 20"):
        pipeline_benchmark.synthetic_grid(n_points)


def test_synthetic_grid_has_the_points_asked_for():
    grid = pipeline_benchmark.synthetic_grid(1_000)
    assert len(grid["T"]) * len(grid["mu"]) == 1_000
    assert len(set(grid["mu"])) == len(grid["mu"]) and len(set(grid["T"])) == len(grid["T"])
    assert all(0 <= T < 1 for T in grid["T"]) and all(mu > 0 for mu in grid["mu"])


def test_a_folder_without_a_workflow_is_named(tmp_path):
    with pytest.raises(ValueError, match=f"--workflow {tmp_path}: not a stickslip workflow folder"):
        pipeline_benchmark.find_workflow(tmp_path)
    assert main(["benchmark", "--plan", "40", "--workflow", str(tmp_path)]) == 1
