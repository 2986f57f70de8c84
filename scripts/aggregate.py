"""Rule aggregate: every point of a run into one self-describing dataset."""

from stickslip.datasets import combine_points
from stickslip.grid import RunGrid
from stickslip.integrity import read_verified_point
from stickslip.io import start_log, write_dataset

log = start_log(snakemake.log[0])
config = snakemake.params.config
ds = combine_points([read_verified_point(path) for path in snakemake.input.points], RunGrid(config), config)
log.info("dataset %s", dict(ds.sizes))
write_dataset(ds, snakemake.output[0], writer=f"Snakemake rule {snakemake.rule} (scripts/aggregate.py)")
