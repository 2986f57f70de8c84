"""Rule figure_limits: local exponents against T', and eq1 against the limits law."""

from pathlib import Path

from stickslip.analysis.limits_product import figure_data
from stickslip.figures.scans import figure_limits_law, figure_local_exponents
from stickslip.figures.style import save_figure
from stickslip.storage import read_dataset, start_log

start_log(snakemake.log[0])
exponent_curves, law_fits, window = figure_data(read_dataset(snakemake.input[0]))
save_figure(figure_local_exponents(exponent_curves), Path(snakemake.output.exponents_pdf).with_suffix(""))
save_figure(figure_limits_law(law_fits, window), Path(snakemake.output.law_pdf).with_suffix(""))
