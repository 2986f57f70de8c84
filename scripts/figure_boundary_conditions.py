"""Rule figure_boundary_conditions: figure 4, for the run's first curve."""

import json
from pathlib import Path

from stickslip.analysis import mu_2_of, mu_s_of, plot_curves
from stickslip.io import read_dataset, start_log
from stickslip.plotting import figure_boundary_conditions, save_figure

start_log(snakemake.log[0])
curve = plot_curves(read_dataset(snakemake.input.dataset), json.loads(Path(snakemake.input.fits).read_text()))[0]
mu = curve["parameters"]["mu"]
figure = figure_boundary_conditions(
    curve,
    mu_s_ratio=mu_s_of(snakemake.params.settings) / mu,
    mu_2_ratio=mu_2_of(snakemake.params.settings) / mu,
    slip_length=curve["navier"]["slip_length"],
    T_yield=curve["navier"]["T_yield"],
)
save_figure(figure, Path(snakemake.output.pdf).with_suffix(""))
