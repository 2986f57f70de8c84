"""Config and CLI input that used to give silently wrong results or fail late: each is refused by name.

In-process: configs go through ``configuration.check_run``/``check_runs``
(what the Snakefile calls before any job), the CLI through ``cli.main``, and
simulations are tiny. tests/pipeline/test_robust_config_pipeline.py has the few cases
that need Snakemake itself.
"""

from __future__ import annotations

import copy
import dataclasses
import re

import numpy as np
import pytest
import yaml
from runs import REPO

from stickslip import cli
from stickslip.analysis.fitting import run_fits
from stickslip.products.datasets import combine_points
from stickslip.simulation import parameters, replicas
from stickslip.simulation.grid import LABEL_PATTERN
from stickslip.simulation.parameters import MIN_MU, MIN_TAU
from stickslip.simulation.replicas import simulate
from stickslip.workflow.configuration import ConfigError, call_config, check_run, check_runs

SCHEMA = REPO / "config/schema.yaml"
TEST_CONFIG = yaml.safe_load((REPO / "config/test.yaml").read_text())


def _config(**grid):
    """config/test.yaml with ``grid`` keys replaced."""
    config = copy.deepcopy(TEST_CONFIG)
    config["grid"].update(grid)
    return config


def _checked(config):
    return check_run(config, SCHEMA, "bad.yaml")


# ---------------------------------------------------------------------------
# mu and tau: lower bounds, and no NaN result passed on as one
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "axis, value, message",
    [
        ("mu", 1e-300, "grid.mu.0 = 1e-300: 1e-300 is less than the minimum of 1e-06"),
        ("tau", 1e-300, "grid.tau.0 = 1e-300: 1e-300 is less than the minimum of 1e-06"),
        ("tau", 1e-160, "grid.tau.0 = 1e-160: 1e-160 is less than the minimum of 1e-06"),
        ("mu", 0.0, "grid.mu.0 = 0.0: 0.0 is less than the minimum of 1e-06"),
    ],
)
def test_mu_and_tau_below_their_bounds_are_refused_by_key(axis, value, message):
    with pytest.raises(ConfigError) as error:
        _checked(_config(**{axis: [value]}))
    assert f"bad.yaml: {message}" in str(error.value)


def test_the_lower_bounds_themselves_are_accepted_and_the_schema_repeats_the_packages():
    grid = _checked(_config(mu=[MIN_MU, 0.6], tau=[MIN_TAU, 1.0]))
    assert grid.axes["mu"] == [MIN_MU, 0.6] and grid.axes["tau"] == [MIN_TAU, 1.0]
    schema = yaml.safe_load(SCHEMA.read_text())["properties"]["grid"]["properties"]
    assert schema["mu"]["items"]["minimum"] == MIN_MU
    assert schema["tau"]["items"]["minimum"] == MIN_TAU


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--mu", "1e-300"], "mu = 1e-300: the friction coefficient must be at least 1e-06"),
        (["--tau", "1e-160"], "tau = 1e-160: the rearrangement time must be at least 1e-06"),
    ],
)
def test_the_cli_refuses_mu_and_tau_below_their_bounds(argv, message, capsys):
    with pytest.raises(SystemExit) as exit_:  # a bad value, as bad syntax: argparse's status
        cli.main(["simulate", "0.5", "--intervals", "10", "--replicas", "2", *argv])
    assert exit_.value.code == 2
    captured = capsys.readouterr()
    assert message in captured.err and captured.out == ""


def test_results_still_scale_exactly_at_the_lower_bounds():
    # In units of tau and mu tau the motion is the same: <V'> scales as mu tau,
    # theta' as (mu tau)^2, the sliding fraction not at all. Below the bounds
    # by many decades this breaks (underflow); at them it must hold.
    kw = dict(intervals=2000, burn_in=50, replicas=2, seed=3)
    T = [0.2, 0.5, 0.8]
    reference = simulate(T, mu=1.0, tau=1.0, **kw)
    for mu, tau in [(MIN_MU, 1.0), (1.0, MIN_TAU), (MIN_MU, MIN_TAU)]:
        ds = simulate(T, mu=mu, tau=tau, **kw)
        scale = mu * tau
        np.testing.assert_allclose(ds.velocity_mean / scale, reference.velocity_mean, rtol=1e-10)
        np.testing.assert_allclose(ds.temperature / scale**2, reference.temperature, rtol=1e-10)
        np.testing.assert_allclose(ds.sliding_fraction, reference.sliding_fraction, rtol=1e-10)


def test_statistics_that_come_out_nan_are_an_error_not_a_result(monkeypatch):
    # Lift the bound to reach the underflow it guards against: <V'> = 0, theta' NaN.
    monkeypatch.setattr(parameters, "MIN_TAU", 0.0)
    with pytest.raises(ValueError, match=r"came out NaN or infinite at T' = \[0\.5\] \(mu = 0\.6, tau = 1e-300"):
        simulate([0.5], mu=0.6, tau=1e-300, intervals=100, burn_in=0, replicas=2, seed=0)


