"""Rule reconcile: the readings of a run ranked against the paper's constants."""

import json
from pathlib import Path

from stickslip import provenance
from stickslip.io import read_dataset, start_log, write_dataset, write_json, write_text
from stickslip.reconcile import reconcile_run

log = start_log(snakemake.log[0])
curve_records = [json.loads(Path(path).read_text()) for path in snakemake.input.curves]
result = reconcile_run(
    curve_records,
    read_dataset(snakemake.input.dataset),
    snakemake.params.fit,
    snakemake.params.settings,
    run=snakemake.wildcards.run,
)
log.info("best reading: %s", result["headline"]["best"])
write_json(result["summary"] | {"provenance": provenance.attributes()}, snakemake.output.json)
write_text(result["markdown"], snakemake.output.markdown)
write_text(result["csv"], snakemake.output.csv)
result["dataset"].attrs.update(provenance.attributes())
write_dataset(
    result["dataset"], snakemake.output.netcdf, writer=f"Snakemake rule {snakemake.rule} (scripts/reconcile.py)"
)
