"""Rule figure_residuals_boundary_conditions: residuals of the figure-4 Navier fits (first curve)."""

import json
from pathlib import Path

from stickslip.analysis import plot_curves
from stickslip.io import read_dataset, start_log
from stickslip.plotting import figure_residuals_boundary_conditions, save_figure

start_log(snakemake.log[0])
curve = plot_curves(read_dataset(snakemake.input.dataset), json.loads(Path(snakemake.input.fits).read_text()))[0]
save_figure(figure_residuals_boundary_conditions(curve), Path(snakemake.output.pdf).with_suffix(""))
