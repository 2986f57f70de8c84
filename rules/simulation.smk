# Force sampling, one simulation per parameter point, and the run dataset.



rule forces:
    """Tabulate a force distribution of a run and histogram a large exact sample."""
    input:
        stamp=config_stamp("forces"),
    output:
        "results/{run}/forces/{label}.nc",
    params:
        spec=lambda w: RUNS[w.run][1].distributions[w.label].spec,
        settings=lambda w: run_config(w)["forces"] | stream_setting(w),
        code=code_digest(SCRIPTS / "forces.py"),
    log:
        "results/logs/{run}/forces/{label}.log",
    benchmark:
        "results/benchmarks/{run}/forces/{label}.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/forces.py"


rule simulate:
    """One parameter point: every replica at one T', per-replica statistics."""
    output:
        point=POINT,
        checksum=f"{POINT}.sha256",
    params:
        spec=lambda w: SPEC_OF_ID[w.distribution],
        code=code_digest(SCRIPTS / "simulate.py"),
    log:
        POINT_LOG,
    benchmark:
        POINT_BENCHMARK
    threads: 1
    resources:
        mem_mb=500,
        runtime=simulate_minutes,
    script:
        "../scripts/simulate.py"


rule aggregate:
    """All points of a run on named dimensions, with pooled statistics and provenance."""
    input:
        points=lambda w: [f"results/{point.path}" for point in run_grid(w).points()],
        stamp=config_stamp("dataset"),
    output:
        "results/{run}/dataset.nc",
    params:
        config=dataset_config,
        code=code_digest(SCRIPTS / "aggregate.py"),
    log:
        "results/logs/{run}/aggregate.log",
    benchmark:
        "results/benchmarks/{run}/aggregate.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/aggregate.py"


rule trace:
    """A short recorded trajectory for figure 2."""
    input:
        stamp=config_stamp("trace"),
    output:
        "results/{run}/trace.nc",
    params:
        settings=trace_settings,
        code=code_digest(SCRIPTS / "trace.py"),
    log:
        "results/logs/{run}/trace.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/trace.py"
