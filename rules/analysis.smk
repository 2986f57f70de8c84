# Fits, the comparison with the paper, and the summary of a scan.


def curve_workers(wildcards):
    """Cores for a job that takes a run's curves one per process: as many as curves, up to the call's."""
    return max(1, min(len(run_grid(wildcards).curves()), workflow.cores))


rule fit:
    """eq1, eq2 and the Navier slip law for every curve of a run, with bootstrap intervals."""
    input:
        "results/{run}/dataset.nc",
        stamp=config_stamp("fit"),
        code=code_stamp("fit"),
    output:
        json="results/{run}/fits.json",
        netcdf="results/{run}/fits.nc",
    log:
        "results/logs/{run}/fit.log",
    benchmark:
        "results/benchmarks/{run}/fit.tsv"
    # On the longest path (dataset, fits, figures): before the jobs beside it.
    priority: 2
    # The curves, one per process (bit-identical to one process).
    threads: curve_workers
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        settings=lambda w: run_config(w)["fit"],
        code=CODE["fit"],
    script:
        "../scripts/fit.py"


rule compare:
    """The paper's constants beside ours, with intervals and the mu that would match."""
    input:
        unpack(comparison_inputs),
    output:
        markdown="results/{run}/comparison.md",
        json="results/{run}/comparison.json",
        html=report(
            "results/{run}/comparison.html",
            caption="../report/comparison.rst",
            category="{run}",
            subcategory="comparison with the paper",
        ),
    log:
        "results/logs/{run}/compare.log",
    benchmark:
        "results/benchmarks/{run}/compare.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        code=CODE["compare"],
    script:
        "../scripts/compare.py"


rule resolved_config:
    """The run's resolved configuration (defaults filled in), for the report."""
    input:
        stamp=config_stamp("config"),
        code=code_stamp("resolved_config"),
    output:
        report(
            "results/{run}/config.yaml", caption="../report/config.rst", category="{run}", subcategory="configuration"
        ),
    log:
        "results/logs/{run}/resolved_config.log",
    benchmark:
        "results/benchmarks/{run}/resolved_config.tsv"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        config=lambda w: digest_free_text(run_config(w)),
        code=CODE["resolved_config"],
    script:
        "../scripts/resolved_config.py"
