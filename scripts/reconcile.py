"""Rule reconcile: every curve of a run under every reading, the readings ranked against the paper's constants."""

from stickslip import provenance
from stickslip.analysis.reconciliation.product import readings_csv, readings_dataset
from stickslip.analysis.reconciliation.reconcile import reconcile_run, run_curves
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset, write_dataset
from stickslip.reports.reconciliation import reconcile_html, reconcile_report
from stickslip.storage import write_json, write_text

log = start_log(snakemake.log[0])
dataset = read_dataset(snakemake.input.dataset)
curve_records = run_curves(dataset, snakemake.params.fit, snakemake.params.settings)
log.info("%d curves, %d fits", len(curve_records), sum(len(curve["fits"]) for curve in curve_records))
write_json(curve_records, snakemake.output.curves)
result = reconcile_run(
    curve_records, dataset, snakemake.params.fit, snakemake.params.settings, run=snakemake.wildcards.run
)
log.info("best reading: %s", result["headline"]["best"])
write_json(result["summary"] | {"provenance": provenance.attributes()}, snakemake.output.json)
write_text(reconcile_report(result), snakemake.output.markdown)
write_text(reconcile_html(result), snakemake.output.html)
write_text(readings_csv(result["ranked"]), snakemake.output.csv)
readings = readings_dataset(result["ranked"], run=snakemake.wildcards.run, settings=result["settings"])
readings.attrs.update(provenance.attributes())
write_dataset(readings, snakemake.output.netcdf, writer=f"Snakemake rule {snakemake.rule} (scripts/reconcile.py)")
