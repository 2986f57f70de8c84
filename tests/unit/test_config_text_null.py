"""`--config compare={reconciliation: null}` arrives as the text 'null': the error says how to drop the comparison."""

from __future__ import annotations

import copy

import pytest
import yaml
from runs import REPO

from stickslip.workflow.configuration import ConfigError, check_runs

BASE = yaml.safe_load((REPO / "config/config.yaml").read_text())


def _check(reconciliation):
    config = copy.deepcopy(BASE) | {"compare": {"reconciliation": reconciliation}}
    return check_runs(config, REPO / "config", REPO / "config/schema.yaml")


@pytest.mark.parametrize("text", ["null", "none"])
def test_null_as_text_names_the_key_and_the_configfile_remedy(text):
    with pytest.raises(ConfigError, match=r"compare\.reconciliation = .*--configfile") as error:
        _check(text)
    assert "`compare: {reconciliation: null}`" in str(error.value)


def test_an_unknown_name_gets_no_such_hint():
    with pytest.raises(ConfigError, match=r"there is no config/scans/nosuch\.yaml") as error:
        _check("nosuch")
    assert "--configfile" not in str(error.value)


def test_a_real_null_compares_with_nothing():
    assert list(_check(None)) == ["paper"]