def _run_dataset(config):
    """The run dataset of ``config`` (tiny), simulated in-process."""
    grid = _checked(config)
    points = []
    for point in grid.points():
        label = next(k for k, v in grid.distribution_ids.items() if v == point.distribution)
        points.append(
            simulate(
                [point.T],
                mu=point.mu,
                distribution=grid.distributions[label],
                intervals=point.intervals,
                burn_in=point.burn_in,
                replicas=point.replicas,
                seed=point.seed,
                tau=point.tau,
                stream=point.stream,
            )
        )
    return combine_points(points, grid, config)


def test_a_fit_without_a_usable_point_fails_naming_the_run_the_curve_and_the_reason():
    # P' in [0.9, 1.1] (unit mean), above every T': the particle never slides, <V'> = 0 at every T'.
    stuck = {"family": "uniform", "low": 0.9, "high": 1.1}
    config = _config(
        T=[0.2, 0.4, 0.6],
        distribution={"mueth": TEST_CONFIG["grid"]["distribution"]["mueth"], "stuck": stuck},
        intervals=[500],
        replicas=[2],
    )
    ds = _run_dataset(config)
    assert float(ds.velocity_mean.sel(distribution="stuck").max()) == 0.0
    with pytest.raises(ValueError) as error:
        run_fits.fit_run(ds, config["fit"] | {"T_min": 0.05, "T_max": 0.95, "bootstrap": 20, "seed": 0})
    assert str(error.value) == (
        "run 'test', curve distribution=stuck: no T' can enter the fits: of its 3 T' in fit.T_min/T_max = "
        "[0.05, 0.95] (time estimator), 3 have <V'> = 0 (the particle never slides there)"
    )


# ---------------------------------------------------------------------------
# Distribution labels: the Snakefile's wildcard pattern, checked by the schema
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("label", ["<script>alert(1)</script>", "a|b c", "x/y", ""])
def test_a_label_that_is_no_wildcard_value_is_refused_naming_the_key(label):
    config = _config(distribution={label: {"family": "gamma", "k": 3}})
    with pytest.raises(ConfigError) as error:
        _checked(config)
    assert str(error.value).startswith(f"bad.yaml: grid.distribution: key {label!r}: {label!r} does not match")


def test_labels_have_one_pattern_the_schemas_and_the_snakefiles():
    schema = yaml.safe_load(SCHEMA.read_text())["properties"]["grid"]["properties"]["distribution"]
    assert schema["propertyNames"]["pattern"] == f"^{LABEL_PATTERN}$"
    assert "label=LABEL_PATTERN," in (REPO / "Snakefile").read_text()
    # Every shipped run's labels pass.
    runs = check_runs({"scan": "all"}, REPO / "config", SCHEMA)
    labels = {label for _, grid in runs.values() for label in grid.distributions}
    assert {"mueth", "unit-mean", "as-written", "lower-0.2", "empirical"} <= labels


# ---------------------------------------------------------------------------
# --configfile merges as a scan does; the plan names each run's curves
# ---------------------------------------------------------------------------


def _as_snakemake_merges(*patches):
    """config/config.yaml with ``patches`` merged by Snakemake's own rule (its ``configfile:`` and ``--configfile``)."""
    from snakemake.utils import update_config

    config = yaml.safe_load((REPO / "config/config.yaml").read_text())
    for patch in patches:
        update_config(config, copy.deepcopy(patch))
    return config


def _files(tmp_path, *patches):
    paths = []
    for i, patch in enumerate(patches):
        paths.append(tmp_path / f"file{i}.yaml")
        paths[-1].write_text(yaml.safe_dump(patch))
    return paths


MINE = {"name": "mine", "compare": {"reconciliation": None}, "grid": {"T": [0.2, 0.4, 0.6, 0.8]}}
GAMMA = {"family": "gamma", "k": 3.0}


def test_a_null_in_a_configfile_removes_the_inherited_distribution(tmp_path):
    patch = MINE | {"grid": MINE["grid"] | {"distribution": {"mueth": None, "gamma": GAMMA}}}
    merged = _as_snakemake_merges(patch)
    with pytest.raises(ConfigError, match=re.escape("grid.distribution.mueth = None: None is not of type 'object'")):
        check_runs(copy.deepcopy(merged), REPO / "config", SCHEMA)  # Snakemake's merge alone
    runs = check_runs(call_config(merged, _files(tmp_path, patch)), REPO / "config", SCHEMA)
    config, grid = runs["mine"]
    assert list(runs) == ["mine"] and list(grid.distributions) == ["gamma"] and len(grid.points()) == 4
    assert config["grid"]["distribution"] == {"gamma": GAMMA}
    assert config["compare"]["reconciliation"] is None  # a null whose default is null reads the same


