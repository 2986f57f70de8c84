"""Rule forces: a run's force distribution tabulated, with the histogram of a large sample."""

from stickslip import provenance
from stickslip.forces.distributions import UNMARKED_STREAM, make_distribution
from stickslip.forces.tables import read_tables
from stickslip.logs import start_log
from stickslip.netcdf import write_dataset
from stickslip.products.datasets import tabulate_distribution

log = start_log(snakemake.log[0])
settings = snakemake.params.settings
table = tabulate_distribution(
    make_distribution(snakemake.params.spec, tables=read_tables(snakemake.input.tables)),
    label=snakemake.wildcards.label,
    sample_size=settings["sample_size"],
    bins=settings["bins"],
    f_max=settings["f_max"],
    seed=settings["seed"],
    stream=settings.get("stream", UNMARKED_STREAM),
)
log.info(
    "%s: mean %.6f variance %.6f; sample mean %.6f variance %.6f",
    table.attrs["distribution_label"],
    table.attrs["mean"],
    table.attrs["variance"],
    table.attrs["sample_mean"],
    table.attrs["sample_variance"],
)
table.attrs.update(provenance.attributes())
write_dataset(table, snakemake.output[0], writer=f"Snakemake rule {snakemake.rule} (scripts/forces.py)")
