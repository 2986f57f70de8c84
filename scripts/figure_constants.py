"""Rule figure_constants: the fitted constants along one scan axis."""

from pathlib import Path

from stickslip.figures.scans import figure_constants
from stickslip.figures.style import save_figure
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset

start_log(snakemake.log[0])
figure = figure_constants(read_dataset(snakemake.input[0]), snakemake.wildcards.axis)
save_figure(figure, Path(snakemake.output.pdf).with_suffix(""))
