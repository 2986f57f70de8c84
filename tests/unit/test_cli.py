"""The ``stickslip`` command: every subcommand, its help, a NetCDF round trip and bad arguments."""

from __future__ import annotations

import numpy as np
import pytest

from stickslip import __version__
from stickslip.cli import main
from stickslip.forces.distributions import FAMILIES
from stickslip.netcdf import read_dataset
from stickslip.simulation.pooling import pooled_statistics
from stickslip.simulation.replicas import simulate

TINY = ["--intervals", "300", "--burn-in", "20", "--replicas", "3", "--seed", "7"]
SUBCOMMANDS = ("simulate", "info", "distributions", "benchmark", "verify", "version")


def table_rows(out: str) -> list[list[str]]:
    lines = [line for line in out.splitlines() if line and not line.startswith("#")]
    return [line.split() for line in lines[1:]]


def test_simulate_prints_the_pooled_statistics_of_the_package(capsys):
    assert main(["simulate", "0.3", "0.7", *TINY]) == 0
    rows = table_rows(capsys.readouterr().out)
    ds = simulate([0.3, 0.7], mu=0.6438, intervals=300, burn_in=20, replicas=3, seed=7)
    pooled = pooled_statistics(ds.velocity_mean.values, ds.velocity_square_mean.values)
    printed = np.array([[float(x) for x in row] for row in rows])
    np.testing.assert_allclose(printed[:, 0], [0.3, 0.7])
    for column, key in enumerate(("V", "V_se", "theta", "theta_se"), start=1):
        np.testing.assert_allclose(printed[:, column], pooled[key], rtol=1e-5)
    np.testing.assert_allclose(printed[:, 5], ds.sliding_fraction.mean("replica"), rtol=1e-5)


def test_simulate_options_reach_the_simulation(capsys):
    args = ["simulate", "0.5", *TINY, "--mu", "0.4", "--tau", "2", "--fluctuating", "T"]
    assert main([*args, "--distribution", '{"family": "gamma", "k": 3}']) == 0
    out = capsys.readouterr().out
    assert "gamma(k=3), T fluctuating, mu = 0.4, tau = 2" in out
    ds = simulate(
        [0.5],
        mu=0.4,
        distribution={"family": "gamma", "k": 3},
        intervals=300,
        burn_in=20,
        replicas=3,
        seed=7,
        tau=2.0,
        fluctuating="T",
    )
    assert float(table_rows(out)[0][1]) == pytest.approx(float(ds.velocity_mean.mean()), rel=1e-5)
    # A bare family name is a spec with the family's defaults.
    assert main(["simulate", "0.5", *TINY, "--distribution", "exponential"]) == 0
    assert capsys.readouterr().out.startswith("# exponential, P fluctuating")


def test_simulate_output_round_trips_and_info_describes_it(tmp_path, capsys):
    path = tmp_path / "out" / "run.nc"
    path.parent.mkdir()  # the command refuses a folder that does not exist (tests/unit/test_api.py)
    assert main(["simulate", "0.2", "0.6", *TINY, "--distribution", "uniform", "--output", str(path)]) == 0
    assert str(path) in capsys.readouterr().out
    assert [p.name for p in path.parent.iterdir()] == ["run.nc"]  # no temporary file left behind
    written = read_dataset(path)
    expected = simulate([0.2, 0.6], mu=0.6438, distribution="uniform", intervals=300, burn_in=20, replicas=3, seed=7)
    for name in expected.data_vars:
        np.testing.assert_array_equal(written[name].values, expected[name].values, err_msg=name)
        assert written[name].attrs["long_name"] == expected[name].attrs["long_name"]
    assert written.attrs["stickslip_version"] == __version__
    assert "git_commit" in written.attrs and "numba_version" in written.attrs
    assert written.attrs["command"].startswith("stickslip simulate 0.2 0.6 --intervals 300")

    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "stickslip_version: " + __version__ in out
    assert "replica: 3" in out and "T: 2" in out
    assert "velocity_mean (T, replica) float64: time-averaged slip velocity <V'> [1]" in out
    assert 'distribution: {"family": "uniform", "high": 2.0, "low": 0.0}' in out


