# Force sampling, the points' simulation in batches, and the run dataset.


def reader_workers(wildcards):
    """Cores for reading a run's points: one per READER_POINTS points, up to the call's."""
    grid = run_grid(wildcards)
    return max(1, min(workflow.cores, len(grid.curves()) * len(grid.axes["T"]) // READER_POINTS))


# Points one reading process takes at the least: below, starting it costs more than it saves.
READER_POINTS = 2000


rule forces:
    """Tabulate a force distribution of a run and histogram a large exact sample."""
    input:
        stamp=config_stamp("forces"),
        tables=lambda w: table_inputs(run_grid(w).distributions[w.label].compact_spec),
        code=code_stamp("forces"),
    output:
        "results/{run}/forces/{label}.nc",
    log:
        "results/logs/{run}/forces/{label}.log",
    benchmark:
        "results/benchmarks/{run}/forces/{label}.tsv"
    # The figures wait for it, at the end of the longest path (dataset, fits, figures).
    priority: 1
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        spec=lambda w: run_grid(w).distributions[w.label].compact_spec,
        settings=lambda w: run_config(w)["forces"] | stream_setting(w),
        code=CODE["forces"],
    script:
        "../scripts/forces.py"


rule simulate:
    """A batch of points, curve by curve: a curve's T' together on forces drawn once, one NetCDF file per point."""
    input:
        tables=lambda w: table_inputs(*batch_specs(w).values()),
    output:
        # Its points are written (and kept) curve by curve; the record, last, says the batch is done.
        record="results/batches/{batch}.json",
    log:
        "results/logs/batches/{batch}.log",
    benchmark:
        "results/benchmarks/batches/{batch}.tsv"
    # Before every other ready job: the batches are the long work, the rest waits for them.
    priority: 3
    # Replicas in parallel, bit-identical to one thread: simulate.threads, the largest over the runs.
    threads: PLAN.threads
    resources:
        mem_mb=500,
        runtime=simulate_minutes,
    params:
        points=lambda w: batch_request(w)["points"],
        n_points=lambda w: len(batch_request(w)["points"]),
        seconds=lambda w: batch_request(w)["seconds"],
        specs=batch_specs,
        code=CODE["simulate"],
    message:
        "batch {wildcards.batch}: {params.n_points} points, about {params.seconds:.0f} s of simulation"
    script:
        "../scripts/simulate.py"


rule aggregate:
    """All points of a run on named dimensions, with pooled statistics and provenance."""
    input:
        points=point_inputs,
        stamp=config_stamp("dataset"),
        tables=lambda w: table_inputs(*(d.compact_spec for d in run_grid(w).distributions.values())),
        code=code_stamp("aggregate"),
    output:
        "results/{run}/dataset.nc",
    log:
        "results/logs/{run}/aggregate.log",
    benchmark:
        "results/benchmarks/{run}/aggregate.tsv"
    # The longest path (dataset, fits, figures) before the jobs beside it, which can
    # run while it does: the trace and the force tables, then the rest.
    priority: 2
    # A large run's points are read over several processes (in order: the same dataset).
    threads: reader_workers
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        points=lambda w: PLAN.run_point_files[w.run],
        config=lambda w: digest_free_text(dataset_config(w)),
        code=CODE["aggregate"],
    script:
        "../scripts/aggregate.py"


rule trace:
    """A short recorded trajectory for figure 2."""
    input:
        stamp=config_stamp("trace"),
        tables=lambda w: table_inputs(trace_settings(w)["spec"]),
        code=code_stamp("trace"),
    output:
        "results/{run}/trace.nc",
    log:
        "results/logs/{run}/trace.log",
    benchmark:
        "results/benchmarks/{run}/trace.tsv"
    # The figures wait for it, at the end of the longest path (dataset, fits, figures).
    priority: 1
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        settings=trace_settings,
        code=CODE["trace"],
    script:
        "../scripts/trace.py"
