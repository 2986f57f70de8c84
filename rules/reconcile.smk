# The reconciliation with the paper: every curve of a run (force
# normalisation, integrator) under every estimator, T' grid, window and fit
# convention, ranked on point estimates by how many of the paper's constants
# it reproduces; only the readings the reports show are bootstrapped (in the
# reconcile rule, which reads the replicas from the dataset).


rule reconcile:
    """Every curve's point fits, the readings ranked against the paper's constants, the reported ones bootstrapped."""
    input:
        dataset="results/{run}/dataset.nc",
        stamp=config_stamp("reconcile"),
        code=code_stamp("reconcile"),
    output:
        markdown="results/{run}/reconcile.md",
        # reconcile.md as a page of the HTML report (snakemake --report).
        html=report(
            "results/{run}/reconcile.html",
            caption="../report/reconcile.rst",
            category="{run}",
            subcategory="reconciliation",
        ),
        json="results/{run}/reconcile.json",
        csv="results/{run}/reconcile.csv",
        netcdf="results/{run}/reconcile.nc",
        curves="results/{run}/reconcile/curves.json",
    log:
        "results/logs/{run}/reconcile.log",
    benchmark:
        "results/benchmarks/{run}/reconcile.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        fit=lambda w: run_config(w)["fit"],
        settings=lambda w: run_config(w)["reconcile"],
        code=CODE["reconcile"],
    script:
        "../scripts/reconcile.py"


rule figure_reconcile:
    """Each constant against the readings, at each reading's best mu, with the paper's rounding."""
    input:
        "results/{run}/reconcile.nc",
        code=code_stamp("figure_reconcile"),
    output:
        pdf=report(
            "results/{run}/figures/reconcile_constants.pdf",
            caption="../report/reconcile_constants.rst",
            category="{run}",
            subcategory="reconciliation (PDF)",
        ),
        png=report(
            "results/{run}/figures/reconcile_constants.png",
            caption="../report/reconcile_constants.rst",
            category="{run}",
            subcategory="reconciliation",
        ),
    log:
        "results/logs/{run}/figure_reconcile.log",
    benchmark:
        "results/benchmarks/{run}/figure_reconcile.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        code=CODE["figure_reconcile"],
    script:
        "../scripts/figure_reconcile.py"
