"""Rule figure_residuals_velocity_temperature: residuals of the figure-3 fits."""

import json
from pathlib import Path

from stickslip.analysis import plot_curves
from stickslip.io import read_dataset, start_log
from stickslip.plotting import figure_residuals_velocity_temperature, save_figure

start_log(snakemake.log[0])
curves = plot_curves(read_dataset(snakemake.input.dataset), json.loads(Path(snakemake.input.fits).read_text()))
save_figure(figure_residuals_velocity_temperature(curves), Path(snakemake.output.pdf).with_suffix(""))
