# Fits, the comparison with the paper, and the summary of a scan.

FIT_CODE = code_digest("analysis", "fitting", "statistics", "laws")


def comparison_inputs(wildcards):
    """The run's dataset and fits, and the reconciliation it names (compare.reconciliation), if any."""
    inputs = {"dataset": f"results/{wildcards.run}/dataset.nc", "fits": f"results/{wildcards.run}/fits.nc"}
    other = run_config(wildcards)["compare"]["reconciliation"]
    if other is not None:
        inputs["reconciliation"] = f"results/{other}/reconcile.json"
    return inputs


rule fit:
    """eq1, eq2 and the Navier slip law for every curve of a run, with bootstrap intervals."""
    input:
        "results/{run}/dataset.nc",
    output:
        json="results/{run}/fits.json",
        netcdf="results/{run}/fits.nc",
    params:
        settings=lambda w: run_config(w)["fit"],
        code=FIT_CODE,
    log:
        "results/logs/{run}/fit.log",
    benchmark:
        "results/benchmarks/{run}/fit.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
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
    params:
        code=FIT_CODE,
    log:
        "results/logs/{run}/compare.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/compare.py"


rule resolved_config:
    """The run's resolved configuration (defaults filled in), for the report."""
    output:
        report("results/{run}/config.yaml", caption="../report/config.rst", category="{run}", subcategory="configuration"),
    params:
        config=run_config,
    log:
        "results/logs/{run}/resolved_config.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/resolved_config.py"
