"""Rule compare: the paper's fitted constants beside this run's."""

import json

from stickslip.analysis.comparison.paper import compare_with_paper
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset
from stickslip.reports.comparison import comparison_html, comparison_markdown
from stickslip.storage import write_json, write_text

log = start_log(snakemake.log[0])
reconciliation = None
if "reconciliation" in snakemake.input.keys():
    reconciliation = json.loads(open(snakemake.input.reconciliation).read())["headline"]
comparison = compare_with_paper(
    read_dataset(snakemake.input.fits), read_dataset(snakemake.input.dataset), reconciliation
)
write_json(comparison, snakemake.output.json)
write_text(comparison_markdown(comparison), snakemake.output.markdown)
write_text(comparison_html(comparison), snakemake.output.html)
log.info("precision %s", comparison["precision"])
