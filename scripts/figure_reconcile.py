"""Rule figure_reconcile: each constant against the readings."""

from pathlib import Path

from stickslip.figures.scans import figure_reconcile
from stickslip.figures.style import save_figure
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset

start_log(snakemake.log[0])
save_figure(figure_reconcile(read_dataset(snakemake.input[0])), Path(snakemake.output.pdf).with_suffix(""))
