# The exact limits of the wall law: local exponents against the small-force
# powers, eq1 at T' -> 1, and eq1 against a law that honours both limits.


rule limits:
    """Local exponents with replica-bootstrap SEs, eq1's T' -> 1 limit, eq1 against the limits law, and their figures.

    The figures are drawn by this job, from the limits dataset it writes: a
    process of their own would cost more than computing the limits again,
    which is all that a change of the figures' code costs here.
    """
    input:
        "results/{run}/dataset.nc",
        stamp=config_stamp("limits"),
        code=code_stamp("limits"),
    output:
        markdown="results/{run}/limits.md",
        json="results/{run}/limits.json",
        netcdf="results/{run}/limits.nc",
        exponents_pdf=report(
            "results/{run}/figures/local_exponents.pdf",
            caption="../report/local_exponents.rst",
            category="{run}",
            subcategory="limits (PDF)",
        ),
        exponents_png=report(
            "results/{run}/figures/local_exponents.png",
            caption="../report/local_exponents.rst",
            category="{run}",
            subcategory="limits",
        ),
        law_pdf=report(
            "results/{run}/figures/limits_law.pdf",
            caption="../report/limits_law.rst",
            category="{run}",
            subcategory="limits (PDF)",
        ),
        law_png=report(
            "results/{run}/figures/limits_law.png",
            caption="../report/limits_law.rst",
            category="{run}",
            subcategory="limits",
        ),
    log:
        "results/logs/{run}/limits.log",
    benchmark:
        "results/benchmarks/{run}/limits.tsv"
    # The curves, one per process (bit-identical to one process).
    threads: curve_workers
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        settings=lambda w: run_config(w)["limits"],
        code=CODE["limits"],
    script:
        "../scripts/limits.py"
