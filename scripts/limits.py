"""Rule limits: local exponents, eq1's T' -> 1 limit, eq1 against the limits law, and their two figures."""

from pathlib import Path

from stickslip.analysis.checks.limits import analyse_run
from stickslip.analysis.checks.limits_product import figure_data, limits_dataset, to_json
from stickslip.figures.scans import figure_limits_law, figure_local_exponents
from stickslip.figures.style import save_figure
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset, write_dataset
from stickslip.provenance import attributes
from stickslip.reports.limits import limits_markdown
from stickslip.storage import write_json, write_text

log = start_log(snakemake.log[0])
ds = read_dataset(snakemake.input[0])
result = analyse_run(ds, snakemake.params.settings, workers=snakemake.threads)
write_json(to_json(result) | {"provenance": attributes()}, snakemake.output.json)
write_text(limits_markdown(result), snakemake.output.markdown)
limits = limits_dataset(result, snakemake.params.settings)
write_dataset(limits, snakemake.output.netcdf, writer=f"Snakemake rule {snakemake.rule} (scripts/limits.py)")
for curve in result["curves"]:
    log.info(
        "%s: k = %s, first local exponent of V' = %.4g",
        curve["label"],
        curve["small_force"]["k"],
        curve["local_exponents"]["velocity"][0],
    )
# The figures show what limits.nc holds: they are drawn from the dataset just written.
exponent_curves, law_fits, window = figure_data(limits)
save_figure(figure_local_exponents(exponent_curves), Path(snakemake.output.exponents_pdf).with_suffix(""))
save_figure(figure_limits_law(law_fits, window), Path(snakemake.output.law_pdf).with_suffix(""))
