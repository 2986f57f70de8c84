"""Bad configs are refused where the Snakefile checks them, naming the key (cases: tests/bad_configs.py)."""

import pytest
import yaml
from bad_configs import BAD_CONFIGS
from runs import REPO

from stickslip.workflow.configuration import ConfigError, check_runs


@pytest.mark.parametrize("edit, expected", BAD_CONFIGS)
def test_bad_config_is_refused_naming_the_key(edit, expected):
    config = yaml.safe_load((REPO / "config/test.yaml").read_text())
    edit(config)
    with pytest.raises(ConfigError) as refused:
        check_runs(yaml.safe_load(yaml.safe_dump(config)), REPO / "config", REPO / "config/schema.yaml")
    assert expected in str(refused.value)
