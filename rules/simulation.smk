# Force sampling, one simulation per parameter point, and the run dataset.

from stickslip.dynamics import parse_integrator

SIMULATION_CODE = code_digest("forces", "dynamics", "simulation")


def simulate_minutes(wildcards):
    """SLURM time limit: 3x the work at 10 million intervals (or 200 million Euler steps) per second, at least 5 min."""
    work = int(wildcards.intervals) * int(wildcards.replicas)
    dt = parse_integrator(wildcards.integrator)
    seconds = work / 1e7 if dt is None else work * max(1.0, float(wildcards.tau) / dt) / 2e8
    return max(5, int(3 * seconds / 60) + 1)


def dataset_config(wildcards):
    """The part of a run's config that defines its dataset (fit and figure settings do not)."""
    return {key: run_config(wildcards)[key] for key in ("name", "description", "grid")}


def trace_settings(wildcards):
    config_, grid = RUNS[wildcards.run]
    curve = grid.curves()[0]
    return curve | config_["trace"] | {"spec": grid.distributions[curve["distribution"]].spec}


rule forces:
    """Tabulate a force distribution of a run and histogram a large exact sample."""
    output:
        "results/{run}/forces/{label}.nc",
    params:
        spec=lambda w: RUNS[w.run][1].distributions[w.label].spec,
        settings=lambda w: run_config(w)["forces"],
        code=code_digest("forces", "datasets"),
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
        POINT,
    params:
        spec=lambda w: SPEC_OF_ID[w.distribution],
        code=SIMULATION_CODE,
    log:
        "results/logs/" + POINT.removeprefix("results/").removesuffix(".nc") + ".log",
    benchmark:
        "results/benchmarks/" + POINT.removeprefix("results/").removesuffix(".nc") + ".tsv"
    # Replicas in parallel, bit-identical to one thread: simulate.threads, the largest over the runs.
    threads: max(config_["simulate"]["threads"] for config_, _ in RUNS.values())
    resources:
        mem_mb=500,
        runtime=simulate_minutes,
    script:
        "../scripts/simulate.py"


rule aggregate:
    """All points of a run on named dimensions, with pooled statistics and provenance."""
    input:
        lambda w: [f"results/{point.path}" for point in run_grid(w).points()],
    output:
        "results/{run}/dataset.nc",
    params:
        config=dataset_config,
        code=code_digest("datasets", "grid", "statistics", "provenance"),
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
    output:
        "results/{run}/trace.nc",
    params:
        settings=trace_settings,
        code=SIMULATION_CODE,
    log:
        "results/logs/{run}/trace.log",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/trace.py"
