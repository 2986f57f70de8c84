"""Rule figures: the paper's figures 1-4, the residuals beside 3 and 4, the force distributions and the plots the paper implies, in one process."""

import json
from pathlib import Path

from stickslip.analysis.comparison.paper import curve_plot_data
from stickslip.analysis.fitting.curves import mu_2_of, mu_s_of
from stickslip.figures.paper import paper_figures
from stickslip.figures.style import save_figures
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset

log = start_log(snakemake.log[0])
paper_mu = None
if "reconciliation" in snakemake.input.keys():
    paper_mu = json.loads(open(snakemake.input.reconciliation).read())["headline"]["best"]["mu"]
figures = paper_figures(
    curve_plot_data(read_dataset(snakemake.input.dataset), read_dataset(snakemake.input.fits)),
    read_dataset(snakemake.input.trace),
    [read_dataset(path) for path in snakemake.input.forces],
    mu_s=mu_s_of(snakemake.params.settings),
    mu_2=mu_2_of(snakemake.params.settings),
    phases=read_dataset(snakemake.input.phases),
    paper_mu=paper_mu,
)
# Each figure's PDF and PNG share a stem: the name paper_figures gives it.
for path in save_figures(figures, {Path(path).stem: Path(path).with_suffix("") for path in snakemake.output}):
    log.info("wrote %s", path)
