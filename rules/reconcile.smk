# The reconciliation with the paper: every curve of a run (force
# normalisation, integrator) under every estimator, T' grid, window and fit
# convention, ranked by how many of the paper's constants it reproduces.

RECONCILE_CODE = code_digest("reconcile", "analysis", "fitting", "statistics", "laws", "forces", "families", "empirical")


def reconcile_curves(wildcards):
    """The per-curve fit files of a run, one per curve of its grid."""
    n = len(run_grid(wildcards).curves())
    return [f"results/{wildcards.run}/reconcile/curve{i}.json" for i in range(n)]


rule reconcile_curve:
    """One curve under every estimator, T' grid and window: all conventions with bootstrap intervals."""
    input:
        "results/{run}/dataset.nc",
    output:
        "results/{run}/reconcile/curve{index}.json",
    wildcard_constraints:
        index="[0-9]+",
    params:
        fit=lambda w: run_config(w)["fit"],
        settings=lambda w: run_config(w)["reconcile"],
        code=RECONCILE_CODE,
    log:
        "results/logs/{run}/reconcile_curve{index}.log",
    benchmark:
        "results/benchmarks/{run}/reconcile_curve{index}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/reconcile_curve.py"


rule reconcile:
    """The readings ranked against the paper's constants, and the verdict per constant."""
    input:
        reconcile_curves,
    output:
        markdown="results/{run}/reconcile.md",
        json="results/{run}/reconcile.json",
        csv="results/{run}/reconcile.csv",
        netcdf="results/{run}/reconcile.nc",
    params:
        fit=lambda w: run_config(w)["fit"],
        settings=lambda w: run_config(w)["reconcile"],
        code=RECONCILE_CODE,
    log:
        "results/logs/{run}/reconcile.log",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/reconcile.py"


rule figure_reconcile:
    """Each constant against the readings, at each reading's best mu, with the paper's rounding."""
    input:
        "results/{run}/reconcile.nc",
    output:
        pdf="results/{run}/figures/reconcile_constants.pdf",
        png=report(
            "results/{run}/figures/reconcile_constants.png",
            caption="../report/reconcile_constants.rst",
            category="{run}",
            subcategory="reconciliation",
        ),
    params:
        code=PLOT_CODE,
    log:
        "results/logs/{run}/figure_reconcile.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/figure_reconcile.py"
