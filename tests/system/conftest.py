"""The system tier: tests of the pipeline against real outside systems (SLURM, the CF checker, a browser, a tmpfs).

Each is skipped, saying why, where its system is missing, but not under CI
(``CI=true``): there a skip means a broken setup, and it fails instead.
"""

import os

import pytest

IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    report = yield
    if IN_CI and report.skipped:
        reason = report.longrepr[-1] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"skipped under CI=true, where every system test must run: {reason}"
    return report
