"""What a user sees of a call and a run: the plan line, the comparison's text, the paper's laws in the figures.

In-process: configs go through ``configuration.call_config`` and
``runs_and_reasons`` as ``rules/common.smk`` calls them, the plan line is
``planning.describe``'s, and the figures and comparison are drawn from a
small synthetic dataset.
"""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from stickslip import planning
from stickslip.configuration import call_config, runs_and_reasons

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "config"
SCHEMA = CONFIG / "schema.yaml"


def _snakemake_config(*patches):
    """config/config.yaml with ``patches`` merged by Snakemake's own rule (its ``configfile:`` and ``--configfile``)."""
    from snakemake.utils import update_config

    config = yaml.safe_load((CONFIG / "config.yaml").read_text())
    for patch in patches:
        update_config(config, copy.deepcopy(patch))
    return config


def _call(tmp_path, *patches, args=None):
    """The runs and reasons of a call given ``patches`` as --configfile files (and ``args`` as --config)."""
    files = []
    for i, patch in enumerate(patches):
        files.append(tmp_path / f"mine{i}.yaml")
        files[-1].write_text(yaml.safe_dump(patch))
    merged = _snakemake_config(*patches, *([args] if args else []))
    return runs_and_reasons(call_config(merged, files, args), CONFIG, SCHEMA, files)


THREE_T = {"name": "mine", "grid": {"T": [0.3, 0.5, 0.7], "intervals": [20000], "replicas": [4]}}


# ---------------------------------------------------------------------------
# Which runs a call runs, and why
# ---------------------------------------------------------------------------


def test_a_users_configfile_does_not_pull_in_the_papers_reconciliation(tmp_path):
    runs, reasons = _call(tmp_path, THREE_T)
    assert list(runs) == ["mine"]
    assert runs["mine"][0]["compare"]["reconciliation"] is None
    assert len(runs["mine"][1].points()) == 3
    assert reasons == {"mine": f"from --configfile {tmp_path / 'mine0.yaml'}"}


def test_a_users_configfile_that_names_the_reconciliation_gets_it_and_the_plan_says_why(tmp_path):
    runs, reasons = _call(tmp_path, THREE_T | {"compare": {"reconciliation": "reconcile"}})
    assert list(runs) == ["mine", "reconcile"]
    assert reasons["reconcile"] == "named by mine's compare.reconciliation"
    # As a --config value too.
    runs, _ = _call(tmp_path, THREE_T, args={"compare": {"reconciliation": "reconcile"}})
    assert list(runs) == ["mine", "reconcile"]


def test_the_papers_own_run_keeps_its_reconciliation_and_the_plan_line_names_each_run_and_why():
    runs, reasons = runs_and_reasons(_snakemake_config(), CONFIG, SCHEMA)
    assert list(runs) == ["paper", "reconcile"]
    curves = {name: grid.describe_curves() for name, (_, grid) in runs.items()}
    points = [point for _, grid in runs.values() for point in grid.points()]
    line = planning.describe(planning.plan(points, "/nonexistent"), curves, reasons)
    assert "; run paper: 1 curve (distribution mueth), from config/config.yaml, the paper's run; " in line
    assert line.endswith(f"; run reconcile: {curves['reconcile']}, named by paper's compare.reconciliation")


def test_a_scan_run_says_its_file():
    _, reasons = runs_and_reasons({"scan": "mu"}, CONFIG, SCHEMA)
    assert reasons == {"mu": "from config/scans/mu.yaml"}


# ---------------------------------------------------------------------------
# The plan's estimate covers every job
# ---------------------------------------------------------------------------


def _tiny_points():
    runs, _ = runs_and_reasons(yaml.safe_load((CONFIG / "test.yaml").read_text()), CONFIG, SCHEMA)
    return runs["test"][1].points()


def test_the_plan_counts_the_jobs_beside_the_simulation():
    # The tiny run's simulation is under a millisecond by the rates, its call about half a minute of CPU.
    points = _tiny_points()
    simulation_only = planning.plan(points, "/nonexistent")
    assert simulation_only.cpu_hours * 3600 < 0.1
    everything = planning.plan(points, "/nonexistent", other_jobs=17)
    expected = 4 * planning.POINT_JOB_START_SECONDS + 17 * planning.OTHER_JOB_SECONDS
    assert everything.total_cpu_hours * 3600 == pytest.approx(simulation_only.cpu_hours * 3600 + expected)
    line = planning.describe(everything)
    assert f"about {expected:.0f} s of CPU for 21 jobs" in line
    assert "simulation 0 s, 4 point job starts at 0.7 s, 17 other jobs at 1.7 s" in line
    assert "the largest point job about 1 s" in line  # its start included, not "about 0 s"


def test_run_jobs_counts_one_job_per_missing_product_and_all_when_a_point_is_missing(tmp_path):
    products = [tmp_path / name for name in ("dataset.nc", "fig.pdf", "fig.png", "comparison.md", "law.nc", "law.csv")]
    assert planning.run_jobs(products, intermediate=2) == 4 + 2  # nothing there yet
    for product in products:
        product.write_text("")
    assert planning.run_jobs(products, intermediate=2) == 0
    products[2].unlink()  # one figure's PNG
    assert planning.run_jobs(products, intermediate=2) == 1 + 2
    assert planning.run_jobs(products, intermediate=2, points_missing=True) == 4 + 2


def test_a_call_with_nothing_to_do_says_so():
    line = planning.describe(planning.plan([], "/nonexistent"), {"test": "1 curve (distribution mueth)"})
    assert (
        line == "stickslip: 0 points, all simulated already, nothing else to do; run test: 1 curve (distribution mueth)"
    )
