"""A user's --configfile and the YAML of every config file: refused naming the file, never written into another run.

In-process, as ``rules/common.smk`` calls them: ``call_config`` and
``runs_and_reasons``. The same through Snakemake itself is one case of
tests/pipeline/test_robust_config_pipeline.py.
"""

from __future__ import annotations

import os
import re
import shutil

import pytest
import yaml
from runs import REPO, snakemake_config

from stickslip.workflow.configuration import ConfigError, call_config, runs_and_reasons, selected_runs

CONFIG = REPO / "config"
SCHEMA = CONFIG / "schema.yaml"


def _call(files, args=None, config_dir=CONFIG):
    patches = [yaml.safe_load(path.read_text()) for path in files]  # what Snakemake read (a key twice: the last)
    merged = snakemake_config(*patches, *([args] if args else []))
    return runs_and_reasons(call_config(merged, files, args), config_dir, SCHEMA, files)


@pytest.fixture
def here(tmp_path, monkeypatch):
    """The working folder, as Snakemake's (messages name a file relative to it)."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


MINE = "grid:\n  T: [0.2, 0.4, 0.6]\n  intervals: [20000]\n  replicas: [4]\n"


# ---------------------------------------------------------------------------
# A --configfile without a name would write into results/paper/
# ---------------------------------------------------------------------------


def test_a_configfile_without_a_name_is_refused_naming_it(here):
    (here / "mine.yaml").write_text(MINE)
    with pytest.raises(ConfigError, match=r"^mine\.yaml: sets no name: a --configfile is a run of its own"):
        _call([here / "mine.yaml"])
    # Named by the file, by a second file, or by --config: its own run.
    (here / "named.yaml").write_text("name: mine\n" + MINE)
    assert list(_call([here / "named.yaml"])[0]) == ["mine"]
    (here / "name-only.yaml").write_text("name: mine\n")
    assert list(_call([here / "mine.yaml", here / "name-only.yaml"])[0]) == ["mine"]
    assert list(_call([here / "mine.yaml"], args={"name": "mine"})[0]) == ["mine"]
    # The paper's folder only when asked for by name.
    (here / "paper.yaml").write_text("name: paper\nmax_cpu_hours: 100\n")
    assert "paper" in _call([here / "paper.yaml"])[0]


def test_the_paper_run_alone_still_needs_no_name():
    runs, reasons = runs_and_reasons(snakemake_config(), CONFIG, SCHEMA)
    assert "paper" in runs and reasons["paper"] == "from config/config.yaml, the paper's run"


# ---------------------------------------------------------------------------
# A key given twice
# ---------------------------------------------------------------------------


def test_a_key_given_twice_in_a_configfile_is_refused_naming_the_key_the_file_and_the_lines(here):
    (here / "mine.yaml").write_text("name: mine\ngrid:\n  mu: [0.5]\n  T: [0.2, 0.4, 0.6]\n  mu: [0.7]\n")
    message = (
        r"^mine\.yaml: line 5, column 3: not valid YAML: key 'mu' is given twice in one mapping \(first at line 3\)"
    )
    with pytest.raises(ConfigError, match=message):
        _call([here / "mine.yaml"])


def test_a_key_given_twice_in_a_json_configfile_is_refused(here):
    (here / "mine.json").write_text('{"name": "mine", "max_cpu_hours": 1, "max_cpu_hours": 2}')
    with pytest.raises(ConfigError, match=r"^mine\.json: key 'max_cpu_hours' is given twice in one object"):
        _call([here / "mine.json"])


@pytest.fixture
def config_dir(tmp_path):
    shutil.copytree(CONFIG, tmp_path / "config", ignore=shutil.ignore_patterns("data"))
    return tmp_path / "config"


def test_a_key_given_twice_in_a_scan_or_the_base_config_is_refused(config_dir):
    (config_dir / "scans/twice.yaml").write_text("fit:\n  T_max: 0.9\nfit:\n  T_min: 0.1\n")
    with pytest.raises(ConfigError, match=r"^config/scans/twice\.yaml: line 3, column 1: .*key 'fit' is given twice"):
        selected_runs({"scan": "twice"}, config_dir)
    base = config_dir / "config.yaml"
    base.write_text(base.read_text() + "name: again\n")
    for config in ({"scan": "mu"}, {}):  # a scan's base, and the paper's run itself
        with pytest.raises(ConfigError, match=r"^config/config\.yaml: line \d+, column 1: .*key 'name' is given twice"):
            selected_runs(config, config_dir)


def test_a_merge_key_is_not_a_key_given_twice(config_dir):
    (config_dir / "scans/merged.yaml").write_text(
        "fit: &fit\n  T_max: 0.9\nlimits:\n  <<: {enabled: true, seed: 1}\n  seed: 2\n"
    )
    ((_, raw),) = selected_runs({"scan": "merged"}, config_dir)
    assert raw["limits"]["seed"] == 2 and raw["fit"]["T_max"] == 0.9


# ---------------------------------------------------------------------------
# An error in a --configfile's run names the file, not "config"
# ---------------------------------------------------------------------------


def test_an_error_in_a_configfiles_run_names_the_file_or_what_it_inherits(here):
    (here / "mine.yaml").write_text("name: mine\ngrid:\n  tau: [-1.0]\n")
    with pytest.raises(ConfigError, match=re.escape("mine.yaml: grid.tau.0 = -1.0: -1.0 is less than the minimum")):
        _call([here / "mine.yaml"])
    # A key the file does not set is the base's, inherited.
    (here / "short.yaml").write_text("name: mine\nfit: {T_max: 0.01}\n")
    with pytest.raises(ConfigError) as error:
        _call([here / "short.yaml"])
    assert str(error.value).startswith(
        "config/config.yaml (inherited by short.yaml), short.yaml: fit.T_min = 0.05 must be below fit.T_max = 0.01"
    ), str(error.value)


def test_a_configfile_given_by_an_absolute_path_outside_the_working_folder_is_named_by_it(tmp_path, here):
    elsewhere = tmp_path.parent / f"{tmp_path.name}-elsewhere.yaml"
    elsewhere.write_text(MINE)
    try:
        with pytest.raises(ConfigError, match="^" + re.escape(f"{elsewhere}: sets no name")):
            _call([elsewhere])
    finally:
        os.unlink(elsewhere)
