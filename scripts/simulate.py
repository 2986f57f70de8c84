"""Rule simulate: one parameter point (every replica at one T') to NetCDF, replicas on the rule's threads."""

import logging
import os
import time

from stickslip import provenance
from stickslip.forces import make_distribution
from stickslip.grid import Point
from stickslip.integrity import write_checksum
from stickslip.io import start_log, write_numeric_dataset
from stickslip.simulation import simulate_dict
from stickslip.tables import read_tables

log = start_log(snakemake.log[0])
point = Point.from_wildcards(snakemake.wildcards)
log.info("point %s, %d threads", point, snakemake.threads)
start = time.perf_counter()
point_dataset = simulate_dict(
    [point.T],
    mu=point.mu,
    distribution=make_distribution(snakemake.params.spec, tables=read_tables(snakemake.input.tables)),
    intervals=point.intervals,
    burn_in=point.burn_in,
    replicas=point.replicas,
    seed=point.seed,
    tau=point.tau,
    fluctuating=point.fluctuating,
    integrator=point.integrator,
    threads=snakemake.threads,
    stream=point.stream,
)
elapsed = time.perf_counter() - start
log.info("%.2f s, %.3g intervals per second", elapsed, point.replicas * (point.intervals + point.burn_in) / elapsed)
point_dataset["attrs"].update(provenance.attributes())
write_numeric_dataset(
    point_dataset, snakemake.output.point, writer=f"Snakemake rule {snakemake.rule} (scripts/simulate.py)"
)
write_checksum(snakemake.output.point)

# The point is written (atomically) and the log is flushed below: end here.
# A normal exit tears the loaded modules down one by one, which took
# 1.1-1.6 s per job (when it loaded scipy and xarray too) against
# 0.03-0.09 s for os._exit (2 busy cores).
logging.shutdown()
os._exit(0)
