"""Rule flows: a chute, plane shear and a vertical chute under every wall condition; flows.nc, flows.md, figures."""

from pathlib import Path

from stickslip.figures.flows import flow_figures
from stickslip.figures.style import save_figures
from stickslip.flows.product import flows_dataset, run_law
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset, write_dataset
from stickslip.reports.flows import flows_markdown
from stickslip.storage import write_text

log = start_log(snakemake.log[0])
settings = snakemake.params.settings
law = run_law(snakemake.input.law, settings["curve"])
flows = flows_dataset(law, settings, source=snakemake.input.law)
write_dataset(flows, snakemake.output.netcdf, writer=f"Snakemake rule {snakemake.rule} (scripts/flows.py)")
# The report and the figures show what flows.nc holds: they are made from the file just written.
written = read_dataset(snakemake.output.netcdf)
write_text(flows_markdown(written), snakemake.output.markdown)
stems = {name: Path(getattr(snakemake.output, f"{name}_pdf")).with_suffix("") for name in flow_figures(written)}
for path in save_figures(flow_figures(written), stems):
    log.info("wrote %s", path)
