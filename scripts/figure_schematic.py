"""Rule figure_schematic: figure 1."""

from pathlib import Path

from stickslip.io import start_log
from stickslip.plotting import figure_schematic, save_figure

start_log(snakemake.log[0])
save_figure(figure_schematic(), Path(snakemake.output.pdf).with_suffix(""))
