# The wall law at work: steady flows under mu(I) with every wall condition (stickslip.flows).

from stickslip.flows.product import FLOW_FIGURES


rule flows:
    """A chute, plane shear and a vertical chute with no slip, Coulomb, the wall law and Navier slip; report and figures."""
    input:
        law="results/{run}/wall_law.nc",
        stamp=config_stamp("flows"),
        code=code_stamp("flows"),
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
