# stickslip: reproduce and extend Artoni, Canu & Santomaso,
# "Effective boundary conditions for dense granular flows".
#
#   snakemake                               the paper's run (config/config.yaml)
#   snakemake --config scan=NAME            a scan, config/scans/NAME.yaml (scan=all: every scan)
#   snakemake --report results/report.html  the HTML report of the last run
#
# force sampling -> the parameter points, simulated in batches -> run dataset -> fits
# -> figures, comparison with the paper, scan summary. Products: results/README.md.

from pathlib import Path

from snakemake.utils import min_version

from stickslip.simulation.grid import LABEL_PATTERN, WILDCARD_CONSTRAINTS

min_version("9.0")


configfile: "config/config.yaml"


report: "report/workflow.rst"


include: "rules/common.smk"


wildcard_constraints:
    **WILDCARD_CONSTRAINTS,
    run="[a-z0-9][a-z0-9_-]*",
    # <run>-<k>of<n>-<digest> (stickslip.workflow.planning.Batch): never a request's name.
    batch="[a-z0-9][a-z0-9_-]*",
    label=LABEL_PATTERN,


# Light rules run where Snakemake runs, also on a cluster.
localrules:
    all,
    forces,
    trace,
    phases,
    aggregate,
    compare,
    figures,
    reconcile,
    figure_reconcile,
    resolved_config,
    summary,
    figure_constants,
    figure_coulomb_limit,
    wall_law,
    flows,
    flows_figures,


rule all:
    input:
        [product for name in RUNS for product in run_products(name)],


include: "rules/simulation.smk"
include: "rules/analysis.smk"
include: "rules/figures.smk"
include: "rules/summary.smk"
include: "rules/limits.smk"
include: "rules/reconcile.smk"
include: "rules/wall_law.smk"
include: "rules/flows.smk"
