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


def test_the_schema_check_is_snakemakes(tmp_path):
    """The check the runs get (read once, defaults copied) fills and refuses as ``snakemake.utils.validate`` does."""
    from snakemake.utils import validate

    from stickslip.workflow.config_files import config_schema, describe_schema_error, validate_config

    schema = REPO / "config/schema.yaml"
    edit, _ = BAD_CONFIGS[1]
    bad = yaml.safe_load((REPO / "config/test.yaml").read_text())
    edit(bad)
    for config in (yaml.safe_load((REPO / "config/test.yaml").read_text()), bad):
        checked = []
        for check in (validate, validate_config):
            filled = yaml.safe_load(yaml.safe_dump(config))
            try:
                check(filled, str(schema))
                refusal = None
            except Exception as error:
                refusal = describe_schema_error(error, config_schema(schema))
            checked.append((list(filled), filled, refusal))  # the keys' order too: rules compare reprs
        assert checked[0] == checked[1]
        assert (checked[0][2] is None) == (config is not bad)
    # A default is the run's own: changing it leaves the schema's, and the next run's, as they were.
    default = list(config_schema(schema)["properties"]["grid"]["properties"]["T"]["default"])
    first, second = {"name": "x"}, {"name": "x"}
    validate_config(first, schema)
    first["grid"]["T"].append(0.99)
    validate_config(second, schema)
    assert second["grid"]["T"] == default == config_schema(schema)["properties"]["grid"]["properties"]["T"]["default"]
