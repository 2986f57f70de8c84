"""The report of a run with a hostile description (conftest.hostile_report_run), and an empirical run's records."""

from __future__ import annotations

import json
from html.parser import HTMLParser

import numpy as np
import pytest
import xarray as xr
import yaml
from runs import ATTACK, TINY_REPORT, built_once, copy_run, copy_workflow, jobs_planned, jobs_run, snakemake

from stickslip.forces.distributions import example_samples


class _Elements(HTMLParser):
    """Every start tag with its attributes, and the text of each <script id=...> block."""

    def __init__(self):
        super().__init__()
        self.tags, self.scripts, self._open = [], {}, None

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        if tag == "script":
            self._open = dict(attrs).get("id")
            if self._open:
                self.scripts[self._open] = ""

    def handle_endtag(self, tag):
        if tag == "script":
            self._open = None

    def handle_data(self, data):
        if self._open:
            self.scripts[self._open] += data


def test_a_description_with_markup_stays_text_in_the_report(hostile_report_run):
    assert yaml.safe_load((hostile_report_run / "results/test/config.yaml").read_text())["description"] == ATTACK
    report = hostile_report_run / TINY_REPORT
    elements = _Elements()
    elements.feed(report.read_text())
    assert [attrs for tag, attrs in elements.tags if tag == "img" and "onerror" in attrs] == []
    # The results block is whole: the JavaScript object of every item, through to its end.
    block = elements.scripts["results"].strip()
    assert block.startswith("var results = ") and block.endswith(";")
    results = json.loads(block.removeprefix("var results = ").removesuffix(";"))
    item = results["results/test/config.yaml"]
    assert item["job_properties"]["rule"] == "resolved_config"
    assert "sha256" in item["job_properties"]["params"] and ATTACK not in json.dumps(results)


# -- an empirical run: the table once, its sha256 elsewhere ------------------------------

N_SAMPLES = 200_000  # 2 * 10^4 bins by default: a table of 6 * 10^4 numbers


def _build_empirical_run(workdir):
    copy_workflow(workdir)
    np.save(workdir / "config/data/forces.npy", example_samples(N_SAMPLES, seed=5))
    scan = {
        "description": "An empirical density of many bins.",
        "grid": {
            "T": [0.2, 0.4, 0.6, 0.8],
            "distribution": {"mueth": None, "data": {"family": "empirical", "file": "config/data/forces.npy"}},
            "intervals": [2000],
            "burn_in": [100],
            "replicas": [2],
            "seed": [1],
        },
    }
    (workdir / "config/scans/records.yaml").write_text(yaml.safe_dump(scan, sort_keys=False))
    targets = [f"results/records/{name}" for name in ("dataset.nc", "forces/data.nc", "trace.nc")]
    snakemake(workdir, "--config", "scan=records", "--cores", "1", *targets)


@pytest.fixture(scope="session")
def empirical_run(tmp_path_factory):
    """An empirical run of many bins: read only."""
    return built_once(tmp_path_factory, "empirical-records", _build_empirical_run)


def test_an_empirical_table_is_stored_once_and_records_carry_its_sha256(empirical_run):
    results = empirical_run / "results"
    (table,) = (results / "tables").glob("*.nc")
    with xr.open_dataset(table) as stored:
        bins = stored.sizes["bin"]
        digest = stored.attrs["table_sha256"]
    assert bins == N_SAMPLES // 10 and table.name == f"{digest[:16]}.nc"
    # Stamps (what the rules' params hold) and products: the sha256, never the table.
    stamps = sorted((results / "records/stamps").rglob("*.json"))
    assert len(stamps) >= 5
    for stamp in stamps:
        assert "edges" not in stamp.read_text() and stamp.stat().st_size < 20_000, stamp
    (point,) = {p.parent for p in (results / "points").rglob("T0.2.nc")}
    for product in [*point.glob("*.nc"), results / "records/forces/data.nc", results / "records/trace.nc"]:
        with xr.open_dataset(product) as ds:
            spec = json.loads(ds.attrs["distribution"])
        assert spec["table"] == digest and "edges" not in spec, product
        assert product.stat().st_size < 200_000, product
    with xr.open_dataset(results / "records/dataset.nc") as ds:
        assert list(ds["table_sha256"].values) == [digest] and ds.sizes["table_bin"] == bins
        assert "edges" not in ds.attrs["config"] and json.loads(str(ds["distribution_spec"].values))["table"] == digest


def test_a_lost_table_file_is_written_again_and_reruns_nothing(empirical_run, tmp_path):
    run = copy_run(empirical_run, tmp_path / "run")
    (table,) = (run / "results/tables").glob("*.nc")
    table.unlink()
    targets = [f"results/records/{name}" for name in ("dataset.nc", "forces/data.nc", "trace.nc")]
    assert jobs_planned(run, "--config", "scan=records", "--cores", "1", *targets) == {}
    assert not table.exists()  # a dry run writes nothing
    assert jobs_run(run, *targets, "--config", "scan=records") == {}
    assert table.is_file()
