# The wall law of every curve, exported for continuum solvers (stickslip.wall_law).

WALL_LAW_CODE = code_digest("wall_law", "laws", "limits", "forces", "grid", "analysis", "statistics", "provenance")


# Light (well under a second per curve): runs where Snakemake runs, also on a cluster.
localrules:
    wall_law,


rule wall_law:
    """V'(T'), its inverse and theta'(V') of each curve: the simulated curve interpolated monotonically, exact limits outside."""
    input:
        dataset="results/{run}/dataset.nc",
        fits="results/{run}/fits.nc",
    output:
        netcdf="results/{run}/wall_law.nc",
        csv="results/{run}/wall_law.csv",
    params:
        code=WALL_LAW_CODE,
    log:
        "results/logs/{run}/wall_law.log",
    benchmark:
        "results/benchmarks/{run}/wall_law.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/wall_law.py"
