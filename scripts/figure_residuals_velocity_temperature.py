"""Rule figure_residuals_velocity_temperature: residuals of the figure-3 fits."""

from pathlib import Path

from stickslip.analysis import curve_plot_data
from stickslip.io import read_dataset, start_log
from stickslip.plotting import figure_residuals_velocity_temperature, save_figure

start_log(snakemake.log[0])
curves = curve_plot_data(read_dataset(snakemake.input.dataset), read_dataset(snakemake.input.fits))
save_figure(figure_residuals_velocity_temperature(curves), Path(snakemake.output.pdf).with_suffix(""))
