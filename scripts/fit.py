"""Rule fit: the wall laws fitted to every curve of a run."""

from stickslip import provenance
from stickslip.analysis.fitting.product import run_fit_dataset
from stickslip.analysis.fitting.run_fits import fit_run
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset, write_dataset
from stickslip.storage import write_json

log = start_log(snakemake.log[0])
ds = read_dataset(snakemake.input[0])
fits = fit_run(ds, snakemake.params.settings, workers=snakemake.threads)
for curve in fits["curves"]:
    constants = curve["result"]["constants"]
    log.info("%s: %s", curve["label"], {name: round(c["estimate"], 4) for name, c in constants.items()})
write_json(fits | {"provenance": provenance.attributes()}, snakemake.output.json)
table = run_fit_dataset(fits, ds)
table.attrs.update(provenance.attributes())
write_dataset(table, snakemake.output.netcdf, writer=f"Snakemake rule {snakemake.rule} (scripts/fit.py)")
