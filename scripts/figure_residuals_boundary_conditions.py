"""Rule figure_residuals_boundary_conditions: residuals of the figure-4 Navier fits (first curve)."""

from pathlib import Path

from stickslip.analysis import curve_plot_data
from stickslip.io import read_dataset, start_log
from stickslip.plotting import figure_residuals_boundary_conditions, save_figure

start_log(snakemake.log[0])
curve = curve_plot_data(read_dataset(snakemake.input.dataset), read_dataset(snakemake.input.fits))[0]
save_figure(figure_residuals_boundary_conditions(curve), Path(snakemake.output.pdf).with_suffix(""))
