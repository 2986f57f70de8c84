"""The CPU seconds of each test, on request (``-p cpu_times``): what the suite's time is spent on.

The machine the suite runs on is often shared, so wall times say as much
about the neighbours as about a test. This plugin records, for each test
phase (setup, call, teardown), the user + system CPU seconds of the test
process and of the processes it waited for (Snakemake and its jobs), and
prints the costliest at the end, with the session's total. Under
pytest-xdist each worker measures its own tests and sends the figures to
the controller with the test's report.

Only waited-for children count (``RUSAGE_CHILDREN``: every Snakemake call a
test runs, and the jobs that call waited for, since each test's Snakemake is
a child of the test's process): a process the test starts and does not wait
for is not measured, nor a session build another worker did (it counts
where it was built).
"""

from __future__ import annotations

import resource

import pytest

#: How many of the costliest test phases to print.
SHOWN = 30


def cpu_seconds() -> float:
    """User + system CPU seconds of this process and of its waited-for children so far."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    report = yield
    started = getattr(item, "_cpu_started", None)
    if started is not None:
        report.user_properties.append(("cpu_seconds", cpu_seconds() - started))
    return report


def _start(item):
    item._cpu_started = cpu_seconds()


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):
    _start(item)


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_call(item):
    _start(item)


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_teardown(item):
    _start(item)


_MEASURED: list[tuple[float, str, str]] = []


def pytest_runtest_logreport(report):
    for key, value in report.user_properties:
        if key == "cpu_seconds":
            _MEASURED.append((value, report.when, report.nodeid))


def pytest_terminal_summary(terminalreporter):
    if not _MEASURED:
        return
    total = sum(seconds for seconds, _, _ in _MEASURED)
    terminalreporter.write_sep("=", f"CPU seconds per test phase (total {total:.1f} s)")
    for seconds, when, nodeid in sorted(_MEASURED, reverse=True)[:SHOWN]:
        terminalreporter.write_line(f"{seconds:8.1f}s {when:<8} {nodeid}")
    by_file: dict[str, float] = {}
    for seconds, _, nodeid in _MEASURED:
        by_file[nodeid.split("::")[0]] = by_file.get(nodeid.split("::")[0], 0.0) + seconds
    terminalreporter.write_sep("-", "CPU seconds per test file")
    for path, seconds in sorted(by_file.items(), key=lambda item: -item[1])[:SHOWN]:
        terminalreporter.write_line(f"{seconds:8.1f}s {path}")
