"""Every NetCDF product follows CF-1.10, as judged by the IOOS compliance checker.

The checker (``compliance-checker``, in the ``test`` extra) needs Debian's
``libudunits2-0``, which ``.ci/run`` installs. Where it cannot be imported the
tests are skipped, except in CI (``CI=true``), where they fail instead: there
a missing checker is a broken setup, not a reason to pass.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
import xarray as xr

from stickslip.netcdf import CF_CONVENTIONS, write_dataset

#: The checker's priorities: a finding of weight 3 (high: "must") or 2 (medium: "should") fails the test;
#: weight 1 (low: recommendations) is reported by the checker only.
FAILING_WEIGHTS = {3: "high", 2: "medium"}

#: Kinds of product the tiny run must write, by a path fragment (the scan summary is built with it: conftest.py).
PRODUCTS = (
    "results/points/",
    "test/dataset.nc",
    "test/fits.nc",
    "test/trace.nc",
    "test/phases.nc",
    "test/forces/",
    "test/summary.nc",
    "test/wall_law.nc",
)


@pytest.fixture(scope="module")
def suite():
    """The compliance checker's suite with its checkers loaded; skipped (failed in CI) without it."""
    try:
        from compliance_checker.runner import CheckSuite

        checks = CheckSuite()
        # Loading the checkers imports cf_units, which fails without libudunits2.
        checks.load_all_available_checkers()
    except (ImportError, OSError) as error:
        message = f"compliance-checker cannot be used ({error}); .ci/run installs it and libudunits2-0"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    if "cf:1.10" not in checks.checkers:
        pytest.fail(f"this compliance-checker has no cf:1.10 checker (only {sorted(checks.checkers)})")
    return checks


def findings(suite, path) -> list[str]:
    """The high and medium cf:1.10 failures of ``path``, and any check that crashed, as text."""
    ds = suite.load_dataset(str(path))
    try:
        results, errors = suite.run_all(ds, ["cf:1.10"], skip_checks=[])["cf:1.10"]
    finally:
        ds.close()
    out = []
    for result in results:
        scored, possible = result.value if isinstance(result.value, tuple) else (int(bool(result.value)), 1)
        if result.weight in FAILING_WEIGHTS and scored < possible:
            out += [
                f"{FAILING_WEIGHTS[result.weight]}: {result.name}: {msg}" for msg in result.msgs or ["(no message)"]
            ]
    # A check that raises says nothing about the file: count it as a finding rather than a pass.
    out += [f"checker crashed in {name}: {error!r}" for name, (error, _) in errors.items()]
    return out


def test_every_product_of_the_tiny_run_follows_cf(suite, tiny_run):
    paths = sorted(p for p in (tiny_run / "results").rglob("*.nc") if not p.name.startswith("."))
    for kind in PRODUCTS:
        assert any(kind in str(p) for p in paths), f"no {kind} product to check"
    report = {str(p.relative_to(tiny_run)): findings(suite, p) for p in paths}
    failing = {path: found for path, found in report.items() if found}
    assert not failing, "\n".join(f"{path}:\n  " + "\n  ".join(found) for path, found in failing.items())
    for path in paths:
        with xr.open_dataset(path) as ds:
            assert ds.attrs["Conventions"] == CF_CONVENTIONS and ds.attrs["title"], path
            assert "stickslip" in ds.attrs["history"] and "Snakemake rule" in ds.attrs["history"], path


def test_writer_gives_cf_labels_and_keeps_values(suite, tmp_path):
    """A string dimension (as a scan's distribution axis) and NaN data: clean, and read back unchanged."""
    labels = np.array(["mueth", "exponential", "uniform"])
    ds = xr.Dataset(
        {
            "velocity": (
                ("distribution", "T"),
                np.array([[0.1, np.nan], [0.2, 0.3], [0.4, 0.5]]),
                {"long_name": "mean slip velocity", "units": "1"},
            )
        },
        coords={
            "distribution": ("distribution", labels, {"long_name": "force distribution"}),
            "T": ("T", [0.2, 0.4], {"long_name": "rescaled tangential force", "units": "1"}),
        },
        attrs={"title": "a test product", "history": "2026-01-01T00:00:00Z an earlier step"},
    )
    path = tmp_path / "labels.nc"
    write_dataset(ds, path, writer="test_cf")
    assert findings(suite, path) == []
    with xr.open_dataset(path) as back:
        assert back["distribution"].values.tolist() == labels.tolist()
        np.testing.assert_array_equal(back["velocity"].values, ds["velocity"].values)
        np.testing.assert_array_equal(back["T"].values, ds["T"].values)
        earlier, line = back.attrs["history"].split("\n")
        assert earlier == ds.attrs["history"] and line.endswith("test_cf")
    assert "Conventions" not in ds.attrs  # the caller's dataset is left as it was


def test_the_wall_law_product_follows_cf(suite, tiny_run):
    assert findings(suite, tiny_run / "results/test/wall_law.nc") == []
