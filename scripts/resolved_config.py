"""Rule resolved_config: the run's resolved configuration, for the report and for people."""

import yaml

from stickslip.io import start_log, write_text

start_log(snakemake.log[0])
write_text(yaml.safe_dump(snakemake.params.config, sort_keys=False, allow_unicode=True), snakemake.output[0])
