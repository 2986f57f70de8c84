"""What a user sees of a call and a run: the plan line, the compared's text, the paper's laws in the figures.

In-process: configs go through ``configuration.call_config`` and
``runs_and_reasons`` as ``rules/common.smk`` calls them, the plan line is
``planning.describe``'s, and the figures and compared are drawn from a
small synthetic dataset.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml

from stickslip.analysis.fitting import product as fits_product
from stickslip.model.constants import COMPARED
from stickslip.workflow import planning
from stickslip.workflow.configuration import call_config, runs_and_reasons

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "config"
SCHEMA = CONFIG / "schema.yaml"


def _snakemake_config(*patches):
    """config/config.yaml with ``patches`` merged by Snakemake's own rule (its ``configfile:`` and ``--configfile``)."""
    from snakemake.utils import update_config

    config = yaml.safe_load((CONFIG / "config.yaml").read_text())
    for patch in patches:
        update_config(config, copy.deepcopy(patch))
    return config


def _call(tmp_path, *patches, args=None):
    """The runs and reasons of a call given ``patches`` as --configfile files (and ``args`` as --config)."""
    files = []
    for i, patch in enumerate(patches):
        files.append(tmp_path / f"mine{i}.yaml")
        files[-1].write_text(yaml.safe_dump(patch))
    merged = _snakemake_config(*patches, *([args] if args else []))
    return runs_and_reasons(call_config(merged, files, args), CONFIG, SCHEMA, files)


THREE_T = {"name": "mine", "grid": {"T": [0.3, 0.5, 0.7], "intervals": [20000], "replicas": [4]}}


# ---------------------------------------------------------------------------
# Which runs a call runs, and why
# ---------------------------------------------------------------------------


def test_a_users_configfile_does_not_pull_in_the_papers_reconciliation(tmp_path):
    runs, reasons = _call(tmp_path, THREE_T)
    assert list(runs) == ["mine"]
    assert runs["mine"][0]["compare"]["reconciliation"] is None
    assert len(runs["mine"][1].points()) == 3
    assert reasons == {"mine": f"from --configfile {tmp_path / 'mine0.yaml'}"}


def test_a_users_configfile_that_names_the_reconciliation_gets_it_and_the_plan_says_why(tmp_path):
    runs, reasons = _call(tmp_path, THREE_T | {"compare": {"reconciliation": "reconcile"}})
    assert list(runs) == ["mine", "reconcile"]
    assert reasons["reconcile"] == "named by mine's compare.reconciliation"
    # As a --config value too.
    runs, _ = _call(tmp_path, THREE_T, args={"compare": {"reconciliation": "reconcile"}})
    assert list(runs) == ["mine", "reconcile"]


def test_the_papers_own_run_keeps_its_reconciliation_and_the_plan_line_names_each_run_and_why():
    runs, reasons = runs_and_reasons(_snakemake_config(), CONFIG, SCHEMA)
    assert list(runs) == ["paper", "reconcile"]
    curves = {name: grid.describe_curves() for name, (_, grid) in runs.items()}
    points = [point for _, grid in runs.values() for point in grid.points()]
    line = planning.describe(
        planning.plan(len(points), planning.batches(points, slots=2, batch_seconds=20)), curves, reasons
    )
    assert "; run paper: 1 curve (distribution mueth), from config/config.yaml, the paper's run; " in line
    assert line.endswith(f"; run reconcile: {curves['reconcile']}, named by paper's compare.reconciliation")


def test_a_scan_run_says_its_file():
    _, reasons = runs_and_reasons({"scan": "mu"}, CONFIG, SCHEMA)
    assert reasons == {"mu": "from config/scans/mu.yaml"}


# ---------------------------------------------------------------------------
# The plan's estimate covers every job
# ---------------------------------------------------------------------------


def _tiny_points():
    runs, _ = runs_and_reasons(yaml.safe_load((CONFIG / "test.yaml").read_text()), CONFIG, SCHEMA)
    return runs["test"][1].points()


