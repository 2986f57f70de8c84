"""What a user can do to the pipeline and the API (issue 9, section 7): each is refused by name, or cleaned up.

Fast: configs are checked in-process (``configuration.check_run``, what the
Snakefile calls before any job), the API is called with tiny runs, and the
SIGTERM test writes one large dataset in a subprocess. The bad configs that
also go through Snakemake are cases of tests/pipeline/test_pipeline.py's bad-config
test.
"""

from __future__ import annotations

import copy
import math
import re
import signal
import threading

import pytest
import yaml
from runs import REPO

from stickslip import storage
from stickslip.simulation.parameters import MAX_MU, MAX_SEED, MAX_TAU
from stickslip.simulation.replicas import simulate
from stickslip.simulation.trajectory import trajectory
from stickslip.workflow.configuration import ConfigError, check_run, selected_runs

SCHEMA = REPO / "config/schema.yaml"
TEST_CONFIG = yaml.safe_load((REPO / "config/test.yaml").read_text())


def _checked(edit):
    """check_run on config/test.yaml after ``edit(config)``."""
    config = copy.deepcopy(TEST_CONFIG)
    edit(config)
    return check_run(config, SCHEMA, "bad.yaml")


def _set(path, value):
    def edit(config):
        node = config
        for key in path[:-1]:
            node = node.setdefault(key, {})
        node[path[-1]] = value

    return edit


# ---------------------------------------------------------------------------
# Config: seeds, non-finite numbers, bounds, scan names, YAML syntax
# ---------------------------------------------------------------------------

BAD_CONFIGS = [
    # Seeds are stored as signed 64-bit NetCDF attributes: 2**70 used to pass
    # the checks and fail every write after every point was simulated.
    (["grid", "seed"], [2**70], f"grid.seed.0 = {2**70}: {2**70} is greater than the maximum of {MAX_SEED}"),
    (["fit", "seed"], 2**63, f"fit.seed = {2**63}: {2**63} is greater than the maximum"),
    (["forces", "seed"], 2**63, f"forces.seed = {2**63}"),
    (["limits", "seed"], 2**63, f"limits.seed = {2**63}"),
    (["reconcile", "seed"], 2**63, f"reconcile.seed = {2**63}"),
    (["trace", "replica"], 2**63, f"trace.replica = {2**63}"),
    # NaN and infinities pass JSON Schema's bounds; they are refused by path.
    (["grid", "T"], [0.2, math.nan, 0.6], "bad.yaml: grid.T.1 = nan: must be a finite number"),
    # (the schema's maximum catches this one first; either way the key is named)
    (["grid", "mu"], [math.inf], "bad.yaml: grid.mu.0 = inf: "),
    (["grid", "tau"], [math.nan], "bad.yaml: grid.tau.0 = nan: must be a finite number"),
    (["trace", "T"], math.nan, "bad.yaml: trace.T = nan: must be a finite number"),
    (["fit", "mu_s"], math.inf, "bad.yaml: fit.mu_s = inf: must be a finite number"),
    (["limits", "window"], [0.2, math.nan], "bad.yaml: limits.window.1 = nan: must be a finite number"),
    (["forces", "f_max"], math.inf, "bad.yaml: forces.f_max = inf: must be a finite number"),
    (["grid", "distribution"], {"m": {"family": "mueth", "b": math.nan}}, "grid.distribution.m.b = nan"),
    (
        ["grid", "distribution"],
        {"m": {"family": "mueth", "truncate": [0.2, math.inf]}},
        "grid.distribution.m.truncate.1 = inf: must be a finite number (an open truncation bound is null)",
    ),
    # Beyond these the time integrals overflow and the averages are NaN.
    (["grid", "tau"], [2e6], "grid.tau.0 = 2000000.0: 2000000.0 is greater than the maximum of 1000000"),
    (["grid", "mu"], [1e300], "grid.mu.0 = 1e+300: 1e+300 is greater than the maximum of 1000000"),
    # compare.reconciliation names a scan file: no path.
    (["compare", "reconciliation"], "../test", "compare.reconciliation = '../test': '../test' does not match"),
]


@pytest.mark.parametrize(
    "path, value, message", BAD_CONFIGS, ids=[".".join(c[0]) + f"-{i}" for i, c in enumerate(BAD_CONFIGS)]
)
def test_bad_config_is_refused_by_key(path, value, message):
    with pytest.raises(ConfigError) as error:
        _checked(_set(path, value))
    assert message in str(error.value)


