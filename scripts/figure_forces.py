"""Rule figure_forces: the run's force distributions with their sample histograms."""

from pathlib import Path

from stickslip.io import read_dataset, start_log
from stickslip.plotting import figure_forces, save_figure

start_log(snakemake.log[0])
save_figure(figure_forces([read_dataset(path) for path in snakemake.input]), Path(snakemake.output.pdf).with_suffix(""))