def test_the_plan_counts_the_jobs_beside_the_simulation():
    # The tiny run's simulation is under a millisecond by the rates, its call about half a minute of CPU.
    points = _tiny_points()
    cut = planning.batches(points, slots=2, batch_seconds=20)
    simulation_only = planning.plan(len(points), cut)
    assert simulation_only.cpu_hours * 3600 < 0.1
    everything = planning.plan(len(points), cut, other_jobs=17)
    expected = 2 * planning.BATCH_START_SECONDS + 17 * planning.OTHER_JOB_SECONDS
    assert everything.total_cpu_hours * 3600 == pytest.approx(simulation_only.cpu_hours * 3600 + expected)
    line = planning.describe(everything)
    assert f"4 to simulate in 2 batches: about {expected:.0f} s of CPU for 19 jobs" in line  # no rule all here
    assert "simulation 0 s, 2 batch starts at 2.5 s, 17 other jobs at 1.7 s" in line
    assert "the largest batch about 3 s (batch 1of2-" in line  # its start included, not "about 0 s"


def test_run_jobs_counts_one_job_per_missing_product_and_all_when_a_point_is_missing(tmp_path):
    products = {
        "aggregate": [tmp_path / "dataset.nc"],
        "resolved_config": [tmp_path / "config.yaml"],
        "figures": [tmp_path / "fig.pdf", tmp_path / "fig.png"],
        "wall_law": [tmp_path / "law.nc", tmp_path / "law.csv"],
    }
    inputs = {"forces mueth": [tmp_path / "forces.nc"], "trace": [tmp_path / "trace.nc"]}
    assert planning.run_jobs(products, inputs) == 4 + 2  # nothing there yet
    for path in [*(p for files in products.values() for p in files), *(p for files in inputs.values() for p in files)]:
        path.write_text("")
    assert planning.run_jobs(products, inputs) == 0
    products["figures"][1].unlink()  # one figure's PNG: its job, not the tables and trace it reads, which are there
    assert planning.run_jobs(products, inputs) == 1
    inputs["trace"][0].unlink()
    assert planning.run_jobs(products, inputs) == 1 + 1
    # A point to simulate: every job that reads the dataset, not the resolved config.
    assert planning.run_jobs(products, inputs, points_missing=True) == 3 + 1
    # --until aggregate: the dataset only; --until simulate: none but the batches.
    assert planning.run_jobs(products, inputs, points_missing=True, until=["aggregate"]) == 1
    assert planning.run_jobs(products, inputs, points_missing=True, until=["simulate"]) == 0


def test_run_jobs_counts_a_job_that_reads_what_a_job_to_run_rewrites(tmp_path):
    # The flows' figures exist, flows.nc does not: the flows job rewrites it, and the figures are drawn again.
    products = {
        "flows": [tmp_path / "flows.nc", tmp_path / "flows.md"],
        "flows_figures": [tmp_path / "flows_profiles.pdf", tmp_path / "flows_profiles.png"],
        "figures": [tmp_path / "fig.pdf"],
    }
    for path in (p for files in products.values() for p in files):
        path.write_text("")
    assert planning.run_jobs(products) == 0
    products["flows_figures"][0].unlink()
    assert planning.run_jobs(products) == 1  # the figures alone: the flows job is not rerun for them
    products["flows"][0].unlink()
    assert planning.run_jobs(products) == 2
    products["flows_figures"][0].write_text("")
    assert planning.run_jobs(products) == 2


def test_the_plan_counts_the_jobs_of_a_fresh_tiny_run_as_snakemakes_table_does(tmp_path, monkeypatch):
    from stickslip.workflow.products import figure_inputs, run_products

    runs, _ = runs_and_reasons(yaml.safe_load((CONFIG / "test.yaml").read_text()), CONFIG, SCHEMA)
    config, grid = runs["test"]
    monkeypatch.chdir(tmp_path)
    other = planning.run_jobs(run_products("test", config, grid), figure_inputs("test", config, grid), True)
    # forces, resolved_config, trace, phases, aggregate, fit, limits, compare, figures, wall_law, flows, flows_figures
    assert other == 12
    fresh = planning.plan(4, planning.batches(grid.points(), slots=2, batch_seconds=20), other, all_job=True)
    assert fresh.jobs == 2 + 12 + 1 and "for 15 jobs" in planning.describe(fresh)
    assert "12 other jobs at 1.7 s, and rule all)" in planning.describe(fresh)
    assert planning.plan(4, [], 0, all_job=True).jobs == 0  # nothing to do: not even rule all


