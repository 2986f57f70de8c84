# The summary of a scan: how the fitted constants move along its axes, the
# checks of the paper's claims (mu scaling, yield stress, Coulomb limit), and
# its figures.

from stickslip.simulation.grid import CURVE_AXES


rule summary:
    """Constants along the scan's axes with intervals, and the checks the scan can make."""
    input:
        dataset="results/{run}/dataset.nc",
        fits="results/{run}/fits.nc",
        stamp=config_stamp("summary"),
        code=code_stamp("summary"),
    output:
        markdown="results/{run}/summary.md",
        json="results/{run}/summary.json",
        netcdf="results/{run}/summary.nc",
        html=report(
            "results/{run}/summary.html",
            caption="../report/summary.rst",
            category="{run}",
            subcategory="scan summary",
        ),
    log:
        "results/logs/{run}/summary.log",
    benchmark:
        "results/benchmarks/{run}/summary.tsv"
    # The curves, shared among processes (bit-identical to one process).
    threads: curve_workers
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        coulomb=lambda w: run_config(w)["summary"]["coulomb_limit"],
        code=CODE["summary"],
    script:
        "../scripts/summary.py"


rule figure_constants:
    """Each fitted constant along one scan axis, one series per value of the other axes."""
    input:
        "results/{run}/summary.nc",
        code=code_stamp("figure_constants"),
    output:
        pdf=report(
            "results/{run}/figures/constants_{axis}.pdf",
            caption="../report/constants.rst",
            category="{run}",
            subcategory="scan summary (PDF)",
        ),
        png=report(
            "results/{run}/figures/constants_{axis}.png",
            caption="../report/constants.rst",
            category="{run}",
            subcategory="scan summary",
        ),
    log:
        "results/logs/{run}/figure_constants_{axis}.log",
    benchmark:
        "results/benchmarks/{run}/figure_constants_{axis}.tsv"
    wildcard_constraints:
        # A scan axis, or the variance of each distribution along the distribution axis.
        axis="|".join((*CURVE_AXES, "distribution_variance")),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        code=CODE["figure_constants"],
    script:
        "../scripts/figure_constants.py"


rule figure_coulomb_limit:
    """<V'>(1 - T') against 1 - T' with the exact limit mu sigma^2/2."""
    input:
        "results/{run}/summary.json",
        code=code_stamp("figure_coulomb_limit"),
    output:
        pdf=report(
            "results/{run}/figures/coulomb_limit.pdf",
            caption="../report/coulomb_limit.rst",
            category="{run}",
            subcategory="scan summary (PDF)",
        ),
        png=report(
            "results/{run}/figures/coulomb_limit.png",
            caption="../report/coulomb_limit.rst",
            category="{run}",
            subcategory="scan summary",
        ),
    log:
        "results/logs/{run}/figure_coulomb_limit.log",
    benchmark:
        "results/benchmarks/{run}/figure_coulomb_limit.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        code=CODE["figure_coulomb_limit"],
    script:
        "../scripts/figure_coulomb_limit.py"
