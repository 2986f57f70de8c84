"""The few robustness cases of the config that need Snakemake itself: --configfile merging, stamps under a lock.

Dry runs (``-n``) or calls refused before any job: each takes a few seconds.
That a dry run writes nothing is test_stale_and_damaged.py's (on a fresh
checkout).
"""

from __future__ import annotations

import yaml
from runs import copy_workflow, snakemake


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
    assert "stickslip: 4 points, 4 to simulate in " in out.stderr
    assert "; run mine: 1 curve (distribution gamma), from --configfile config/mine.yaml\n" in out.stderr
    # Without its name it would have been the paper's run, writing into results/paper/: refused, naming it.
    del mine["name"]
    (workdir / "config/mine.yaml").write_text(yaml.safe_dump(mine))
    refused = snakemake(workdir, "-n", "--configfile", "config/mine.yaml", check=False)
    assert refused.returncode != 0
    assert "config/mine.yaml: sets no name: a --configfile is a run of its own" in refused.stdout + refused.stderr
    assert not (workdir / "results/paper").exists()


def test_a_call_refused_by_the_lock_leaves_the_stamps_alone(tiny_run_copy):
    workdir = tiny_run_copy
    config = ("--configfile", "config/test.yaml")
    stamp = workdir / "results/test/stamps/fit.json"
    before, stat = stamp.read_text(), stamp.stat()
    test = yaml.safe_load((workdir / "config/test.yaml").read_text())
    (workdir / "config/more.yaml").write_text(yaml.safe_dump({"fit": test["fit"] | {"bootstrap": 60}}))
    changed = (*config, "config/more.yaml")
    assert "results/test/stamps/fit.json would change" in snakemake(workdir, "-n", *changed).stderr
    # A call running on the tiny run, as Snakemake records it: the inputs of its DAG's jobs.
    locks = workdir / ".snakemake/locks"
    locks.mkdir(parents=True, exist_ok=True)
    (locks / "0.input.lock").write_text("results/test/dataset.nc\nresults/test/stamps/fit.json\n")
    fits = (workdir / "results/test/fits.json").stat().st_mtime_ns
    refused = snakemake(workdir, "--cores", "1", *changed, check=False)
    assert refused.returncode != 0
    assert stamp.read_text() == before and stamp.stat().st_mtime_ns == stat.st_mtime_ns
    assert "results/test/stamps/fit.json would change, but a running Snakemake call uses it" in refused.stderr
    assert (workdir / "results/test/fits.json").stat().st_mtime_ns == fits  # before any job
