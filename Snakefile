# stickslip: reproduce and extend Artoni, Canu & Santomaso,
# "Effective boundary conditions for dense granular flows".
#
#   snakemake                               the paper's run (config/config.yaml)
#   snakemake --config scan=NAME            a scan, config/scans/NAME.yaml (scan=all: every scan)
#   snakemake --report results/report.html  the HTML report of the last run
#
# force sampling -> one simulation per parameter point -> run dataset -> fits
# -> figures, comparison with the paper, scan summary. Products: results/README.md.

from pathlib import Path

from snakemake.utils import min_version

from stickslip.configuration import check_runs
from stickslip.grid import POINT_PATTERN, WILDCARD_CONSTRAINTS
from stickslip.provenance import code_digest

min_version("9.0")


configfile: "config/config.yaml"


report: "report/workflow.rst"


RUNS = check_runs(config, Path(workflow.basedir) / "config", Path(workflow.basedir) / "config/schema.yaml")
POINT = "results/" + POINT_PATTERN
SPEC_OF_ID = {
    grid.distribution_ids[label]: distribution.spec
    for _, grid in RUNS.values()
    for label, distribution in grid.distributions.items()
}
FIGURES = [
    "fig1_schematic",
    "fig2_dynamics",
    "fig3_velocity_temperature",
    "fig3_residuals",
    "fig4_boundary_conditions",
    "fig4_residuals",
    "forces",
]


wildcard_constraints:
    run="[a-z0-9][a-z0-9_-]*",
    label="[A-Za-z0-9_.+-]+",
    **WILDCARD_CONSTRAINTS,


# Light rules run where Snakemake runs, also on a cluster.
localrules:
    all,
    aggregate,
    compare,
    figure_schematic,
    figure_dynamics,
    figure_velocity_temperature,
    figure_boundary_conditions,
    figure_residuals_velocity_temperature,
    figure_residuals_boundary_conditions,
    figure_forces,
    reconcile,
    figure_reconcile,
    resolved_config,
    summary,
    figure_constants,
    figure_coulomb_limit,
    figure_limits,


def run_config(wildcards):
    return RUNS[wildcards.run][0]


def run_grid(wildcards):
    return RUNS[wildcards.run][1]


def run_products(name):
    config_, grid = RUNS[name]
    products = [f"results/{name}/{product}" for product in ("dataset.nc", "fits.json", "comparison.md", "config.yaml")]
    products += [f"results/{name}/wall_law.{ext}" for ext in ("nc", "csv")]
    products += expand(f"results/{name}/figures/{{figure}}.{{ext}}", figure=FIGURES, ext=["pdf", "png"])
    if grid.curve_dims or config_["summary"]["coulomb_limit"]:
        products += [f"results/{name}/summary.{ext}" for ext in ("md", "json")]
        # Against the variance too when only the distribution changes (several axes would mix up the series).
        axes = grid.curve_dims + (["distribution_variance"] if grid.curve_dims == ["distribution"] else [])
        products += expand(f"results/{name}/figures/constants_{{axis}}.{{ext}}", axis=axes, ext=["pdf", "png"])
        if config_["summary"]["coulomb_limit"]:
            products += expand(f"results/{name}/figures/coulomb_limit.{{ext}}", ext=["pdf", "png"])
    if config_["limits"]["enabled"]:
        products += [f"results/{name}/limits.{ext}" for ext in ("md", "json", "nc")]
        products += expand(f"results/{name}/figures/{{figure}}.{{ext}}", figure=["local_exponents", "limits_law"], ext=["pdf", "png"])
    if config_["reconcile"]["enabled"]:
        products += [f"results/{name}/reconcile.{ext}" for ext in ("md", "json", "csv", "nc")]
        products += expand(f"results/{name}/figures/reconcile_constants.{{ext}}", ext=["pdf", "png"])
    return products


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