def test_the_bounds_themselves_are_accepted():
    grid = _checked(_set(["grid", "seed"], [0, MAX_SEED]))
    assert grid.axes["seed"] == [0, MAX_SEED]
    grid = _checked(lambda c: c["grid"].update(tau=[MAX_TAU], mu=[MAX_MU]))
    assert grid.axes["tau"] == [MAX_TAU] and grid.axes["mu"] == [MAX_MU]
    _checked(_set(["fit", "seed"], MAX_SEED))


def test_schema_bounds_are_the_packages():
    schema = yaml.safe_load(SCHEMA.read_text())["properties"]
    grid = schema["grid"]["properties"]
    assert grid["seed"]["items"]["maximum"] == MAX_SEED == 2**63 - 1
    assert grid["tau"]["items"]["maximum"] == MAX_TAU
    assert grid["mu"]["items"]["maximum"] == MAX_MU
    for section in ("fit", "forces", "limits", "reconcile"):
        assert schema[section]["properties"]["seed"]["maximum"] == MAX_SEED, section


@pytest.mark.parametrize("scan", ["../test", "/etc/passwd", "scans/mu", "Mu", "mu.yaml", "-x", 3, True])
def test_scan_must_be_a_scan_name(scan):
    with pytest.raises(ConfigError, match=re.escape(f"scan = {scan!r}: must be the name of a scan in config/scans/")):
        selected_runs({"scan": scan}, REPO / "config")


def test_scan_names_still_select_their_files():
    assert [source for source, _ in selected_runs({"scan": "mu"}, REPO / "config")] == ["config/scans/mu.yaml"]
    shipped = sorted(p.name for p in (REPO / "config/scans").glob("*.yaml"))
    assert [source for source, _ in selected_runs({"scan": "all"}, REPO / "config")] == [
        f"config/scans/{n}" for n in shipped
    ]
    assert selected_runs({"name": "x"}, REPO / "config") == [("config", {"name": "x"})]


def test_yaml_syntax_error_in_a_scan_names_file_line_and_column(tmp_path):
    (tmp_path / "scans").mkdir()
    (tmp_path / "scans/broken.yaml").write_text("name: broken\ngrid:\n  T: [0.2, 0.4\n  mu: [0.6]\n")
    with pytest.raises(ConfigError) as error:
        selected_runs({"scan": "broken"}, tmp_path)
    message = str(error.value)
    assert message.startswith("config/scans/broken.yaml: line 4, column 5: not valid YAML: expected ',' or ']'"), (
        message
    )
    assert message.endswith("(while parsing a flow sequence at line 3, column 6)"), message
    (tmp_path / "scans/broken.yaml").write_text("name: broken\n  grid: 1\n")
    with pytest.raises(ConfigError, match=r"config/scans/broken\.yaml: line 2, column 7: not valid YAML"):
        selected_runs({"scan": "all"}, tmp_path)


# ---------------------------------------------------------------------------
# API: every bad argument named with its value
# ---------------------------------------------------------------------------

GOOD = dict(T=[0.5], mu=0.5, intervals=10, burn_in=0, replicas=2, seed=0)

BAD_ARGUMENTS = [
    (dict(seed=-1), "seed = -1: must be an integer in [0, 9223372036854775807]"),
    (dict(seed=None), "seed = None: must be an integer, got NoneType"),
    (dict(seed=math.nan), "seed = nan: must be an integer"),
    (dict(seed=1.5), "seed = 1.5: must be an integer"),  # used to run as seed 1
    (dict(seed=True), "seed = True: must be an integer, got bool"),
    (dict(seed=2**70), f"seed = {2**70}: must be an integer in [0, 9223372036854775807]"),
    (dict(intervals=math.nan), "intervals = nan: must be an integer"),
    (dict(intervals=math.inf), "intervals = inf: must be an integer"),
    (dict(intervals=0), "intervals = 0: must be an integer >= 1"),
    (dict(burn_in=2.5), "burn_in = 2.5: must be an integer"),
    (dict(replicas="4"), "replicas = '4': must be an integer, got str"),
    (dict(mu="0.6"), "mu = '0.6': the friction coefficient must be a number, got str"),
    (dict(mu=math.nan), "mu = nan: the friction coefficient must be > 0"),
    (dict(mu=1e300), "mu = 1e+300: the friction coefficient must be at most 1e+06"),
    (dict(tau=1e300), "tau = 1e+300: the rearrangement time must be at most 1e+06"),
    (dict(tau=math.inf), "tau = inf: the rearrangement time must be > 0"),
    (dict(tau=None), "tau = None: the rearrangement time must be a number, got NoneType"),
    (dict(T=["0.5"]), "T = ['0.5']: must be numbers"),
    (dict(fluctuating=["P"]), "fluctuating = ['P']: choose one of"),
    (dict(distribution={"b": 0.5}), "distribution = {'b': 0.5}: a mapping spec needs a 'family' key"),
]


