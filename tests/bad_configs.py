"""Bad configs and what their refusal must say: checked in-process (tests/unit) and through Snakemake (tests/pipeline)."""


def _set(path, value):
    def edit(config):
        node = config
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value

    return edit


#: Bad configs and what the refusal must say. Every one is checked where the
#: Snakefile checks it (configuration.check_runs, after a YAML round trip as
#: through --configfile); a few also through Snakemake, which must stop
#: before any job: a Snakemake call costs seconds, the check alone milliseconds.
BAD_CONFIGS = [
    (_set(["grid", "colour"], [1]), "grid: Additional properties are not allowed ('colour' was unexpected)"),
    (_set(["grid", "T"], [0.5, 1.0]), "grid.T.1 = 1.0: 1.0 is greater than or equal to the maximum of 1"),
    (_set(["grid", "T"], [-0.1, 0.5]), "grid.T.0 = -0.1: -0.1 is less than the minimum of 0"),
    (_set(["grid", "mu"], [0]), "grid.mu.0 = 0: 0 is less than the minimum of 1e-06"),
    (_set(["grid", "replicas"], [1]), "grid.replicas.0 = 1: 1 is less than the minimum of 2"),
    (_set(["grid", "intervals"], ["many"]), "grid.intervals.0 = 'many': 'many' is not of type 'integer'"),
    (_set(["grid", "distribution"], {"mueth": {"family": "mueth", "b": 1.5}}), "grid.distribution.mueth.b = 1.5"),
    (
        _set(["grid", "distribution"], {"cut": {"family": "exponential", "truncate": [40, 50]}}),
        "no probability mass",
    ),
    (_set(["fit", "T_min"], 0.9), "fit.T_min/T_max"),
    # The readings of the paper's method are refused by name too.
    (_set(["grid", "integrator"], ["euler-0"]), "grid.integrator[0] = 'euler-0'"),
    (_set(["grid", "integrator"], ["runge-kutta"]), "grid.integrator.0 = 'runge-kutta'"),
    (_set(["fit", "estimator"], "median"), "fit.estimator = 'median'"),
    (
        _set(["grid", "distribution"], {"m": {"family": "mueth", "normalisation": "by-eye"}}),
        "grid.distribution.m.normalisation = 'by-eye'",
    ),
    (
        _set(["reconcile"], {"enabled": True, "T_grids": {"coarse": [0.2, 0.4, 0.5, 0.8]}}),
        "reconcile.T_grids.coarse = [0.2, 0.4, 0.5, 0.8]: [0.5] not in grid.T",
    ),
    (_set(["reconcile"], {"enabled": True, "estimators": ["time", "mode"]}), "reconcile.estimators.1 = 'mode'"),
    (_set(["compare"], {"reconciliation": "nonesuch"}), "compare.reconciliation = 'nonesuch'"),
    # A seed no NetCDF attribute can hold, and NaN
    # (YAML's .nan), which JSON Schema's bounds let through. More cases,
    # checked in-process, in tests/unit/test_robustness.py.
    (_set(["grid", "seed"], [2**70]), f"grid.seed.0 = {2**70}: {2**70} is greater than the maximum"),
    (_set(["grid", "T"], [0.2, float("nan")]), "grid.T.1 = nan: must be a finite number"),
    (_set(["trace", "T"], float("nan")), "trace.T = nan: must be a finite number"),
]


#: Through Snakemake: a schema error, and a NaN (YAML's .nan) through
#: Snakemake's own YAML loader. (Whatever the Snakefile's check refuses, a
#: distribution that cannot be built among them, it refuses the same way.)
BAD_CONFIGS_THROUGH_SNAKEMAKE = [BAD_CONFIGS[0], BAD_CONFIGS[-1]]