def test_a_call_with_nothing_to_do_says_so():
    line = planning.describe(planning.plan(0, []), {"test": "1 curve (distribution mueth)"})
    assert (
        line == "stickslip: 0 points, all simulated already, nothing else to do; run test: 1 curve (distribution mueth)"
    )


# ---------------------------------------------------------------------------
# comparison.md: every curve, and three plain sentences first
# ---------------------------------------------------------------------------

FIT = {"T_min": 0.05, "T_max": 0.95, "bootstrap": 30, "seed": 0, "mu_s": None, "mu_2": None}


def _two_mu(seed=3, mus=(0.5, 0.6438)):
    """A run along ``mu`` whose curves follow eq1 (c1 = 0.5 at the paper's mu, scaling as mu) and eq2, seeded."""
    import numpy as np
    import xarray as xr

    from stickslip.model import laws
    from stickslip.products.datasets import add_pooled_statistics

    rng = np.random.default_rng(seed)
    T = np.array([0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9])
    R = 6
    mean = np.array([laws.velocity_force_law(T, 0.28, 0.51 * mu / 0.6438) for mu in mus])[:, :, None]
    noisy = mean * (1 + 0.02 * rng.standard_normal((len(mus), T.size, R)))
    ds = xr.Dataset(
        {
            "velocity_mean": (("mu", "T", "replica"), noisy),
            "velocity_square_mean": (("mu", "T", "replica"), noisy**2 + 1.2 * noisy**1.5),
            "sliding_fraction": (("mu", "T", "replica"), np.ones_like(noisy)),
            "distribution_variance": 0.6,
        },
        coords={
            "mu": list(mus),
            "T": T,
            "replica": np.arange(R),
            "distribution": "mueth",
            "distribution_spec": '{"family": "exponential"}',
            "fluctuating": "P",
            "tau": 1.0,
            "intervals": 1000,
            "burn_in": 10,
            "replicas": R,
            "seed": 0,
        },
        attrs={"run": "synthetic"},
    )
    return add_pooled_statistics(ds)


def _compared(tmp_path, ds, reconciliation=None):
    from stickslip import netcdf
    from stickslip.analysis.comparison import paper as comparison
    from stickslip.analysis.fitting import run_fits

    netcdf.write_dataset(fits_product.run_fit_dataset(run_fits.fit_run(ds, FIT), ds), tmp_path / "fits.nc")
    return comparison.compare_with_paper(netcdf.read_dataset(tmp_path / "fits.nc"), ds, reconciliation)


HEADLINE = {
    "run": "reconcile",
    "n_readings": 12,
    "dimensions": "distribution: 2; integrator: 3",
    "best": {"name": "as-written, exact", "count": 4, "mu": 0.71, "distance": 2.5, "mu_ranges": [], "matched": "x"},
    "unexplained": "no reading makes all five constants round to the paper's values at one μ; the best misses β.",
}


def test_the_comparison_of_a_two_mu_run_covers_both_curves_and_says_which_it_details(tmp_path):
    from stickslip.reports import comparison as comparison_report

    compared = _compared(tmp_path, _two_mu())
    assert [curve["label"] for curve in compared["curves"]] == ["mu=0.5", "mu=0.6438"]
    assert [curve["curve"]["mu"] for curve in compared["curves"]] == [0.5, 0.6438]
    for curve in compared["curves"]:
        assert [row["constant"] for row in curve["rows"]] == list(COMPARED)
    # The second curve's c1 is its own fit: it scales with mu.
    c1 = [next(r["estimate"] for r in curve["rows"] if r["constant"] == "c1") for curve in compared["curves"]]
    assert c1[1] / c1[0] == pytest.approx(0.6438 / 0.5, rel=0.05)
    text = comparison_report.comparison_markdown(compared)
    assert "## Every curve" in text
    every = text[text.index("## Every curve") :]
    assert "| mu=0.5 |" in every and "| mu=0.6438 |" in every
    assert "detail the first in the grid's order (mu=0.5)" in text