@pytest.mark.parametrize("kwargs, message", BAD_ARGUMENTS, ids=[m.split(":")[0] for _, m in BAD_ARGUMENTS])
def test_simulate_names_a_bad_argument_and_its_value(kwargs, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        simulate(**(GOOD | kwargs))


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(seed=2**70), f"seed = {2**70}: must be an integer in [0, 9223372036854775807]"),
        (dict(seed=1.5), "seed = 1.5: must be an integer"),
        (dict(seed=-1), "seed = -1: must be an integer in"),
        (dict(replica=-1), "replica = -1: must be an integer >= 0"),
        (dict(replica=0.5), "replica = 0.5: must be an integer"),
        (dict(samples_per_interval=1), "samples_per_interval = 1: must be an integer >= 2"),
        (dict(tau=1e300), "tau = 1e+300: the rearrangement time must be at most"),
        (dict(mu="0.6"), "mu = '0.6': the friction coefficient must be a number"),
        (dict(intervals=math.nan), "intervals = nan: must be an integer"),
        (dict(distribution={"a": 3.0}), "distribution = {'a': 3.0}: a mapping spec needs a 'family' key"),
    ],
)
def test_trajectory_names_a_bad_argument_and_its_value(kwargs, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        trajectory(0.5, **(dict(mu=0.5, intervals=2, burn_in=0) | kwargs))


def test_integer_valued_floats_and_the_largest_seed_are_accepted():
    a = simulate(**(GOOD | dict(seed=2.0, intervals=10.0)))
    b = simulate(**(GOOD | dict(seed=2)))
    assert a.attrs["seed"] == 2 and type(a.attrs["seed"]) is int and a.attrs["intervals"] == 10
    assert a.velocity_mean.equals(b.velocity_mean)
    assert simulate(**(GOOD | dict(seed=MAX_SEED))).attrs["seed"] == MAX_SEED
    assert trajectory(0.5, mu=0.5, intervals=2, burn_in=0, seed=MAX_SEED).attrs["seed"] == MAX_SEED


def test_a_bare_family_name_and_none_stay_allowed():
    assert simulate(**(GOOD | dict(distribution="exponential"))).attrs["distribution_label"] == "exponential"
    assert simulate(**(GOOD | dict(distribution=None))).attrs["distribution_label"].startswith("mueth")


# ---------------------------------------------------------------------------
# SIGTERM during a write
# ---------------------------------------------------------------------------


def test_the_sigterm_handler_is_only_installed_for_the_write(tmp_path):
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    seen = []
    with storage.atomic_path(tmp_path / "a.txt") as tmp:
        seen.append(signal.getsignal(signal.SIGTERM))
        tmp.write_text("a")
    assert seen[0] is storage._remove_pending_and_terminate
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    # An exception restores it too, and removes the temporary file.
    with pytest.raises(RuntimeError):
        with storage.atomic_path(tmp_path / "b.txt") as tmp:
            tmp.write_text("b")
            raise RuntimeError
    assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_a_handler_of_the_program_is_left_alone(tmp_path):
    def mine(signum, frame):
        pass

    previous = signal.signal(signal.SIGTERM, mine)
    try:
        with storage.atomic_path(tmp_path / "a.txt") as tmp:
            assert signal.getsignal(signal.SIGTERM) is mine
            tmp.write_text("a")
        assert signal.getsignal(signal.SIGTERM) is mine
    finally:
        signal.signal(signal.SIGTERM, previous)


def test_writes_work_outside_the_main_thread(tmp_path):
    # signal.signal raises ValueError outside the main thread; the writer must not try.
    errors = []

    def write():
        try:
            storage.write_text("x", tmp_path / "t.txt")
        except BaseException as error:
            errors.append(error)

    thread = threading.Thread(target=write)
    thread.start()
    thread.join()
    assert errors == [] and (tmp_path / "t.txt").read_text() == "x"
