# The wall law at work: steady flows under mu(I) with every wall condition
# (stickslip.flows). The figures are drawn by a job of their own, from
# flows.nc: matplotlib costs more than every flow's solve and the dataset, so
# the flows job does not wait for it, and a change of the figures' code
# redraws them without solving again.

from stickslip.workflow.products import FLOW_FIGURES


rule flows:
    """A chute, plane shear and a vertical chute with no slip, Coulomb, the wall law and Navier slip; flows.nc and flows.md."""
    input:
        law="results/{run}/wall_law.nc",
        stamp=config_stamp("flows"),
        code=code_stamp("flows"),
    output:
        netcdf="results/{run}/flows.nc",
        markdown=report("results/{run}/flows.md", caption="../report/flows.rst", category="{run}"),
    log:
        "results/logs/{run}/flows.log",
    benchmark:
        "results/benchmarks/{run}/flows.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        settings=lambda w: run_config(w)["flows"],
        code=CODE["flows"],
    script:
        "../scripts/flows.py"


rule flows_figures:
    """The flows' velocity profiles, the chute's flow rate, the Navier line and the law's gain, from flows.nc."""
    input:
        flows="results/{run}/flows.nc",
        code=code_stamp("flows_figures"),
    output:
        **{
            f"{name}_{ext}": report(
                f"results/{{run}}/figures/{name}.{ext}",
                caption="../report/flows.rst",
                category="{run}",
                subcategory="flows" if ext == "png" else "flows (PDF)",
            )
            for name in FLOW_FIGURES
            for ext in ("pdf", "png")
        },
    log:
        "results/logs/{run}/flows_figures.log",
    benchmark:
        "results/benchmarks/{run}/flows_figures.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        code=CODE["flows_figures"],
    script:
        "../scripts/flows_figures.py"
