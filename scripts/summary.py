"""Rule summary: a scan's constants along its axes and the checks of the paper's claims."""

from stickslip import provenance
from stickslip.analysis.checks.summary import constants_table, summarize
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset, write_dataset
from stickslip.reports.summary import summary_html, summary_markdown
from stickslip.storage import write_json, write_text

log = start_log(snakemake.log[0])
ds = read_dataset(snakemake.input.dataset)
fits = read_dataset(snakemake.input.fits)
# The curves over the job's cores (the same summary whatever their number).
table = constants_table(ds, fits, workers=snakemake.threads)
summary = summarize(ds, fits, table, coulomb=snakemake.params.coulomb, workers=snakemake.threads)
write_json(summary, snakemake.output.json)
write_text(summary_markdown(summary), snakemake.output.markdown)
write_text(summary_html(summary), snakemake.output.html)
table.attrs.update(provenance.attributes())
write_dataset(table, snakemake.output.netcdf, writer=f"Snakemake rule {snakemake.rule} (scripts/summary.py)")
if summary["mu_scaling"] is not None:
    log.info("mu scaling holds: %s", summary["mu_scaling"]["holds"])
