"""Rule resolved_config: the run's resolved configuration, for the report and for people."""

import yaml

from stickslip.logs import start_log
from stickslip.storage import write_text
from stickslip.workflow.free_text import restore_free_text

start_log(snakemake.log[0])
config = restore_free_text(snakemake.params.config, snakemake.input.stamp)
write_text(yaml.safe_dump(config, sort_keys=False, allow_unicode=True), snakemake.output[0])
