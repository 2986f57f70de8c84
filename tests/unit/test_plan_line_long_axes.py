"""A run's description in the plan line stays one short line however many values an axis has."""

from __future__ import annotations

import copy

import yaml
from runs import REPO

from stickslip.simulation.grid import DESCRIBED_VALUES
from stickslip.workflow.configuration import check_runs

BASE = yaml.safe_load((REPO / "config/config.yaml").read_text())


def _grid(mu: list[float]):
    config = copy.deepcopy(BASE) | {"name": "long", "compare": {"reconciliation": None}}
    config["grid"] = config["grid"] | {"mu": mu}
    return check_runs(config, REPO / "config", REPO / "config/schema.yaml")["long"][1]


def test_a_long_numeric_axis_is_shown_by_its_first_and_last_values():
    mu = [round(0.1 + 0.001 * k, 4) for k in range(500)]
    text = _grid(mu).describe_curves()
    assert text == "500 curves (distribution mueth; mu 0.1, 0.101, 0.102, …, 0.599 (500 values))"


def test_a_short_axis_is_listed_whole():
    mu = [round(0.4 + 0.05 * k, 4) for k in range(DESCRIBED_VALUES)]
    text = _grid(mu).describe_curves()
    assert text == f"{DESCRIBED_VALUES} curves (distribution mueth; mu {', '.join(f'{m:g}' for m in mu)})"
