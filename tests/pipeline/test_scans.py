"""Scans: points shared and cached, only what changed reruns, bit-identical reruns, and the summary's checks.

Every test asks Snakemake, by a dry run, what it would run (``jobs_planned``)
or compares the files two runs wrote. The scans are tiny (four T', 2e4
intervals, three replicas), written by the tests into temporary copies of the
workflow.
"""

from __future__ import annotations

import contextlib
import copy
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from runs import built_once, copy_run, copy_sources, copy_workflow, job_counts, jobs_planned, snakemake

from stickslip.model import laws
from stickslip.products.integrity import checksum_path

T_VALUES = [0.2, 0.4, 0.6, 0.8]

#: Two force distributions: the default, and the default cut below at 0.5
#: (yield T' = 0.3725 with P fluctuating).
SCAN_A = {
    "name": "tiny-a",
    "description": "Tiny scan for the tests: two distributions.",
    "grid": {
        "T": T_VALUES,
        "mu": [0.6438],
        "distribution": {
            "mueth": {"family": "mueth"},
            "cut": {"family": "mueth", "truncate": [0.5, None]},
        },
        "fluctuating": ["P"],
        "intervals": [20000],
        "burn_in": [100],
        "replicas": [3],
        "seed": [1],
    },
    "fit": {"bootstrap": 20},
    "trace": {"intervals": 6, "burn_in": 50, "samples_per_interval": 50},
    "forces": {"sample_size": 20000, "bins": 30},
    "summary": {"coulomb_limit": True},
    # A scan is merged onto config/config.yaml, which enables the limits: not wanted here.
    "limits": {"enabled": False},
}

#: The default distribution at two mu; its mu = 0.6438 curve is tiny-a's first.
SCAN_B = copy.deepcopy(SCAN_A) | {"name": "tiny-b", "description": "Tiny mu scan for the tests.", "summary": {}}
SCAN_B["grid"] = SCAN_A["grid"] | {"mu": [0.5, 0.6438], "distribution": {"mueth": {"family": "mueth"}}}

DATASET_A = "results/tiny-a/dataset.nc"
SIMULATION_RULES = {"simulate", "trace", "forces", "aggregate"}
#: One job draws a run's paper figures (figures 1-4, their residuals, the forces); the scan figures have their own.
FIGURE_RULES = {"figures", "figure_constants", "figure_coulomb_limit"}


def write_scan(workdir: Path, config: dict) -> None:
    (workdir / "config/scans" / f"{config['name']}.yaml").write_text(yaml.safe_dump(config, sort_keys=False))


def with_grid(config: dict, **grid) -> dict:
    out = copy.deepcopy(config)
    out["grid"].update(grid)
    return out


def run(workdir: Path, name: str, *targets: str, cores: int = 2) -> None:
    snakemake(workdir, *targets, "--cores", str(cores), "--config", f"scan={name}")


def plan(workdir: Path, name: str, *targets: str) -> dict[str, int]:
    # Targets last, after an option with one value: --quiet and --config would take them as theirs.
    return jobs_planned(workdir, "--config", f"scan={name}", "--cores", "1", *targets)


def points(workdir: Path) -> dict[str, int]:
    """Every stored point, relative path -> modification time (ns)."""
    root = workdir / "results/points"
    return {str(p.relative_to(root)): p.stat().st_mtime_ns for p in root.rglob("*.nc") if not p.name.startswith(".")}


def assert_same_data(path_a: Path, path_b: Path) -> None:
    """Data variables and coordinates bit-identical (attributes hold provenance and may differ)."""
    with xr.open_dataset(path_a) as a, xr.open_dataset(path_b) as b:
        assert set(a.variables) == set(b.variables), path_a.name
        for name in a.variables:
            np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=f"{path_a.name}: {name}")


def _scan_a_simulated(workdir: Path) -> None:
    copy_workflow(workdir)
    write_scan(workdir, SCAN_A)
    write_scan(workdir, SCAN_B)
    run(workdir, "tiny-a", DATASET_A)
    (workdir / "points_after_a.json").write_text(json.dumps(points(workdir)))