def test_the_comparison_opens_with_what_reproduces_what_does_not_and_the_best_explanation(tmp_path):
    from stickslip.reports import comparison as comparison_report

    compared = _compared(tmp_path, _two_mu())
    text = comparison_report.comparison_markdown(compared)
    opening = text.split("\n\n")[1]  # the paragraph after the title, before any table
    sentences = comparison_report.comparison_overview(compared)
    assert opening == " ".join(sentences)
    reproduces, differs, explanation, inside = sentences
    rows = {r["constant"]: r for r in compared["rows"] if r["primary"]}
    # Each constant is placed by its own deviation, computed, in per cent and SE.
    for name, row in rows.items():
        assert row["relative_deviation"] == pytest.approx((row["estimate"] - row["paper"]) / row["paper"])
        assert row["deviation_in_se"] == pytest.approx((row["estimate"] - row["paper"]) / row["se"])
        placed = f"{row['symbol']}{' (the paper' if name == 'slip_length' else ''}"
        where = reproduces if (row["close"] or row["paper_inside_ci"]) else differs
        assert f"{placed}" in where and comparison_report.percent(row["relative_deviation"]) in where
        assert row["close"] == (abs(row["estimate"] / row["paper"] - 1) <= comparison_report.CLOSE)
    assert reproduces.startswith("What reproduces on the curve mu=0.5, detailed below: ")
    assert differs.startswith("What does not: ")
    # c1 is 0.51 at the paper's mu only: the first curve (mu = 0.5) misses it by more than a tenth.
    c1 = rows["c1"]
    assert not c1["paper_inside_ci"] and not c1["close"]
    assert (
        f"c1 {comparison_report.percent(c1['relative_deviation'])} ({comparison_report.number(c1['estimate'], 4)} ± "
        in differs
    )
    assert "c1 on mu=0.6438 only" in inside and "on every one of this run's 2 curves" in inside
    assert explanation.startswith("Best explanation found: μ, which the paper does not state")
    assert f"c1 at μ = {comparison_report.number(c1['mu_matching_paper'], 3)}" in explanation
    assert text.index(explanation) < text.index("| constant |")


def test_the_best_explanation_is_the_reconciliation_in_words_when_the_run_names_one(tmp_path):
    from stickslip.reports import comparison as comparison_report

    words = "the force density as printed, not rescaled to unit mean; the motion integrated exactly, event by event"
    headline = HEADLINE | {"best": HEADLINE["best"] | {"words": words}}
    compared = _compared(tmp_path, _two_mu(mus=(0.6438,)).isel(mu=0), headline)
    sentences = comparison_report.comparison_overview(compared)
    assert len(sentences) == 3  # one curve: no curve-by-curve sentence
    reproduces, _, explanation = sentences
    assert "detailed below" not in reproduces
    assert explanation == (
        f"Best explanation found: μ = 0.71, which the paper does not state, with {words} (the best reading of the "
        "reconciliation run `reconcile`, **as-written, exact**): 4 of the five constants then round to the paper's "
        "values; unexplained: " + HEADLINE["unexplained"]
    )
    text = comparison_report.comparison_markdown(compared)
    assert "## Every curve" not in text  # one curve: the table above is all of it
    assert text.index(explanation) < text.index("| constant |")


