"""The reconciliation in the pipeline: a tiny scan's products rank every reading of the paper's method."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr
import yaml
from runs import copy_workflow, snakemake

from stickslip.analysis.reconciliation import mu_matching

T_GRID = np.round(np.arange(0.1, 0.91, 0.1), 10)


TINY = {
    "name": "tiny-reconcile",
    "description": "Tiny reconciliation for the tests.",
    "grid": {
        "T": T_GRID.tolist(),
        # A scan is merged onto config/config.yaml: null drops its mueth curve.
        "distribution": {"mueth": None, "written": {"family": "mueth", "normalisation": "as-written"}},
        "integrator": ["exact", "euler-0.1"],
        "intervals": [20000],
        "burn_in": [100],
        # Enough replicas that a resample of them is rarely degenerate: the
        # reported readings' intervals need 90 % of the resamples to fit.
        "replicas": [8],
        "seed": [1],
    },
    "fit": {"bootstrap": 20},
    "trace": {"intervals": 6, "burn_in": 50, "samples_per_interval": 50},
    "forces": {"sample_size": 20000, "bins": 30},
    "reconcile": {
        "enabled": True,
        "estimators": ["time", "nodes"],
        "windows": [[0.05, 0.95], [0.2, 0.8]],
        "T_grids": {"odd": [0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9]},
        "bootstrap": 20,
        "top": 4,
    },
    "limits": {"enabled": False},  # config/config.yaml enables them
}


def test_reconciliation_products_rank_every_reading(tmp_path):

    workdir = copy_workflow(tmp_path)
    (workdir / "config/scans/tiny-reconcile.yaml").write_text(yaml.safe_dump(TINY))
    out = workdir / "results/tiny-reconcile"
    # The reconciliation's products only: the run's other products are another rule's test.
    targets = [f"results/tiny-reconcile/{name}" for name in ("reconcile.nc", "figures/reconcile_constants.png")]
    snakemake(workdir, *targets, "--cores", "2", "--config", "scan=tiny-reconcile")
    ds = xr.open_dataset(out / "reconcile.nc")
    # 2 curves x 2 estimators x 2 grids x 2 windows x 2^3 convention choices.
    assert ds.sizes["reading"] == 2 * 2 * 2 * 2 * 8
    count, distance = ds["count"].values, ds["distance"].values
    assert np.all(np.diff(count) <= 0)
    same = np.diff(count) == 0
    assert np.all(np.diff(distance)[same] >= 0)
    assert set(ds["curve"].values) == {"as-written, exact", "as-written, euler-0.1"}
    summary = json.loads((out / "reconcile.json").read_text())
    assert summary["headline"]["n_readings"] == ds.sizes["reading"]
    assert summary["headline"]["best"]["count"] == count[0]
    # Ranked on point estimates; only the reported readings (and those the verdicts name) are bootstrapped.
    reported = len(summary["top"])
    assert reported >= 4 and summary["settings"]["top"] == 4
    names = [" | ".join(str(ds[d].values[i]) for d in mu_matching.READING_DIMENSIONS) for i in range(count.size)]
    named = {v["best"] for v in summary["verdicts"].values()}
    spread = ds["distance_spread"].values
    assert np.isfinite(spread[:reported]).any()
    # Past them, only the next reading may have one: it is bootstrapped to tell whether it ties with the last.
    assert np.isnan([spread[i] for i in range(reported + 1, count.size) if names[i] not in named]).all()
    # Tied readings share the rank of the first of their group; the others rank by position.
    rank, tied = ds["rank"].values, ds["tied"].values.astype(bool)
    position = np.arange(1, count.size + 1)
    assert np.all((rank == position) | tied) and np.all(np.diff(rank) >= 0)
    assert all(rank[i] == position[i] for i in range(reported, count.size))
    assert [t["readings"] for t in summary["ties"]] == [
        [n for n, r in zip(names, rank) if r == group] for group in sorted({r for r, t in zip(rank, tied) if t})
    ]
    assert {c["choice"] for c in summary["choices"]} == {
        "integrator",
        "estimator",
        "T_grid",
        "window",
        "eq1",
        "eq2",
        "navier",
    }
    text = (out / "reconcile.md").read_text()
    assert "## How the ranking is computed" in text and "## Per constant" in text
    assert "## Which choices matter" in text
    # The same report as a page of the HTML report (snakemake --report), its sections as headings.
    page = (out / "reconcile.html").read_text()
    assert page.startswith("<!DOCTYPE html>")
    for section in ("How the ranking is computed", "Per constant", "Which choices matter"):
        assert f"<h2>{section}" in page
    for name in ("reconcile_constants.pdf", "reconcile_constants.png"):
        assert (out / "figures" / name).stat().st_size > 0