def _scan_a(simulated_a: Path, workdir: Path) -> None:
    copy_run(simulated_a, workdir)
    run(workdir, "tiny-a")


def _scan_b_after_a(simulated_a: Path, workdir: Path) -> None:
    copy_run(simulated_a, workdir)
    (workdir / "planned_b.json").write_text(json.dumps(plan(workdir, "tiny-b")))
    run(workdir, "tiny-b", "results/tiny-b/summary.json")


# Three builds rather than one, each a test's setup of its own (no test past
# the suite's time limit): tiny-a's points, then on copies of them tiny-b
# and the rest of tiny-a (tests/conftest.py hands the first test of each out
# early: BUILDS).
@pytest.fixture(scope="session")
def simulated_a(tmp_path_factory):
    """tiny-a's points and the dataset of them (--cores 2): what tiny-b finds done. Read only."""
    return built_once(tmp_path_factory, "scans-a-simulated", _scan_a_simulated)


@pytest.fixture(scope="session")
def scanned(simulated_a, tmp_path_factory):
    """tiny-a run whole (--cores 2): a copy of :func:`simulated_a` run to its end. Read only."""
    return {"workdir": built_once(tmp_path_factory, "scans-a", lambda folder: _scan_a(simulated_a, folder))}


@pytest.fixture(scope="session")
def scanned_b(simulated_a, tmp_path_factory):
    """A copy of :func:`simulated_a` with tiny-b run up to its summary; with what tiny-b planned first. Read only."""
    workdir = built_once(tmp_path_factory, "scans-b", lambda folder: _scan_b_after_a(simulated_a, folder))
    return {
        "workdir": workdir,
        "points_after_a": json.loads((workdir / "points_after_a.json").read_text()),
        "planned_b": json.loads((workdir / "planned_b.json").read_text()),
    }


@pytest.fixture
def scanned_copy(scanned, tmp_path):
    """A copy of the finished tiny-a scan for one test to change."""
    return copy_run(scanned["workdir"], tmp_path / "scans")


def test_a_run_with_nothing_changed_does_nothing(scanned_b):
    # tiny-a's is checked on copies of this run: after a parameter and after code put back as they were.
    assert plan(scanned_b["workdir"], "tiny-b", "results/tiny-b/summary.json") == {}


def test_a_scan_writes_the_paper_products_and_its_summary(scanned):
    results = scanned["workdir"] / "results/tiny-a"
    for name in (
        "dataset.nc",
        "fits.json",
        "comparison.md",
        "summary.md",
        "summary.json",
        "summary.nc",
        "summary.html",
    ):
        assert (results / name).is_file(), name
    for name in (
        "fig2_dynamics",
        "fig3_velocity_temperature",
        "fig4_boundary_conditions",
        "forces",
        "constants_distribution",
        "constants_distribution_variance",
        "coulomb_limit",
    ):
        assert (results / f"figures/{name}.png").read_bytes()[:4] == b"\x89PNG", name
    table = xr.open_dataset(results / "summary.nc")
    assert table["estimate"].dims == ("distribution", "constant")
    assert list(table["distribution"].values) == ["mueth", "cut"]
    fits = json.loads((results / "fits.json").read_text())
    cut = next(c for c in fits["curves"] if c["selection"] == {"distribution": "cut"})
    assert table["estimate"].sel(distribution="cut", constant="c1") == cut["result"]["constants"]["c1"]["estimate"]
    text = (results / "summary.md").read_text()
    for section in (
        "Fitted constants along the scan",
        "How each constant moves along each axis",
        "Yield stress from a cut-off",
        "Coulomb limit",
        "The paper's Navier constant k",
    ):
        assert f"## {section}" in text, section


