"""Rule phases: long exact trajectories at a few T', the durations of their stuck and sliding periods and V' while sliding."""

from stickslip import provenance
from stickslip.forces.distributions import UNMARKED_STREAM, make_distribution
from stickslip.forces.tables import read_tables
from stickslip.logs import start_log
from stickslip.netcdf import write_dataset
from stickslip.simulation.phases import phase_statistics

log = start_log(snakemake.log[0])
s = snakemake.params.settings
phases = phase_statistics(
    s["phases"]["T"],
    mu=s["mu"],
    distribution=make_distribution(s["spec"], tables=read_tables(snakemake.input.tables)),
    intervals=s["phases"]["intervals"],
    burn_in=s["burn_in"],
    seed=s["seed"],
    replica=s["replica"],
    tau=s["tau"],
    fluctuating=s["fluctuating"],
    samples_per_interval=s["phases"]["samples_per_interval"],
    stream=s.get("stream", UNMARKED_STREAM),
)
log.info("stuck periods %s, sliding periods %s", phases["stuck_periods"].values, phases["sliding_periods"].values)
phases.attrs.update(provenance.attributes())
write_dataset(phases, snakemake.output[0], writer=f"Snakemake rule {snakemake.rule} (scripts/phases.py)")
