"""The whole pipeline on a tiny config, bad configs, and an interrupted run."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr
import yaml
from bad_configs import BAD_CONFIGS_THROUGH_SNAKEMAKE
from runs import REPO, TINY_REPORT, built_once, copy_workflow, job_counts, snakemake

from stickslip.products.integrity import checksum_path

FIGURES = ["fig1_schematic", "fig2_dynamics", "fig3_velocity_temperature", "fig4_boundary_conditions", "forces"]


def test_datasets_are_self_describing(tiny_run):
    ds = xr.open_dataset(tiny_run / "results/test/dataset.nc")
    assert ds["velocity_mean"].dims == ("T", "replica")
    assert ds.sizes == {"T": 4, "replica": 4}
    np.testing.assert_array_equal(ds["T"].values, [0.2, 0.4, 0.6, 0.8])
    for name, var in ds.variables.items():
        if var.dtype.kind in "fiu":
            assert var.attrs.get("units") == "1", name
        assert "long_name" in var.attrs, name
    for key in (
        "stickslip_version",
        "git_commit",
        "git_dirty",
        "numpy_version",
        "snakemake_version",
        "config",
        "seed_derivation",
    ):
        assert ds.attrs.get(key), key
    assert json.loads(ds.attrs["config"])["grid"]["seed"] == [1]
    assert float(ds["mu"]) == 0.6438 and int(ds["seed"]) == 1
    assert np.all(np.diff(ds["velocity_mean_pooled"].values) > 0)

    point = next((tiny_run / "results/points").rglob("T0.4.nc"))
    with xr.open_dataset(point) as p:
        np.testing.assert_array_equal(p["velocity_mean"].values[0], ds["velocity_mean"].sel(T=0.4).values)

    trace = xr.open_dataset(tiny_run / "results/test/trace.nc")
    assert trace["velocity"].dims == ("t",) and trace.attrs["T"] == 0.5
    forces = xr.open_dataset(tiny_run / "results/test/forces/mueth.nc")
    assert abs(forces.attrs["mean"] - 1) < 1e-10 and forces["pdf"].attrs["units"] == "1"


def test_fits_are_finite_and_compared_with_the_paper(tiny_run):
    fits = json.loads((tiny_run / "results/test/fits.json").read_text())
    constants = fits["curves"][0]["result"]["constants"]
    for name in ("alpha", "beta", "c1", "c2", "slip_length"):
        entry = constants[name]
        assert np.isfinite(entry["estimate"]) and entry["ci_low"] <= entry["estimate"] <= entry["ci_high"], name
    table = xr.open_dataset(tiny_run / "results/test/fits.nc")
    assert set(table["constant"].values) >= {"alpha", "beta", "c1", "c2", "slip_length"}
    comparison = json.loads((tiny_run / "results/test/comparison.json").read_text())
    primary = {r["constant"]: r for r in comparison["rows"] if r["primary"]}
    assert primary["alpha"]["paper"] == 0.28 and np.isfinite(primary["c1"]["mu_matching_paper"])
    text = (tiny_run / "results/test/comparison.md").read_text()
    assert "| α | 0.28 |" in text and "velocity-weighted" in text
    assert text.split("\n\n")[1].startswith("What reproduces") and "λ/d = k/(I0 √(π/6)) = " in text
    k = float(table["estimate"].sel(constant="slip_length", convention="navier-free-yield"))
    assert float(table["lambda_over_d"].sel(convention="navier-free-yield")) == pytest.approx(
        k / (float(table["I0"]) * math.sqrt(math.pi / 6))
    )


def test_every_figure_exists_as_pdf_and_png(tiny_run):
    for name in FIGURES:
        pdf = tiny_run / f"results/test/figures/{name}.pdf"
        png = tiny_run / f"results/test/figures/{name}.png"
        assert pdf.read_bytes()[:4] == b"%PDF", name
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name


def test_every_job_leaves_its_log_and_its_benchmark(tiny_run):
    # Each rule's log and benchmark share a path below results/logs/ and
    # results/benchmarks/, so that the CPU of every job of a run can be summed.
    logs = sorted((tiny_run / "results/logs").rglob("*.log"))
    # The run's jobs other than its points: one draws all seven paper figures.
    ran = {"trace", "aggregate", "fit", "compare", "wall_law", "summary", "limits", "figures"}
    assert ran <= {log.stem for log in logs}
    assert len(list((tiny_run / "results/logs/batches").glob("*.log"))) == 2  # the 4 points in 2 batches
    for log in logs:
        benchmark = tiny_run / "results/benchmarks" / log.relative_to(tiny_run / "results/logs").with_suffix(".tsv")
        header, row = benchmark.read_text().splitlines()[:2]
        assert float(dict(zip(header.split("\t"), row.split("\t")))["cpu_time"]) >= 0, benchmark


def test_report_and_a_second_run_with_nothing_to_do(tiny_run):
    # The plan line opens every call, a dry run's too, and says there is nothing to simulate.
    again = snakemake(tiny_run, "-n", "--quiet", "rules", "--configfile=config/test.yaml")
    assert job_counts(again) == {}
    assert "stickslip: 4 points, all simulated already" in again.stderr
    report = (tiny_run / TINY_REPORT).read_text(errors="replace")
    for name in ("fig3_velocity_temperature.png", "fig3_velocity_temperature.pdf", "comparison.html", "config.yaml"):
        assert name in report
    # The workflow description (report/workflow.rst) opens the report.
    assert "event-driven, no time step" in report
    resolved = yaml.safe_load((tiny_run / "results/test/config.yaml").read_text())
    assert resolved["grid"]["integrator"] == ["exact"] and resolved["fit"]["estimator"] == "time"


def _bad(tmp_path, edit):
    workdir = copy_workflow(tmp_path)
    config = yaml.safe_load((workdir / "config/test.yaml").read_text())
    edit(config)
    (workdir / "config/bad.yaml").write_text(yaml.safe_dump(config))
    result = snakemake(workdir, "-n", "--configfile", "config/bad.yaml", check=False)
    assert result.returncode != 0
    assert not (workdir / "results").exists()
    return result.stdout + result.stderr


@pytest.mark.parametrize("edit, expected", BAD_CONFIGS_THROUGH_SNAKEMAKE)
def test_bad_config_stops_before_any_job_and_names_the_key(tmp_path, edit, expected):
    assert expected in _bad(tmp_path, edit)


def test_unknown_scan_is_named(tmp_path):
    workdir = copy_workflow(tmp_path)
    result = snakemake(workdir, "-n", "--config", "scan=nonesuch", check=False)
    assert result.returncode != 0 and "scan = 'nonesuch'" in result.stderr + result.stdout


#: A run whose points are long enough against the interrupting test's polling that it sees the first
#: points of a batch finished while others are under way: two batches on two cores, each with points
#: of two curves (a batch simulates a curve's points together, and writes them together).
SLOW = {"intervals": [1_500_000], "T": [0.2, 0.5, 0.8], "mu": [0.5, 0.6, 0.7, 0.8]}
SLOW_POINTS = len(SLOW["T"]) * len(SLOW["mu"])
SLOW_DATASET = "results/test/dataset.nc"
# One value for --configfile, which takes several and would swallow the target after it.
SLOW_ARGS = ("--cores", "2", "--configfile=config/slow.yaml", SLOW_DATASET)


def _slow_workflow(workdir):
    config = yaml.safe_load((REPO / "config/test.yaml").read_text())
    config["grid"].update(SLOW)
    copy_workflow(workdir)
    (workdir / "config/slow.yaml").write_text(yaml.safe_dump(config))
    return workdir


@pytest.fixture(scope="session")
def slow_run(tmp_path_factory):
    """The slow run, finished without interruption: read only."""
    return built_once(tmp_path_factory, "slow", lambda workdir: snakemake(_slow_workflow(workdir), *SLOW_ARGS))


def _finished_points(workdir):
    """The points written to the end: the file and then its checksum file, the mark of a finished point."""
    points = (workdir / "results/points").rglob("T*.nc")
    return [path for path in points if not path.name.startswith(".") and checksum_path(path).exists()]


def _interrupted_run(workdir, signal_):
    """The slow run in ``workdir``, sent ``signal_`` once its first point is written; its exit status."""
    process = subprocess.Popen(
        [sys.executable, "-m", "snakemake", *SLOW_ARGS],
        cwd=_slow_workflow(workdir),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.monotonic() + 120
    while not _finished_points(workdir):
        assert time.monotonic() < deadline and process.poll() is None, "no point was ever written"
        time.sleep(0.05)
    # The first curve of a batch is written; its second is under way.
    os.killpg(process.pid, signal_)
    return process.wait(timeout=60)


@pytest.mark.parametrize("signal_", [signal.SIGINT, signal.SIGKILL], ids=["SIGINT", "SIGKILL"])
def test_a_run_interrupted_mid_batch_resumes_bit_identical_and_leaves_no_half_written_file(slow_run, tmp_path, signal_):
    target, args = SLOW_DATASET, SLOW_ARGS
    # Snakemake's console handler drops a KeyboardInterrupt that arrives while it writes a line
    # (snakemake.logging), and the run then goes on to the end, exit status 0: such a run was
    # never interrupted, so the interruption is tried again on a fresh copy.
    for attempt in range(3):
        killed = tmp_path / f"killed-{attempt}"
        returncode = _interrupted_run(killed, signal_)
        if not (signal_ == signal.SIGINT and returncode == 0):
            break
    assert returncode != 0 and not (killed / target).exists()
    written = _finished_points(killed)
    assert 1 <= len(written) < SLOW_POINTS
    for path in (killed / "results").rglob("*.nc"):
        if not path.name.startswith("."):  # a finished file must open
            xr.open_dataset(path).close()
    if signal_ == signal.SIGINT:  # what was under way is cleaned away
        assert not [path for path in (killed / "results").rglob(".*") if path.is_file()]

    # A killed Snakemake leaves its lock behind; --unlock is the documented way on.
    if signal_ == signal.SIGKILL:
        snakemake(killed, "--unlock", "--configfile", "config/slow.yaml")
    # The rerun simulates only the points the interrupted batches did not finish (what it executes
    # is what it planned: the job table it prints before its first job).
    assert job_counts(snakemake(killed, "--quiet", "rules", *args))["points"] == SLOW_POINTS - len(written)
    with xr.open_dataset(slow_run / target) as a, xr.open_dataset(killed / target) as b:
        for name in a.data_vars:
            np.testing.assert_array_equal(a[name].values, b[name].values)


def test_the_readme_image_step_copies_what_the_pipeline_draws(tiny_run, tmp_path):
    # scripts/readme_image.py on the tiny run: the record's numbers, redrawn,
    # give the run's PNG byte for byte, so a record made from the paper run
    # describes the paper run's figure 3 (tests/unit/test_readme_image.py).
    from stickslip.figures import readme, style

    image, kept = readme.write_readme_image(tiny_run / "results/test", tmp_path / "static")
    record = json.loads(kept.read_text())
    _, png = style.save_figure(readme.draw(record["inputs"]), tmp_path / "redrawn")
    assert png.read_bytes() == (tiny_run / "results/test/figures/fig3_velocity_temperature.png").read_bytes()
    assert image.read_bytes().startswith(b"\x89PNG")
    assert readme.content_digest(readme.draw(record["inputs"])) == record["content_sha256"]
    assert [curve["T"] for curve in record["inputs"]["curves"]] == [[0.2, 0.4, 0.6, 0.8]]
