"""Rule figure_dynamics: figure 2."""

from pathlib import Path

from stickslip.io import read_dataset, start_log
from stickslip.plotting import figure_dynamics, save_figure

start_log(snakemake.log[0])
save_figure(figure_dynamics(read_dataset(snakemake.input[0])), Path(snakemake.output.pdf).with_suffix(""))
