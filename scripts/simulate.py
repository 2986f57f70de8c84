"""Rule simulate: one parameter point (every replica at one T') to NetCDF."""

import time

from stickslip import provenance
from stickslip.grid import Point
from stickslip.integrity import write_checksum
from stickslip.io import start_log, write_dataset
from stickslip.simulation import simulate

log = start_log(snakemake.log[0])
point = Point.from_wildcards(snakemake.wildcards)
log.info("point %s", point)
start = time.perf_counter()
ds = simulate(
    [point.T],
    mu=point.mu,
    distribution=snakemake.params.spec,
    intervals=point.intervals,
    burn_in=point.burn_in,
    replicas=point.replicas,
    seed=point.seed,
    tau=point.tau,
    fluctuating=point.fluctuating,
    integrator=point.integrator,
    stream=point.stream,
)
elapsed = time.perf_counter() - start
log.info("%.2f s, %.3g intervals per second", elapsed, point.replicas * (point.intervals + point.burn_in) / elapsed)
ds.attrs.update(provenance.attributes())
write_dataset(ds, snakemake.output.point, writer=f"Snakemake rule {snakemake.rule} (scripts/simulate.py)")
write_checksum(snakemake.output.point)
