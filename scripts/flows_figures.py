"""Rule flows_figures: the flows' figures (stickslip.figures.flows), drawn from flows.nc."""

from pathlib import Path

from stickslip.figures.flows import flow_figures
from stickslip.figures.style import save_figures
from stickslip.logs import start_log
from stickslip.netcdf import read_dataset

log = start_log(snakemake.log[0])
figures = flow_figures(read_dataset(snakemake.input.flows))
stems = {name: Path(getattr(snakemake.output, f"{name}_pdf")).with_suffix("") for name in figures}
for path in save_figures(figures, stems):
    log.info("wrote %s", path)
