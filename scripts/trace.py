"""Rule trace: a short recorded trajectory (figure 2)."""

from stickslip import provenance
from stickslip.forces.distributions import UNMARKED_STREAM, make_distribution
from stickslip.forces.tables import read_tables
from stickslip.logs import start_log
from stickslip.netcdf import write_dataset
from stickslip.simulation.trajectory import trajectory

log = start_log(snakemake.log[0])
s = snakemake.params.settings
trace = trajectory(
    s["T"],
    mu=s["mu"],
    distribution=make_distribution(s["spec"], tables=read_tables(snakemake.input.tables)),
    intervals=s["intervals"],
    burn_in=s["burn_in"],
    seed=s["seed"],
    replica=s["replica"],
    tau=s["tau"],
    fluctuating=s["fluctuating"],
    samples_per_interval=s["samples_per_interval"],
    stream=s.get("stream", UNMARKED_STREAM),
)
log.info("%d samples, %d events", trace.sizes["t"], trace.sizes["event"])
trace.attrs.update(provenance.attributes())
write_dataset(trace, snakemake.output[0], writer=f"Snakemake rule {snakemake.rule} (scripts/trace.py)")
