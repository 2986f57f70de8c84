"""Scans as overrides of config/config.yaml: the merge, what a scan inherits, and errors that name their file.

``data/resolved_scans_8852704.json`` holds every shipped run's resolved
config as main's loader gave it at 8852704, when each scan file repeated the
paper's settings in full (``check_runs`` of that commit, with
``{"scan": "all"}`` and with config/config.yaml, dumped with json.dump): the
short scan files of today must resolve to the same runs.
"""

from __future__ import annotations

import json
import re
import shutil

import pytest
import yaml
from runs import REPO

from stickslip.workflow.configuration import (
    NOT_INHERITED,
    ConfigError,
    RunSource,
    check_runs,
    merge_override,
    selected_runs,
)

SCHEMA = REPO / "config/schema.yaml"
BEFORE = json.loads((REPO / "tests/data/resolved_scans_8852704.json").read_text())


def test_merge_is_a_json_merge_patch():
    base = {
        "grid": {"T": [0.1, 0.2], "mu": [0.6], "distribution": {"m": {"family": "mueth", "b": 0.5}}},
        "fit": {"T_min": 0.05, "mu_s": 0.4},
        "limits": {"enabled": True},
    }
    override = {
        "grid": {"T": [0.3], "distribution": {"m": {"family": "exponential"}, "g": {"family": "gamma"}}},
        "fit": {"mu_s": None},
        "summary": {"coulomb_limit": True},
    }
    merged = merge_override(base, override)
    assert merged == {
        # lists replace; a distribution spec replaces the base's whole; new labels follow the inherited ones
        "grid": {"T": [0.3], "mu": [0.6], "distribution": {"m": {"family": "exponential"}, "g": {"family": "gamma"}}},
        # null removes the key, so that the schema's default applies
        "fit": {"T_min": 0.05},
        "limits": {"enabled": True},
        "summary": {"coulomb_limit": True},
    }
    assert base["grid"]["T"] == [0.1, 0.2] and "g" not in base["grid"]["distribution"]  # neither input changed
    assert merge_override(base, {"grid": {"distribution": {"m": None}}})["grid"]["distribution"] == {}


@pytest.mark.parametrize("name", sorted(BEFORE))
def test_every_shipped_run_resolves_as_before(name):
    if name == "paper":
        runs = check_runs(yaml.safe_load((REPO / "config/config.yaml").read_text()), REPO / "config", SCHEMA)
    else:
        runs = check_runs({"scan": name}, REPO / "config", SCHEMA)
    resolved = dict(runs[name][0])
    # Keys added to the schema after the snapshot (issue 9: max_cpu_hours; issue 11: simulate.threads),
    # each with the default that leaves the run as it was, and the force stream every shipped run
    # now draws with (issue 11; the snapshot's runs are stream 1, the default where the key is absent).
    assert resolved.pop("max_cpu_hours") == 48 and resolved.pop("simulate") == {"threads": 1}
    assert resolved.pop("stream") == 2
    # Added after the snapshot: the flows, which only the paper's run (and the flows scan) enables.
    assert resolved.pop("flows")["enabled"] == (name == "paper")
    # Added after the snapshot too: how many readings the reconciliation reports (bootstraps).
    assert resolved["reconcile"].pop("top") == 10
    # And fit.I0 of mu(I), for the slip length and the flows' bulk: null, Jop et al.'s glass beads.
    assert resolved["fit"].pop("I0") is None
    # And the long trajectories of the figures phase_durations and sliding_velocity.
    assert resolved["trace"].pop("phases") == {"T": [0.2, 0.5, 0.8], "intervals": 20000, "samples_per_interval": 20}
    if name == "reconcile":
        # Forward Euler at dt = 0.01 left the default reconciliation for the opt-in reconcile-euler,
        # which is the snapshot's reconcile run (tests/unit/test_reconcile_euler_scan.py).
        assert resolved["grid"]["integrator"] == ["exact", "euler-0.1"]
        resolved["grid"]["integrator"] = BEFORE[name]["grid"]["integrator"]
        resolved["description"] = BEFORE[name]["description"]
    assert resolved == BEFORE[name]
    # Order too where it shows: the distribution labels are an axis, and the grid's
    # repr is a rule parameter (Snakemake would rerun the aggregate if it changed).
    assert list(resolved["grid"]["distribution"]) == list(BEFORE[name]["grid"]["distribution"])
    assert repr(resolved["grid"]) == repr(BEFORE[name]["grid"])


