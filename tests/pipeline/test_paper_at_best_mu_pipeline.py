"""The paper run's figures read the best mu of the reconciliation its comparison names."""

from __future__ import annotations

import yaml
from runs import copy_workflow, jobs_planned

FIGURE = "results/paper/figures/fig3_velocity_temperature.png"
# An option of one value first: --quiet's list of values would swallow the target.
TARGET = ("--cores=1", FIGURE)


def test_the_paper_runs_figures_wait_for_the_reconciliation_it_names(tmp_path):
    workdir = copy_workflow(tmp_path)
    assert jobs_planned(workdir, *TARGET)["reconcile"] == 1
    alone = workdir / "alone.yaml"
    alone.write_text(yaml.safe_dump({"name": "paper", "compare": {"reconciliation": None}}))
    planned = jobs_planned(workdir, *TARGET, f"--configfile={alone}")
    assert planned["figures"] == 1 and "reconcile" not in planned