def test_points_two_scans_share_are_simulated_once(scanned_b):
    # tiny-b's mu = 0.6438 curve is tiny-a's default curve: only mu = 0.5 is new.
    assert scanned_b["planned_b"]["points"] == len(T_VALUES)
    after = points(scanned_b["workdir"])
    assert len(after) == len(scanned_b["points_after_a"]) + len(T_VALUES)
    assert all(after[path] == mtime for path, mtime in scanned_b["points_after_a"].items())


def test_the_summary_checks_the_mu_scaling(scanned_b):
    summary = json.loads((scanned_b["workdir"] / "results/tiny-b/summary.json").read_text())
    scaling = summary["mu_scaling"]
    assert scaling["holds"] and scaling["max_relative_spread"] < 1e-6
    (group,) = scaling["groups"]
    assert group["mu"] == [0.5, 0.6438]
    # Independently of the summary: V'/mu does not depend on mu, with the same forces.
    curves = {
        c["parameters"]["mu"]: c["result"]["constants"]
        for c in json.loads((scanned_b["workdir"] / "results/tiny-b/fits.json").read_text())["curves"]
    }
    # The identity is exact; what is left is the fits' convergence (~1e-9), hence 1e-6.
    for name, power in (("alpha", 0), ("beta", 0), ("c1", 1), ("slip_length", 1), ("c2", "2-beta")):
        ratio = [
            curves[mu][name]["estimate"] / mu ** (2 - curves[mu]["beta"]["estimate"] if power == "2-beta" else power)
            for mu in (0.5, 0.6438)
        ]
        assert ratio[0] == pytest.approx(ratio[1], rel=1e-6), name
        assert group["quantities"][name]["scaled"] == pytest.approx(ratio, rel=1e-9), name
    text = (scanned_b["workdir"] / "results/tiny-b/summary.md").read_text()
    assert "## Scaling with μ and τ" in text and "Scaling holds" in text
    # Along mu the constants that scale move, as predicted: the trend table says so rather than "no".
    assert "moves as μτ predicts (holds)" in text


def test_a_lower_cut_off_gives_the_predicted_yield(scanned):
    summary = json.loads((scanned["workdir"] / "results/tiny-a/summary.json").read_text())
    by_label = {row["label"]: row for row in summary["yield"]}
    cut, default = by_label["distribution=cut"], by_label["distribution=mueth"]
    assert cut["predicted_yield"] == pytest.approx(0.3725, abs=1e-4)
    assert cut["measured_yield"] == 0.2 and cut["first_sliding"] == 0.4 and cut["agrees"]
    assert default["predicted_yield"] == 0 and default["measured_yield"] is None and default["agrees"]
    limits = {c["label"]: c["limit"] for c in summary["coulomb_limit"]}
    assert limits["distribution=mueth"] == pytest.approx(laws.coulomb_limit(0.6438, 0.63882), rel=1e-4)


def test_adding_T_values_simulates_only_them_and_gives_bit_identical_results(scanned, scanned_copy):
    # Here incrementally and on one core; the fixture ran tiny-a at once on two. The copy's run of three
    # T' is the finished run with the points of the fourth gone: its dataset is what the fits and the
    # summary of four are computed from.
    workdir = scanned_copy
    for point in (workdir / "results/points").rglob("T0.4.nc"):
        point.unlink()
        checksum_path(point).unlink()
    target = "results/tiny-a/summary.json"
    write_scan(workdir, with_grid(SCAN_A, T=[0.2, 0.6, 0.8]))
    ran = job_counts(snakemake(workdir, "--quiet", "rules", "--config", "scan=tiny-a", "--cores", "1", DATASET_A))
    assert "points" not in ran and ran["aggregate"] == 1
    write_scan(workdir, SCAN_A)
    # What the run executes is what it planned: the job table it prints before its first job.
    ran = job_counts(snakemake(workdir, "--quiet", "rules", "--config", "scan=tiny-a", "--cores", "1", target))
    # T' = 0.4 for each of the two distributions; neither a force table nor the trace, which no T' changes.
    assert ran["points"] == 2 and "forces" not in ran and "trace" not in ran
    assert ran["aggregate"] == 1 and ran["fit"] == 1 and ran["summary"] == 1

    at_once = scanned["workdir"]
    for name in ("dataset.nc", "fits.nc", "summary.nc"):
        assert_same_data(at_once / "results/tiny-a" / name, workdir / "results/tiny-a" / name)
    for path in (workdir / "results/points").rglob("T0.4.nc"):
        relative = path.relative_to(workdir / "results/points")
        assert_same_data(at_once / "results/points" / relative, path)
    fits = [json.loads((w / "results/tiny-a/fits.json").read_text()) for w in (at_once, workdir)]
    assert [c["result"] for c in fits[0]["curves"]] == [c["result"] for c in fits[1]["curves"]]


