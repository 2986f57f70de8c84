# The wall law of every curve, exported for continuum solvers (stickslip.analysis.wall_law.law).


rule wall_law:
    """V'(T'), its inverse and theta'(V') of each curve: the simulated curve interpolated monotonically, exact limits outside."""
    input:
        dataset="results/{run}/dataset.nc",
        fits="results/{run}/fits.nc",
        code=code_stamp("wall_law"),
    output:
        netcdf="results/{run}/wall_law.nc",
        checksum="results/{run}/wall_law.nc.sha256",
        csv="results/{run}/wall_law.csv",
    log:
        "results/logs/{run}/wall_law.log",
    benchmark:
        "results/benchmarks/{run}/wall_law.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        code=CODE["wall_law"],
    script:
        "../scripts/wall_law.py"
