"""Rule figure_boundary_conditions: figure 4, for the run's first curve."""

from pathlib import Path

from stickslip.analysis import curve_plot_data, mu_2_of, mu_s_of
from stickslip.io import read_dataset, start_log
from stickslip.plotting import figure_boundary_conditions, save_figure

start_log(snakemake.log[0])
curve = curve_plot_data(read_dataset(snakemake.input.dataset), read_dataset(snakemake.input.fits))[0]
mu = curve["parameters"]["mu"]
figure = figure_boundary_conditions(
    curve,
    mu_s_ratio=mu_s_of(snakemake.params.settings) / mu,
    mu_2_ratio=mu_2_of(snakemake.params.settings) / mu,
    slip_length=curve["navier"]["slip_length"],
    T_yield=curve["navier"]["T_yield"],
)
save_figure(figure, Path(snakemake.output.pdf).with_suffix(""))
