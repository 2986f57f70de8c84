"""Rule reconcile_curve: one curve of a run under every estimator, T' grid and window."""

from stickslip.io import read_dataset, start_log, write_json
from stickslip.reconcile import run_curve

log = start_log(snakemake.log[0])
curve = run_curve(
    read_dataset(snakemake.input[0]), int(snakemake.wildcards.index), snakemake.params.fit, snakemake.params.settings
)
log.info("curve %s: %d fits", curve["name"], len(curve["fits"]))
write_json(curve, snakemake.output[0])