def test_a_configfile_spec_replaces_its_labels_whole_and_later_files_and_config_win(tmp_path):
    first = MINE | {"grid": MINE["grid"] | {"distribution": {"mueth": GAMMA}}, "fit": {"bootstrap": 30}}
    second = {"grid": {"distribution": {"mueth": None, "other": {"family": "exponential"}}}, "max_cpu_hours": None}
    args = {"fit": {"bootstrap": 40}}
    merged = _as_snakemake_merges(first, second, args)
    result = call_config(merged, _files(tmp_path, first, second), args)
    assert result["grid"]["distribution"] == {"other": {"family": "exponential"}}
    assert result["fit"]["bootstrap"] == 40 and "max_cpu_hours" not in result
    # Snakemake's merge had mixed gamma's k into mueth's parameters.
    assert call_config(_as_snakemake_merges(first), _files(tmp_path, first))["grid"]["distribution"] == {"mueth": GAMMA}
    assert _as_snakemake_merges(first)["grid"]["distribution"]["mueth"] == {
        "family": "gamma",
        "a": 3.0,
        "b": 0.75,
        "beta": 1.5,
        "k": 3.0,
    }


def test_the_tiny_run_resolves_as_before():
    # Its one null (compare.reconciliation) has the default null: the same run, parameters and all.
    merged = _as_snakemake_merges(yaml.safe_load((REPO / "config/test.yaml").read_text()))
    before = check_runs(copy.deepcopy(merged), REPO / "config", SCHEMA)
    after = check_runs(call_config(merged, [REPO / "config/test.yaml"]), REPO / "config", SCHEMA)
    assert list(after) == list(before) == ["test"]
    assert repr(after["test"][0]) == repr(before["test"][0])
    assert call_config(merged) == merged


def test_the_plan_names_each_runs_curves():
    from stickslip.workflow.planning import batches, describe, plan

    patch = MINE | {"grid": MINE["grid"] | {"distribution": {"gamma": GAMMA}, "mu": [0.5, 0.6438]}}
    runs = check_runs(_as_snakemake_merges(patch), REPO / "config", SCHEMA)
    grid = runs["mine"][1]
    assert grid.describe_curves() == "4 curves (distribution mueth, gamma; mu 0.5, 0.6438)"
    points = grid.points()
    line = describe(plan(len(points), batches(points, slots=2, batch_seconds=20)), {"mine": grid.describe_curves()})
    assert line.startswith("stickslip: 16 points, 16 to simulate in 2 batches: ")
    assert line.endswith("; run mine: 4 curves (distribution mueth, gamma; mu 0.5, 0.6438)")
    assert _checked(copy.deepcopy(TEST_CONFIG)).describe_curves() == "1 curve (distribution mueth)"


# ---------------------------------------------------------------------------
# stickslip simulate: the pipeline's cost estimate and bound
# ---------------------------------------------------------------------------


@pytest.fixture
def no_simulation(monkeypatch):
    """Make any simulation the CLI starts fail the test at once (a refused one would have run for years)."""

    def started(*args, **kwargs):
        raise AssertionError("the simulation started")

    monkeypatch.setattr(replicas, "simulate", started)


@pytest.mark.parametrize(
    "argv, n_T, point",
    [
        (["0.2", "0.5", "--intervals", str(10**15)], 2, dict(intervals=10**15, integrator="exact")),
        (["0.5", "--integrator", "euler-1e-12"], 1, dict(intervals=100_000, integrator="euler-1e-12")),
    ],
)
def test_the_cli_refuses_a_simulation_above_the_pipelines_cpu_bound(argv, n_T, point, no_simulation, capsys):
    from stickslip.forces.distributions import DEFAULT_STREAM
    from stickslip.simulation.grid import Point
    from stickslip.workflow.planning import DEFAULT_MAX_CPU_HOURS, curve_cpu_seconds

    assert cli.main(["simulate", *argv]) == cli.EXIT_BAD_VALUE
    err = capsys.readouterr().err
    # The pipeline's estimate of the same points (on the CLI's default stream, the pipeline's).
    same = Point(
        "mueth", "P", point["integrator"], 1.0, 0.6438, point["intervals"], 1000, 8, 0, 0.5, stream=DEFAULT_STREAM
    )
    hours = curve_cpu_seconds([dataclasses.replace(same, T=0.1 * (i + 1)) for i in range(n_T)]) / 3600
    assert f"--max-cpu-hours {DEFAULT_MAX_CPU_HOURS:g}: the simulation would take about {hours:.3g} CPU-hours" in err
    assert f"confirm it with --max-cpu-hours {int(np.ceil(hours))} or more" in err


