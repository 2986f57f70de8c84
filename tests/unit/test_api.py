"""The Python API and the ``stickslip`` command agree: one default stream and mu, one signature, one convention.

The command and :func:`stickslip.simulate` draw the force stream of the
shipped runs unless told otherwise, so that either reproduces a point of the
pipeline; a stream-1 point stays reproducible by asking for stream 1.
"""

from __future__ import annotations

import inspect
import re

import numpy as np
import pytest
import yaml
from runs import REPO

import stickslip
from stickslip import cli, defaults
from stickslip.forces import distributions
from stickslip.netcdf import read_dataset
from stickslip.simulation import replicas, trajectory
from stickslip.workflow.configuration import check_runs

SCHEMA = REPO / "config/schema.yaml"
TINY = ["--intervals", "300", "--burn-in", "20", "--replicas", "3", "--seed", "7"]
SMALL = dict(intervals=300, burn_in=20, replicas=3, seed=7)
SUBCOMMANDS = ("simulate", "info", "distributions", "benchmark", "verify", "version")


def _paper_grid():
    runs = check_runs(yaml.safe_load((REPO / "config/config.yaml").read_text()), REPO / "config", SCHEMA)
    from stickslip.simulation.grid import RunGrid

    return RunGrid(runs["paper"][0])


def _cli_dataset(tmp_path, *argv):
    path = tmp_path / f"run{len(list(tmp_path.iterdir()))}.nc"
    assert cli.main(["simulate", "0.3", "0.7", *TINY, *argv, "--output", str(path)]) == 0
    return read_dataset(path)


# ---------------------------------------------------------------------------
# One stream: the pipeline's, everywhere; stream 1 by name
# ---------------------------------------------------------------------------


def test_the_default_stream_is_that_of_every_shipped_run():
    grid = _paper_grid()
    assert distributions.DEFAULT_STREAM == replicas.DEFAULT_STREAM == grid.stream == 2
    assert {point.stream for point in grid.points()} == {distributions.DEFAULT_STREAM}
    assert inspect.signature(stickslip.simulate).parameters["stream"].default == distributions.DEFAULT_STREAM
    assert cli.build_parser().parse_args(["simulate", "0.5"]).stream == distributions.DEFAULT_STREAM


def test_the_command_and_the_function_reproduce_a_pipeline_point_without_being_told_its_stream(tmp_path):
    grid = _paper_grid()
    # A point job's simulation (scripts/simulate.py) at the paper run's stream, fewer intervals.
    job = replicas.simulate_dict([0.3, 0.7], mu=0.6438, stream=grid.stream, **SMALL)
    by_function = stickslip.simulate([0.3, 0.7], **SMALL)
    by_command = _cli_dataset(tmp_path)
    for ds in (by_function, by_command):
        np.testing.assert_array_equal(ds["velocity_mean"].values, job["data_vars"]["velocity_mean"]["data"])
        assert ds.attrs["force_stream"] == grid.stream
        assert ds.attrs["seed_derivation"] == job["attrs"]["seed_derivation"]


def test_a_stream_one_point_is_reproduced_by_asking_for_stream_one(tmp_path):
    old = stickslip.simulate([0.3, 0.7], stream=1, **SMALL)
    # What a stream-1 file always held: no force_stream attribute, the original derivation.
    assert "force_stream" not in old.attrs and old.attrs["seed_derivation"] == replicas.SEED_DERIVATION
    by_command = _cli_dataset(tmp_path, "--stream", "1")
    np.testing.assert_array_equal(by_command["velocity_mean"].values, old["velocity_mean"].values)
    assert "force_stream" not in by_command.attrs
    assert not np.array_equal(old["velocity_mean"].values, stickslip.simulate([0.3, 0.7], **SMALL)["velocity_mean"])
    # Names do not move: a stream-1 point keeps its unsuffixed name, whatever the default.
    from stickslip.simulation.grid import Point

    point = Point("mueth_a=3.0_b=0.75_beta=1.5", "P", "exact", 1.0, 0.6438, 10, 0, 2, 1, 0.5, stream=1)
    assert point.path.endswith("_seed1/T0.5.nc")
    assert Point.from_path(point.path).stream == 1


def test_the_command_names_the_stream_it_drew(capsys):
    assert cli.main(["simulate", "0.5", *TINY]) == 0
    assert f"stream {distributions.DEFAULT_STREAM}" in capsys.readouterr().out.splitlines()[0]


# ---------------------------------------------------------------------------
# simulate: an explicit signature, at the top level; mu: one default
# ---------------------------------------------------------------------------


def test_simulate_shows_its_keywords_and_documents_each():
    parameters = inspect.signature(stickslip.simulate).parameters
    keywords = [
        "mu",
        "distribution",
        "intervals",
        "burn_in",
        "replicas",
        "seed",
        "tau",
        "fluctuating",
        "integrator",
        "threads",
        "stream",
    ]
    assert list(parameters) == ["T", *keywords]
    assert all(parameters[k].kind is inspect.Parameter.KEYWORD_ONLY for k in keywords)
    assert not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters.values())
    # The same keywords and defaults as the dict form the point jobs use.
    dict_form = inspect.signature(replicas.simulate_dict).parameters
    assert {k: p.default for k, p in parameters.items()} == {k: p.default for k, p in dict_form.items()}
    doc = inspect.getdoc(stickslip.simulate)
    section = doc.split("Parameters\n----------\n")[1].split("Returns\n")[0]
    for name in ["T", *keywords]:
        assert re.search(rf"^{name} : ", section, re.MULTILINE), name


