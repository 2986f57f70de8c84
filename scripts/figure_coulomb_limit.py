"""Rule figure_coulomb_limit: the approach of <V'>(1 - T') to its T' -> 1 limit."""

import json
from pathlib import Path

from stickslip.figures.scans import figure_coulomb_limit
from stickslip.figures.style import save_figure
from stickslip.logs import start_log

start_log(snakemake.log[0])
curves = json.loads(Path(snakemake.input[0]).read_text())["coulomb_limit"]
save_figure(figure_coulomb_limit(curves), Path(snakemake.output.pdf).with_suffix(""))
