"""The opt-in reconciliation scan with forward Euler at dt = 0.01 is the default one plus that integrator."""

from __future__ import annotations

from runs import REPO

from stickslip.workflow.configuration import check_runs

SCHEMA = REPO / "config/schema.yaml"


def _run(name):
    return dict(check_runs({"scan": name}, REPO / "config", SCHEMA)[name][0])


def test_the_euler_scan_repeats_the_reconciliation_scan_and_adds_euler_at_dt_001():
    default, euler = _run("reconcile"), _run("reconcile-euler")
    assert default["grid"]["integrator"] == ["exact", "euler-0.1"]
    assert euler["grid"]["integrator"] == ["exact", "euler-0.1", "euler-0.01"]
    for run in (default, euler):
        for key in ("name", "description"):
            run.pop(key)
        run["grid"].pop("integrator")
    assert euler == default