def test_the_comparison_says_what_k_means_beside_it(tmp_path):
    from stickslip.model import laws
    from stickslip.reports import comparison as comparison_report

    compared = _compared(tmp_path, _two_mu(mus=(0.6438,)).isel(mu=0))
    free = compared["navier"]["navier-free-yield"]
    assert compared["navier"]["I0"] == laws.JOP_I0
    # lambda/d = k/(I0 sqrt(pi/6)), <P> = sigma_n d^2: 4.95 k for glass beads
    assert free["lambda_over_d"] == pytest.approx(free["k"] / (laws.JOP_I0 * math.sqrt(math.pi / 6)), rel=1e-12)
    assert free["subgrid_min"] <= free["k"] <= free["subgrid_max"] or free["subgrid_min"] > 0
    text = comparison_report.comparison_markdown(compared)
    paragraph = comparison_report.navier_paragraph(compared["navier"])
    assert paragraph in text and text.index(paragraph) < text.index("## Every convention")
    assert f"λ/d = k/(I0 √(π/6)) = {comparison_report.number(free['lambda_over_d'], 4)}" in paragraph
    assert f"χ²/dof = {comparison_report.magnitude(free['chi2_dof'])}" in paragraph
    assert f"{compared['navier']['n_subgrids']} sub-grids" in paragraph
    assert ("it is multimodal" in paragraph) == free["multimodal"]


# ---------------------------------------------------------------------------
# Figures 3 and 4: the paper's laws beside ours
# ---------------------------------------------------------------------------


def _plot_curves(tmp_path):
    from stickslip import netcdf
    from stickslip.analysis.comparison import paper as comparison
    from stickslip.analysis.fitting import run_fits

    ds = _two_mu()
    netcdf.write_dataset(fits_product.run_fit_dataset(run_fits.fit_run(ds, FIT), ds), tmp_path / "fits.nc")
    return comparison.curve_plot_data(ds, netcdf.read_dataset(tmp_path / "fits.nc"))


def _paper_lines(ax):
    return [line for line in ax.get_lines() if line.get_gid() == "paper"]


def _legend(fig):
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
    return [t.get_text() for legend in legends for t in legend.get_texts()]


def test_figure_3_draws_the_papers_eq1_and_eq2_beside_our_fits(tmp_path):
    import numpy as np

    from stickslip.figures import slip
    from stickslip.model import laws
    from stickslip.model.constants import CONSTANTS

    published = {name: CONSTANTS[name].paper for name in ("alpha", "c1", "c2", "beta")}
    assert published == {"alpha": 0.28, "c1": 0.51, "c2": 1.8, "beta": 1.5}
    fig = slip.figure_velocity_temperature(_plot_curves(tmp_path))
    top, bottom = fig.axes
    ((eq1,),) = [_paper_lines(top)]
    np.testing.assert_allclose(eq1.get_ydata(), laws.velocity_force_law(eq1.get_xdata(), 0.28, 0.51))
    ((eq2,),) = [_paper_lines(bottom)]
    np.testing.assert_allclose(eq2.get_ydata(), laws.temperature_law(eq2.get_xdata(), 1.8, 1.5))
    for line in (eq1, eq2):  # grey and dashed: not a curve of ours
        assert line.get_color() == "0.55" and line.get_linestyle() == "--"
    # "Paper" says what it is: the paper's fitted laws at the constants it prints (its data are not published).
    assert any(
        text.startswith(f"{slip.PAPER_LAWS_LABEL}, eqs. (1) and (2):") and "0.28" in text for text in _legend(fig)
    )
    assert not _paper_lines(slip.figure_velocity_temperature(_plot_curves(tmp_path), paper_laws=False).axes[0])