def test_the_cli_bound_is_an_option_and_bad_values_are_named_before_the_estimate(no_simulation, capsys):
    assert cli.main(["simulate", "0.5", "--intervals", "1000", "--max-cpu-hours", "1e-9"]) == cli.EXIT_BAD_VALUE
    assert "--max-cpu-hours 1e-09: the simulation would take about" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_:
        cli.main(["simulate", "0.5", "--tau", "1e300", "--integrator", "euler-0.01"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert "tau = 1e+300: the rearrangement time must be at most" in err and "CPU-hours" not in err


def test_a_confirmed_simulation_runs(capsys):
    argv = ["simulate", "0.5", "--intervals", "200", "--replicas", "2", "--max-cpu-hours", "1e-6"]
    assert cli.main(argv) == 0
    assert capsys.readouterr().out.splitlines()[-1].startswith("0.5 ")


# ---------------------------------------------------------------------------
# Configuration stamps: not rewritten under another running call's lock
# ---------------------------------------------------------------------------


def _lock(workdir, *paths, kind="input"):
    """A lock as a running Snakemake call leaves it: .snakemake/locks/0.<kind>.lock, one path a line."""
    lock = workdir / ".snakemake/locks" / f"0.{kind}.lock"
    lock.parent.mkdir(parents=True, exist_ok=True)
    lock.write_text("".join(f"{path}\n" for path in paths))
    return lock


def test_a_stamp_another_call_has_locked_is_not_rewritten(tmp_path, monkeypatch):
    from stickslip.workflow.stamps import StampConflict, refresh_config_stamp, refresh_config_stamps

    monkeypatch.chdir(tmp_path)
    fit, other = "results/test/stamps/fit.json", "results/test/stamps/limits.json"
    refresh_config_stamp({"bootstrap": 50}, fit)
    refresh_config_stamp({"enabled": True}, other)
    before = (tmp_path / fit).read_text()
    lock = _lock(tmp_path, "results/test/dataset.nc", fit)
    stamps = {fit: {"bootstrap": 60}, other: {"enabled": False}}
    expected = f"{fit} would change, but a running Snakemake call uses it (its lock {lock}): this call is refused"
    with pytest.raises(StampConflict, match="^" + re.escape(expected)):
        refresh_config_stamps(stamps, lock_dir=lock.parent)
    assert (tmp_path / fit).read_text() == before
    assert yaml.safe_load((tmp_path / other).read_text()) == {"enabled": True}  # nothing written at all
    # A dry run is not refused (Snakemake only warns one), and writes nothing it holds.
    assert refresh_config_stamps(stamps, dry_run=True, lock_dir=lock.parent) == [fit, other]
    assert (tmp_path / fit).read_text() == before
    # Once the lock names other files only, the stamps follow the configuration.
    _lock(tmp_path, "results/paper/stamps/fit.json")
    assert refresh_config_stamps(stamps, lock_dir=lock.parent) == [fit, other]
    assert yaml.safe_load((tmp_path / fit).read_text()) == {"bootstrap": 60}


def test_locks_count_by_path_whatever_their_spelling_and_kind(tmp_path, monkeypatch):
    from stickslip.workflow.snakemake_call import lock_dir_of
    from stickslip.workflow.stamps import StampConflict, refresh_config_stamps

    monkeypatch.chdir(tmp_path)
    stamp = "results/test/stamps/fit.json"
    lock = _lock(tmp_path, tmp_path / stamp, kind="output")
    with pytest.raises(StampConflict, match=str(lock)):
        refresh_config_stamps({stamp: {"bootstrap": 60}}, lock_dir=lock.parent)
    # --nolock ignores the locks, --unlock removes them: neither may be refused for them.
    assert lock_dir_of(["--cores", "1", "--nolock"]) is None and lock_dir_of(["--unlock"]) is None
    assert lock_dir_of(["--cores", "1"]) is not None
    assert refresh_config_stamps({stamp: {"bootstrap": 60}}, lock_dir=None) == []  # it was missing
    assert (tmp_path / stamp).exists()


def test_a_call_whose_stamp_was_rewritten_before_it_took_the_lock_starts_no_job(tmp_path, monkeypatch):
    from stickslip.workflow.stamps import StampConflict, check_config_stamps, refresh_config_stamps

    monkeypatch.chdir(tmp_path)
    stamps = {"results/test/stamps/fit.json": {"bootstrap": 50}}
    refresh_config_stamps(stamps)
    check_config_stamps(stamps)
    refresh_config_stamps({"results/test/stamps/fit.json": {"bootstrap": 60}})  # another call, meanwhile
    with pytest.raises(StampConflict, match=re.escape("fit.json was rewritten by another Snakemake call")):
        check_config_stamps(stamps)
