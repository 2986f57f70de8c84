# Force sampling, one simulation per parameter point, and the run dataset.


rule forces:
    """Tabulate a force distribution of a run and histogram a large exact sample."""
    input:
        stamp=config_stamp("forces"),
        tables=lambda w: table_inputs(run_grid(w).distributions[w.label].compact_spec),
    output:
        "results/{run}/forces/{label}.nc",
    log:
        "results/logs/{run}/forces/{label}.log",
    benchmark:
        "results/benchmarks/{run}/forces/{label}.tsv"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        spec=lambda w: run_grid(w).distributions[w.label].compact_spec,
        settings=lambda w: run_config(w)["forces"] | stream_setting(w),
        code=code_digest(SCRIPTS / "forces.py"),
    script:
        "../scripts/forces.py"


rule simulate:
    """One parameter point: every replica at one T', per-replica statistics."""
    input:
        tables=lambda w: table_inputs(SPEC_OF_ID[w.distribution]),
    output:
        point=POINT,
        checksum=f"{POINT}.sha256",
    log:
        POINT_LOG,
    benchmark:
        POINT_BENCHMARK
    # Replicas in parallel, bit-identical to one thread: simulate.threads, the largest over the runs.
    threads: max(config_["simulate"]["threads"] for config_, _ in RUNS.values())
    resources:
        mem_mb=500,
        runtime=simulate_minutes,
    params:
        spec=lambda w: SPEC_OF_ID[w.distribution],
        code=code_digest(SCRIPTS / "simulate.py"),
    script:
        "../scripts/simulate.py"


rule aggregate:
    """All points of a run on named dimensions, with pooled statistics and provenance."""
    input:
        points=lambda w: [f"results/{point.path}" for point in run_grid(w).points()],
        stamp=config_stamp("dataset"),
        tables=lambda w: table_inputs(*(d.compact_spec for d in run_grid(w).distributions.values())),
    output:
        "results/{run}/dataset.nc",
    log:
        "results/logs/{run}/aggregate.log",
    benchmark:
        "results/benchmarks/{run}/aggregate.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        config=lambda w: digest_free_text(dataset_config(w)),
        code=code_digest(SCRIPTS / "aggregate.py"),
    script:
        "../scripts/aggregate.py"


rule trace:
    """A short recorded trajectory for figure 2."""
    input:
        stamp=config_stamp("trace"),
        tables=lambda w: table_inputs(trace_settings(w)["spec"]),
    output:
        "results/{run}/trace.nc",
    log:
        "results/logs/{run}/trace.log",
    benchmark:
        "results/benchmarks/{run}/trace.tsv"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        settings=trace_settings,
        code=code_digest(SCRIPTS / "trace.py"),
    script:
        "../scripts/trace.py"
