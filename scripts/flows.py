"""Rule flows: a chute, plane shear and a vertical chute under every wall condition; flows.nc and flows.md."""

from stickslip.flows.product import flows_dataset, run_law
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset, write_dataset
from stickslip.reports.flows import flows_markdown
from stickslip.storage import write_text

start_log(snakemake.log[0])
settings = snakemake.params.settings
law = run_law(snakemake.input.law, settings["curve"])
flows = flows_dataset(law, settings, source=snakemake.input.law)
write_dataset(flows, snakemake.output.netcdf, writer=f"Snakemake rule {snakemake.rule} (scripts/flows.py)")
# The report shows what flows.nc holds: it is made from the file just written.
write_text(flows_markdown(read_dataset(snakemake.output.netcdf)), snakemake.output.markdown)