def test_distributions_lists_every_family_with_its_unit_mean_law(capsys):
    assert main(["distributions"]) == 0
    out = capsys.readouterr().out
    rows = {row.split()[0]: row for row in out.splitlines()[2:]}
    assert set(rows) == set(FAMILIES)
    assert "a=3, b=0.75, beta=1.5" in rows["mueth"] and "0.638818" in rows["mueth"]
    assert rows["exponential"].split()[-2:] == ["1", "1"]
    assert rows["uniform"].split()[-2:] == ["1", "0.333333"]


def test_benchmark_runs_with_its_options(capsys):
    assert main(["benchmark", "--intervals", "2000", "--euler-intervals", "50", "--repeat", "1", "--T", "0.4"]) == 0
    out = capsys.readouterr().out
    assert "T' = 0.4" in out and "best of 1" in out
    assert "exact kernel alone" in out and "Euler reference" in out


def test_version(capsys):
    assert main(["version"]) == 0
    assert capsys.readouterr().out.strip() == f"stickslip {__version__}"


@pytest.mark.parametrize("command", SUBCOMMANDS)
def test_help_of_each_subcommand(command, capsys):
    with pytest.raises(SystemExit) as exit_:
        main([command, "--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: stickslip {command}")
    assert len(out.splitlines()) >= 4


def test_top_level_help_lists_the_subcommands(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--help"])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    for command in SUBCOMMANDS:
        assert command in out


@pytest.mark.parametrize(
    "args, message",
    [
        ([], "the following arguments are required: COMMAND"),
        (["simulate"], "the following arguments are required: T'"),
        (["simulate", "0.5", "--mu", "abc"], "argument --mu: invalid float value: 'abc'"),
        (["simulate", "0.5", "--intervals", "0"], "argument --intervals: must be an integer >= 1, got '0'"),
        (["simulate", "0.5", "--replicas", "two"], "argument --replicas: must be an integer >= 1, got 'two'"),
        (["simulate", "0.5", "--fluctuating", "X"], "argument --fluctuating: invalid choice: 'X'"),
        (["simulate", "0.5", "--distribution", "{family: gamma}"], "argument --distribution: not valid JSON"),
        (["benchmark", "--repeat", "0"], "argument --repeat: must be an integer >= 1, got '0'"),
        (["info"], "the following arguments are required: FILE.nc"),
        (["frobnicate"], "argument COMMAND: invalid choice: 'frobnicate'"),
    ],
)
def test_bad_syntax_exits_2_naming_the_option(args, message, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(args)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    "args, message",
    [
        (["simulate", "1.2"], "argument T': T = 1.2: T' must be in [0, 1)"),
        (["simulate", "0.5", "--mu", "-1"], "argument --mu: mu = -1.0: the friction coefficient must be > 0"),
        (["simulate", "0.5", "--tau", "0"], "argument --tau: tau = 0.0: the rearrangement time must be > 0"),
        (
            ["simulate", "0.5", "--distribution", "lognormal"],
            "argument --distribution: distribution.family = 'lognormal': unknown",
        ),
        (
            ["simulate", "0.5", "--distribution", '{"family": "gamma", "k": -1}'],
            "argument --distribution: distribution.k = -1: must be > 0",
        ),
    ],
)
def test_values_the_package_refuses_exit_2_with_its_message(args, message, capsys):
    # A bad value is a bad command line, as bad syntax is: argparse's status 2 and the option named.
    with pytest.raises(SystemExit) as exit_:
        main(args)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: stickslip simulate")
    assert f"stickslip simulate: error: {message}" in err


def test_info_on_a_missing_file_is_a_one_line_error(tmp_path, capsys):
    assert main(["info", str(tmp_path / "absent.nc")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("stickslip info: error: ") and "absent.nc" in err
    assert len(err.strip().splitlines()) == 1


def test_verify_names_a_missing_results_folder(tmp_path, capsys):
    assert main(["verify", str(tmp_path / "nowhere")]) == 1
    assert "there is no" in capsys.readouterr().err
