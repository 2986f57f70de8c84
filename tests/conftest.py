"""What every tier shares: the hypothesis profiles, numba's cache filled first, and the tiny run that many tests read.

The tiers: ``unit/`` (in-process), ``pipeline/`` (Snakemake runs and other
processes), ``system/`` (a real SLURM, the CF checker, a real browser). The
helpers that run the workflow are in ``runs.py`` beside this file.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import kernels
import pytest
from hypothesis import HealthCheck, settings
from runs import REPO, build_hostile_report, build_tiny_run, build_tiny_simulation, built_once, copy_run

# Property tests explore new examples on every local run, but CI must not fail
# at random: there they draw the same examples every time (derandomize) and
# keep no example database between runs. Seeded numpy tests are deterministic
# everywhere. Select a profile by hand with --hypothesis-profile=NAME.
settings.register_profile(
    "ci", derandomize=True, database=None, print_blob=True, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", print_blob=True)
settings.load_profile("ci" if os.environ.get("CI", "").lower() in ("1", "true", "yes") else "dev")


#: The order tests are handed to the workers in (pyproject.toml: one at a time, to whichever is free), by
#: path: the longest first, so that the many short unit tests fill the end instead of one long test
#: running alone at it. The SLURM test is mostly waiting for its cluster jobs: started first, its wait
#: overlaps the other worker's work.
FIRST = ("tests/system/test_slurm.py", "tests/pipeline/test_scans.py", "tests/system/", "tests/pipeline/")

#: The shared runs (runs.built_once) that take a test's setup each, in the order their first tests are
#: handed out, after the SLURM test where it runs (it builds the tiny run's simulation, then mostly
#: waits), else first. xdist deals two tests to each worker at first (the first two to one, the next two to
#: the other) and one more to a worker whenever it starts its next: so the SLURM test's worker goes on
#: to the rest of the tiny run, the other worker builds tiny-a's points with tiny-b and then the rest
#: of tiny-a, each on what the earlier builds left, and no test waits on another's build with its worker
#: idle.
BUILDS = ("tiny_run", "scanned_b", "scanned")


def pytest_configure(config):
    # In xdist's controller (or a run without workers), before the workers start: see kernels.py.
    if "PYTEST_XDIST_WORKER" not in os.environ:
        package = Path(importlib.util.find_spec("stickslip").submodule_search_locations[0])
        kernels.start_compiling(package, REPO / "config/data/mueth-samples.txt")
    # In every process that runs tests (not xdist's controller): their simulations load what it compiles.
    if "PYTEST_XDIST_WORKER" in os.environ or not config.getoption("numprocesses", None):
        kernels.wait_before_compiling()


def pytest_collection_finish(session):
    # A worker that will build the shared runs waits for the kernels before its first test, not inside
    # the setup of whichever test first builds one: the compile is the session's start-up, not that
    # test's time. Runs with no pipeline or system test (tests/unit) do not wait: their tests run while
    # the kernels compile, and the few that simulate wait at their first kernel (wait_before_compiling).
    if "PYTEST_XDIST_WORKER" in os.environ and any(
        item.nodeid.startswith(("tests/pipeline/", "tests/system/")) for item in session.items
    ):
        kernels.wait_for_kernels()


def pytest_unconfigure(config):
    if "PYTEST_XDIST_WORKER" not in os.environ:
        kernels.wait_for_kernels()
        kernels.stop_compiling()


def pytest_collection_modifyitems(items):
    def rank(item):
        path = item.nodeid.split("::")[0]
        return next((i for i, prefix in enumerate(FIRST) if path.startswith(prefix)), len(FIRST))

    items.sort(key=rank)  # stable: in file order within a rank
    firsts = []
    for build in BUILDS:
        first = next(
            (item for item in items if build in getattr(item, "fixturenames", ()) and item not in firsts), None
        )
        if first is not None:
            firsts.append(first)
    rest = [item for item in items if item not in firsts]
    lead = rest[:1] if rest and rest[0].nodeid.startswith(FIRST[0]) else []
    items[:] = lead + firsts + rest[len(lead) :]


@pytest.fixture(scope="session")
def tiny_simulation(tmp_path_factory):
    """The workflow run once on config/test.yaml up to its simulation's products (runs.TINY_SIMULATION): read only."""
    return built_once(tmp_path_factory, "tiny-simulation", build_tiny_simulation)


@pytest.fixture(scope="session")
def tiny_run(tiny_simulation, tmp_path_factory):
    """The workflow run once on config/test.yaml, with its report: read only (``tiny_run_copy`` to change it).

    A copy of :func:`tiny_simulation` run to its end. Under CI the SLURM
    test, which goes first and reads the simulation only, builds that part
    alone, and the next test to ask for the whole run builds the rest.
    """
    return built_once(tmp_path_factory, "tiny", lambda workdir: build_tiny_run(tiny_simulation, workdir))


@pytest.fixture
def tiny_run_copy(tiny_run, tmp_path):
    """A copy of the finished tiny run for one test to change."""
    return copy_run(tiny_run, tmp_path / "run")


@pytest.fixture(scope="session")
def hostile_report_run(tiny_run, tmp_path_factory):
    """The tiny run with a description that is markup (runs.ATTACK), and its report: read only."""
    return built_once(tmp_path_factory, "hostile", lambda workdir: build_hostile_report(tiny_run, workdir))
