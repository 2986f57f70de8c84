"""Rule simulate: a batch of points, curve by curve, each to its NetCDF file; the batch's record last."""

from stickslip.forces.tables import read_tables
from stickslip.logs import start_log
from stickslip.products.points import simulate_batch

log = start_log(snakemake.log[0])
log.info("batch %s: %d points, %d threads", snakemake.wildcards.batch, len(snakemake.params.points), snakemake.threads)
simulate_batch(
    snakemake.params.points,
    snakemake.params.specs,
    read_tables(snakemake.input.tables),
    threads=snakemake.threads,
    code=snakemake.params.code,
    record=snakemake.output.record,
    writer=f"Snakemake rule {snakemake.rule} (scripts/simulate.py)",
)
