"""Rule limits: local exponents, eq1's T' -> 1 limit, eq1 against the limits law."""

from stickslip.analysis.limits import analyse_run
from stickslip.analysis.limits_product import limits_dataset, to_json
from stickslip.provenance import attributes
from stickslip.reports.limits import limits_markdown
from stickslip.storage import read_dataset, start_log, write_dataset, write_json, write_text

log = start_log(snakemake.log[0])
ds = read_dataset(snakemake.input[0])
result = analyse_run(ds, snakemake.params.settings)
write_json(to_json(result) | {"provenance": attributes()}, snakemake.output.json)
write_text(limits_markdown(result), snakemake.output.markdown)
write_dataset(
    limits_dataset(result, snakemake.params.settings),
    snakemake.output.netcdf,
    writer=f"Snakemake rule {snakemake.rule} (scripts/limits.py)",
)
for curve in result["curves"]:
    log.info(
        "%s: k = %s, first local exponent of V' = %.4g",
        curve["label"],
        curve["small_force"]["k"],
        curve["local_exponents"]["velocity"][0],
    )
