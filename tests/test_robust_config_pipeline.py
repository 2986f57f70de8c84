"""The few robustness cases of the config that need Snakemake itself: --configfile merging, stamps under a lock.

Dry runs (``-n``) or calls refused before any job: each takes a few seconds.
"""

from __future__ import annotations

import yaml
from conftest import copy_workflow, snakemake


def test_a_configfile_null_removes_a_curve_and_the_plan_says_which_curves_run(tmp_path):
    workdir = copy_workflow(tmp_path / "wf")
    mine = {
        "name": "mine",
        "compare": {"reconciliation": None},
        "grid": {
            "T": [0.2, 0.4, 0.6, 0.8],
            "intervals": [20000],
            "replicas": [4],
            "distribution": {"mueth": None, "gamma": {"family": "gamma", "k": 3.0}},
        },
    }
    (workdir / "config/mine.yaml").write_text(yaml.safe_dump(mine))
    out = snakemake(workdir, "-n", "--configfile", "config/mine.yaml")
    assert "stickslip: 4 points, 4 to simulate: " in out.stderr
    assert "; run mine: 1 curve (distribution gamma)\n" in out.stderr