def test_figure_4_draws_the_papers_eq1_and_modified_navier_at_the_runs_mu(tmp_path):
    import numpy as np

    from stickslip.figures import slip
    from stickslip.model import laws

    curve = _plot_curves(tmp_path)[1]
    mu_s_ratio = laws.JOP_MU_S / curve["parameters"]["mu"]
    fig = slip.figure_boundary_conditions(curve, mu_s_ratio=mu_s_ratio, mu_2_ratio=1.0, slip_length=0.3, T_yield=0.1)
    (ax,) = fig.axes
    lines = {line.get_label(): line for line in _paper_lines(ax)}
    assert len(lines) == 2
    eq1 = next(line for label, line in lines.items() if label.startswith(f"{slip.PAPER_LAWS_LABEL}:\neq. (1)"))
    np.testing.assert_allclose(eq1.get_ydata(), laws.velocity_force_law(eq1.get_xdata(), 0.28, 0.51))
    navier = next(line for label, line in lines.items() if label.startswith("paper's modified Navier"))
    expected = laws.velocity_navier_modified(navier.get_xdata(), 0.2, mu_s_ratio)
    np.testing.assert_allclose(navier.get_ydata(), np.where(np.isfinite(expected), expected, np.nan))
    assert all(line.get_color() == "0.55" for line in lines.values())
    assert sum(text.startswith("paper's ") for text in _legend(fig)) == 2


# ---------------------------------------------------------------------------
# The console: per-job lines out, errors in, a few progress lines with the time left
# ---------------------------------------------------------------------------


class _Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def _record(event=None, msg="", **extra):
    import logging

    return logging.makeLogRecord({"msg": msg, "event": event, **extra})


def test_the_console_drops_the_per_job_lines_and_keeps_errors_and_other_messages():
    from snakemake_interface_logger_plugins.common import LogEvent

    from stickslip.workflow.console import ConsoleFilter

    console = ConsoleFilter(_Clock())
    for event in (LogEvent.JOB_INFO, LogEvent.JOB_STARTED, LogEvent.JOB_FINISHED, LogEvent.SHELLCMD):
        assert not console.filter(_record(event, "x"))
    assert not console.filter(_record(None, "Select jobs to execute..."))
    for event in (LogEvent.JOB_ERROR, LogEvent.GROUP_ERROR, LogEvent.ERROR, LogEvent.RUN_INFO):
        assert console.filter(_record(event, "x"))
    assert console.filter(_record(None, "stickslip: 4 points, 4 to simulate: ..."))


def test_the_console_shows_progress_about_every_tenth_with_the_time_left():
    import logging

    from snakemake_interface_logger_plugins.common import LogEvent

    from stickslip.workflow.console import ConsoleFilter, ConsoleFormatter

    clock = _Clock()
    console = ConsoleFilter(clock)
    formatter = ConsoleFormatter(logging.Formatter(), console)
    shown = []
    for done in range(1, 101):
        clock.now += 1.0  # a job a second
        record = _record(LogEvent.PROGRESS, None, done=done, total=100)
        if console.filter(record):
            shown.append(formatter.format(record))
    # At least a tenth more and 5 s since the last line: every 10th job here, and the last.
    assert len(shown) == 10
    assert shown[0] == "stickslip: 10 of 100 jobs done (10 %) in 10 s, about 90 s left"
    assert shown[4] == "stickslip: 50 of 100 jobs done (50 %) in 50 s, about 50 s left"
    assert shown[-1] == "stickslip: 100 of 100 jobs done (100 %) in 100 s"
    # Other records keep Snakemake's format.
    assert formatter.format(_record(None, "Building DAG of jobs...")) == "Building DAG of jobs..."


def test_the_console_goes_on_snakemakes_console_handler_only():
    import logging

    from stickslip.workflow import console

    logger = logging.getLogger("stickslip-test-console")
    stream, other = logging.StreamHandler(), logging.StreamHandler()
    stream.name, other.name = "DefaultStreamHandler", "DefaultLogFileHandler"
    for handler in (stream, other):
        handler.setFormatter(logging.Formatter())
        logger.addHandler(handler)
    try:
        assert console.install(logger)
        assert isinstance(stream.formatter, console.ConsoleFormatter)
        assert any(isinstance(f, console.ConsoleFilter) for f in stream.filters)
        assert not other.filters and not isinstance(other.formatter, console.ConsoleFormatter)
    finally:
        for handler in (stream, other):
            logger.removeHandler(handler)
    assert not console.install(logging.getLogger("stickslip-test-no-handler"))
