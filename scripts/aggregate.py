"""Rule aggregate: every point of a run into one self-describing dataset."""

from stickslip.forces.tables import read_tables
from stickslip.logs import start_log
from stickslip.netcdf import write_dataset
from stickslip.products.datasets import combine_points, read_run_points
from stickslip.products.integrity import POINTS_ATTRIBUTE, points_digest
from stickslip.simulation.grid import RunGrid
from stickslip.workflow.free_text import restore_free_text

log = start_log(snakemake.log[0])
config = restore_free_text(snakemake.params.config, snakemake.input.stamp)
grid = RunGrid(config, tables=read_tables(snakemake.input.tables))
points = read_run_points(snakemake.params.points, snakemake.threads)
ds = combine_points(points, grid, config)
# Which points, as which bytes, it is made of: the plan compares it with the points' checksums.
ds.attrs[POINTS_ATTRIBUTE] = points_digest(snakemake.params.points)
log.info("dataset %s", dict(ds.sizes))
write_dataset(ds, snakemake.output[0], writer=f"Snakemake rule {snakemake.rule} (scripts/aggregate.py)")