@pytest.fixture
def with_sources(scanned_copy):
    """A copy of the finished tiny-a run whose package sources a test may edit."""
    copy_sources(scanned_copy)
    return scanned_copy


@contextlib.contextmanager
def _edit(path: Path):
    """``path`` edited (a comment appended) within the block, as it was afterwards."""
    original = path.read_text()
    path.write_text(original + "\n# an edit\n")
    try:
        yield
    finally:
        path.write_text(original)


def _edited(workdir: Path, module: str) -> dict[str, int]:
    """What tiny-a would rerun after an edit of the package's ``<module>.py`` (restored afterwards)."""
    with _edit(workdir / f"src/stickslip/{module}.py"):
        return plan(workdir, "tiny-a")


def test_a_parameter_or_code_change_reruns_only_what_depends_on_it_and_going_back_nothing(with_sources):
    """What Snakemake reruns after an edit of the scan or of the code, one dry run each.

    Which scripts' code digests an edit of a package module changes is
    decided without Snakemake (tests/unit/test_code_digest.py, for the
    summary's, the integrators' and the distributions' modules too); here
    Snakemake shows what it adds: a changed digest reruns its rule and what
    follows it in the DAG, the points follow their recorded code, a script's
    own edit counts, and nothing reruns once all is back.
    """
    workdir = with_sources
    # The cut-off of one distribution: its points and its force table, not the other curve's.
    distributions = copy.deepcopy(SCAN_A["grid"]["distribution"])
    distributions["cut"]["truncate"] = [0.6, None]
    write_scan(workdir, with_grid(SCAN_A, distribution=distributions))
    planned = plan(workdir, "tiny-a")
    assert planned["points"] == len(T_VALUES) and planned["forces"] == 1
    # The run's figures are one job: figure 1, which depends on neither, is redrawn with the others.
    assert "trace" not in planned and planned["figures"] == 1

    write_scan(workdir, SCAN_A)  # (a T' more, its points only: test_adding_T_values_simulates_only_them_...)

    # The fits' module: the rules whose scripts read it, and those after them (the wall law reads the fits,
    # the scan figures the summary).
    planned = _edited(workdir, "analysis/fitting/least_squares")
    assert set(planned) - {"all"} == {
        "fit",
        "compare",
        "summary",
        "figures",
        "figure_constants",
        "figure_coulomb_limit",
        "wall_law",
    }

    # The figures' module, and a script's own edit (its code digest covers it: the profiles leave Snakemake's
    # "code" trigger off), in one call: the comparison, which draws nothing, is the script's alone.
    with _edit(workdir / "scripts/compare.py"):
        planned = _edited(workdir, "figures/style")
    assert set(planned) - {"all"} == FIGURE_RULES | {"compare"}

    # The compiled kernels: the points and the trace, not the force tables, which never integrate.
    planned = _edited(workdir, "model/dynamics")
    n_points = len(T_VALUES) * len(SCAN_A["grid"]["distribution"])
    assert planned["points"] == n_points and planned["trace"] == 1 and "forces" not in planned
    assert planned["aggregate"] == 1, planned

    # The scan and every file edited above are back as they were, the files now newer than the products:
    # nothing reruns. Reruns follow content; Snakemake's "code" trigger would rerun the comparison here, its
    # script being newer than its outputs.
    assert plan(workdir, "tiny-a") == {}