def test_the_public_api_is_at_the_top_level():
    from stickslip import WallLaw, make_distribution, simulate

    assert simulate is replicas.simulate
    assert make_distribution is distributions.make_distribution
    assert WallLaw is stickslip.analysis.wall_law.law.WallLaw
    assert {"simulate", "WallLaw", "make_distribution"} <= set(dir(stickslip)) & set(stickslip.__all__)
    with pytest.raises(AttributeError, match="no attribute 'simulat'"):
        stickslip.simulat  # noqa: B018


def test_the_flows_entry_points_are_at_the_top_level():
    from stickslip import Flow, Grains, Rheology, Walls, chute, plane_shear, vertical_chute
    from stickslip.flows import geometries, materials, walls

    assert (Grains, Rheology, Walls) == (materials.Grains, materials.Rheology, walls.Walls)
    assert (chute, plane_shear, vertical_chute, Flow) == (
        geometries.chute,
        geometries.plane_shear,
        geometries.vertical_chute,
        geometries.Flow,
    )
    assert {"Grains", "Rheology", "Walls", "chute", "plane_shear", "vertical_chute", "Flow"} <= set(dir(stickslip))


def test_the_api_page_documents_each_public_name_once():
    page = (REPO / "docs/reference/api.md").read_text()
    documented = re.findall(r"^\.\. auto(?:function|class):: stickslip\.(\w+)$", page, re.MULTILINE)
    assert sorted(documented) == sorted(set(stickslip.__all__) - {"__version__"})


def test_mu_has_one_default_the_paper_runs_for_the_function_and_the_command(tmp_path):
    config = yaml.safe_load((REPO / "config/config.yaml").read_text())
    assert config["grid"]["mu"] == [defaults.DEFAULT_MU]
    for function in (stickslip.simulate, replicas.simulate_dict, trajectory.trajectory):
        assert inspect.signature(function).parameters["mu"].default == defaults.DEFAULT_MU, function.__name__
    assert cli.build_parser().parse_args(["simulate", "0.5"]).mu == defaults.DEFAULT_MU
    without = stickslip.simulate([0.4], **SMALL)
    assert float(without["mu"]) == defaults.DEFAULT_MU
    np.testing.assert_array_equal(
        without["velocity_mean"], stickslip.simulate([0.4], mu=defaults.DEFAULT_MU, **SMALL)["velocity_mean"]
    )
    assert trajectory.trajectory(0.5, intervals=2, burn_in=0).attrs["mu"] == defaults.DEFAULT_MU


# ---------------------------------------------------------------------------
# Bad values: argparse's convention, exit 2 naming the option and the value
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv, message",
    [
        (["0.5", "--replicas", "0"], "argument --replicas: must be an integer >= 1, got '0'"),
        (["0.5", "--burn-in", "-5"], "argument --burn-in: burn_in = -5: must be an integer >= 0"),
        (["0.5", "--burn-in", "1.5"], "argument --burn-in: invalid int value: '1.5'"),
        (["0.5", "--seed", "-1"], "argument --seed: seed = -1: must be an integer in [0, 9223372036854775807]"),
        (["0.5", "--mu", "0"], "argument --mu: mu = 0.0: the friction coefficient must be > 0"),
        (["0.5", "--mu", "nan"], "argument --mu: mu = nan: the friction coefficient must be > 0"),
        (["0.5", "--tau", "-1"], "argument --tau: tau = -1.0: the rearrangement time must be > 0"),
        (["0.5", "--integrator", "rk4"], "argument --integrator: integrator = 'rk4'"),
        (["0.5", "--stream", "3"], "argument --stream: stream = 3: choose a force stream version"),
        (["0.5", "--stream", "two"], "argument --stream: invalid int value: 'two'"),
        (["-0.1"], "argument T': T = -0.1: T' must be in [0, 1)"),
    ],
)
def test_every_bad_value_exits_2_naming_the_option_and_the_value(argv, message, capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["simulate", *argv, *TINY])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: stickslip simulate")
    assert f"stickslip simulate: error: {message}" in err, err


def test_an_output_in_a_missing_folder_is_refused_and_no_folder_made(tmp_path, capsys):
    target = tmp_path / "nowhere" / "deeper" / "x.nc"
    with pytest.raises(SystemExit) as exit_:
        cli.main(["simulate", "0.5", *TINY, "--output", str(target)])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert f"argument --output/-o: {target}: the folder {target.parent} does not exist" in err
    assert list(tmp_path.iterdir()) == []
    (tmp_path / "file").write_text("")
    with pytest.raises(SystemExit):
        cli.main(["simulate", "0.5", *TINY, "--output", str(tmp_path / "file" / "x.nc")])
    assert f"the folder {tmp_path / 'file'} is not a folder" in capsys.readouterr().err


# ---------------------------------------------------------------------------
# Help speaks of the user's goals: no issue numbers, dates or timings
# ---------------------------------------------------------------------------

#: What a user's help text holds no instance of: the project's issue numbers and
#: its development history (dates, measured timings).
INTERNAL = [
    r"\b[Ii]ssues? *(\d+|\")",
    r"\b(19|20)\d\d-\d\d(-\d\d)?\b",
    r"\b\d+(\.\d+)? ?(s|ms|seconds?|minutes?)\b",
    r"\bcommit [0-9a-f]{7,}",
]


@pytest.mark.parametrize("command", [None, *SUBCOMMANDS])
def test_no_help_text_quotes_issues_dates_or_timings(command, capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["--help"] if command is None else [command, "--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    for pattern in INTERNAL:
        assert not re.search(pattern, out), (pattern, re.search(pattern, out))