def test_shipped_scans_hold_only_what_differs():
    base = yaml.safe_load((REPO / "config/config.yaml").read_text())
    for path in sorted((REPO / "config/scans").glob("*.yaml")):
        scan = yaml.safe_load(path.read_text())
        for section, values in scan.items():
            if section in NOT_INHERITED or not isinstance(values, dict):
                continue
            for key, value in values.items():
                inherited = base.get(section, {}).get(key)
                if key == "distribution":
                    same = [label for label, spec in value.items() if inherited.get(label) == spec]
                    assert not same, f"{path.name}: grid.distribution.{same} repeats config/config.yaml"
                else:
                    assert value != inherited, f"{path.name}: {section}.{key} repeats config/config.yaml"


@pytest.fixture
def config_dir(tmp_path):
    shutil.copytree(REPO / "config", tmp_path / "config", ignore=shutil.ignore_patterns("data"))
    return tmp_path / "config"


def _write(config_dir, name, content):
    (config_dir / "scans" / f"{name}.yaml").write_text(yaml.safe_dump(content, sort_keys=False))


def test_a_scan_does_not_inherit_its_identity(config_dir):
    _write(config_dir, "short", {"grid": {"mu": [1.0]}})
    ((source, raw),) = selected_runs({"scan": "short"}, config_dir)
    assert raw["name"] == "short" and "description" not in raw and "compare" not in raw
    assert raw["grid"]["T"] == BEFORE["paper"]["grid"]["T"] and raw["limits"] == {"enabled": True}
    assert source == "config/scans/short.yaml" and isinstance(source, RunSource)
    runs = check_runs({"scan": "short"}, config_dir, SCHEMA)
    # The paper's compare.reconciliation is not inherited: the scan does not bring the reconcile run in.
    assert list(runs) == ["short"] and runs["short"][0]["compare"]["reconciliation"] is None


BAD_KEYS = [
    # (scan file, edit of config.yaml or None, message)
    ({"grid": {"tau": [-1.0]}}, None, "config/scans/bad.yaml: grid.tau.0 = -1.0: -1.0 is less than the minimum"),
    (
        {"grid": {"mu": [0.5]}},
        {"trace": {"T": 1.5}},
        "config/config.yaml (inherited by config/scans/bad.yaml): trace.T = 1.5",
    ),
    (
        {"fit": {"T_min": 0.97}},
        None,
        "config/scans/bad.yaml, config/config.yaml (inherited by config/scans/bad.yaml): fit.T_min = 0.97 must be below fit.T_max = 0.95",
    ),
    # A check of the family's own, past the schema's bounds.
    (
        {"grid": {"distribution": {"g": {"family": "uniform", "low": 1.5, "high": 1.0}}}},
        None,
        "config/scans/bad.yaml: grid.distribution.g.high = 1: must be > low (= 1.5)",
    ),
    (
        {"grid": {"fluctuating": ["P", "P"]}},
        None,
        "config/scans/bad.yaml: grid.fluctuating = ['P', 'P']: values must be distinct",
    ),
    ({"grid": {"T": [0.2, float("nan")]}}, None, "config/scans/bad.yaml: grid.T.1 = nan: must be a finite number"),
    (
        {"description": "x"},
        {"grid": {"distribution": {"mueth": {"family": "mueth", "b": 3}}}},
        "config/config.yaml (inherited by config/scans/bad.yaml): grid.distribution.mueth.b = 3",
    ),
    (
        {"grid": {"typo": [1]}},
        None,
        "config/scans/bad.yaml: grid: Additional properties are not allowed ('typo' was unexpected)",
    ),
]


@pytest.mark.parametrize("scan, base_edit, message", BAD_KEYS, ids=[str(i) for i in range(len(BAD_KEYS))])
def test_an_error_names_the_key_and_the_file_it_came_from(config_dir, scan, base_edit, message):
    if base_edit is not None:
        base = yaml.safe_load((config_dir / "config.yaml").read_text())
        (config_dir / "config.yaml").write_text(yaml.safe_dump(merge_override(base, base_edit), sort_keys=False))
    _write(config_dir, "bad", scan)
    with pytest.raises(ConfigError) as error:
        check_runs({"scan": "bad"}, config_dir, SCHEMA)
    assert str(error.value).startswith(message), str(error.value)


def test_the_base_config_must_exist_and_parse(config_dir):
    _write(config_dir, "short", {"grid": {"mu": [1.0]}})
    (config_dir / "config.yaml").write_text("grid: [1,\n")
    with pytest.raises(ConfigError, match=re.escape("config/config.yaml: line 2")):
        selected_runs({"scan": "short"}, config_dir)
    (config_dir / "config.yaml").unlink()
    with pytest.raises(ConfigError, match=re.escape("config/config.yaml: not found; every scan is merged onto it")):
        selected_runs({"scan": "short"}, config_dir)
