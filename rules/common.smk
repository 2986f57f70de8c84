# What the rules share: the runs of this call, their point paths, and the
# functions that turn a job's wildcards into its inputs, parameters and sizes.

import json
import os
import sys
from types import SimpleNamespace

from snakemake.logging import logger as snakemake_logger

from stickslip.workflow.configuration import call_config, runs_and_reasons
from stickslip.workflow.console import finished_run
from stickslip.workflow.products import FIGURES, figure_inputs
from stickslip.workflow.products import run_products as products_of_run
from stickslip.workflow.console import install as install_console
from stickslip.workflow.free_text import digest_free_text
from stickslip.products.integrity import point_states, redate_future, write_points_record
from stickslip.storage import write_text
from stickslip.workflow.planning import (
    batch_seconds,
    batches,
    call_id,
    check_budget,
    check_grid_sizes,
    describe,
    max_cpu_hours,
    plan,
    request,
    run_jobs,
    time_limit_minutes,
)
from stickslip.provenance import (
    check_config_stamps,
    code_digest,
    dry_run,
    executes_locally,
    lock_dir_of,
    option_values,
    refresh_config_stamps,
)
from stickslip.forces.tables import store_table, table_path

# A --configfile merges as a scan does: a null removes the key.
CALL_CONFIG = call_config(config, workflow.config_settings.configfiles, workflow.config_settings.config)
RUNS, RUN_REASONS = runs_and_reasons(
    CALL_CONFIG,
    Path(workflow.basedir) / "config",
    Path(workflow.basedir) / "config/schema.yaml",
    workflow.config_settings.configfiles,
)
# Each script-running rule gets code=CODE[its script] among its params, so that
# an edit of any package module the script loads, directly or not, reruns it;
# and, but simulate (its points record their code), the stamp of its code in
# each run (code_stamp), so that the products know what code made them even
# without Snakemake's records (.snakemake/). A new rule's script goes here.
SCRIPTS = Path(workflow.basedir) / "scripts"
RULE_SCRIPTS = (
    "forces",
    "simulate",
    "aggregate",
    "trace",
    "fit",
    "compare",
    "resolved_config",
    "figures",
    "summary",
    "figure_constants",
    "figure_coulomb_limit",
    "limits",
    "reconcile",
    "figure_reconcile",
    "wall_law",
    "phases",
    "flows",
    "flows_figures",
)
CODE = {script: code_digest(SCRIPTS / f"{script}.py") for script in RULE_SCRIPTS}
# A dry run changes nothing: Snakemake knows it is one only after reading
# this file, so the command line tells.
DRY_RUN = dry_run(sys.argv[1:])


def kept(path):
    """Whether an input this file writes before the jobs (a stamp, a table, a request) is an input of this call.

    A dry run writes none, and leaves out one that is not there yet: what
    depends on it is then missing too (or was made before it existed), and
    runs anyway.
    """
    return not DRY_RUN or Path(path).exists()


def written(path):
    """``path`` as an input if :func:`kept`, else none."""
    return path if kept(path) else []


# Compact specs: an empirical density's table is stored apart, once, under
# its sha256 (stickslip.forces.tables); the params, the stamps and the products
# carry the sha256. The name is the content: its time tells nothing.
SPEC_OF_ID = {
    grid.distribution_ids[label]: distribution.compact_spec
    for _, grid in RUNS.values()
    for label, distribution in grid.distributions.items()
}
if workflow.is_main_process and not DRY_RUN:
    for _, _grid in RUNS.values():
        for _distribution in _grid.distributions.values():
            store_table(_distribution, "results")


def table_inputs(*specs):
    """The table files the compact specs name; ancient, as their names are their content and their times tell nothing."""
    return [ancient(path) for path in map(table_path, specs) if path is not None and kept(path)]


def run_config(wildcards):
    return RUNS[wildcards.run][0]


def run_grid(wildcards):
    return RUNS[wildcards.run][1]


def run_products(name):
    """Every product of one run (stickslip.workflow.products.run_products): what `rule all` asks for."""
    return [path for files in RUN_PRODUCTS[name].values() for path in files]


# Each run's products, by the job that makes them.
RUN_PRODUCTS = {name: products_of_run(name, config_, grid) for name, (config_, grid) in RUNS.items()}


# Points are the unit of identity and caching (one file each, shared by the
# runs that name it); batches are the unit of scheduling: one simulate job
# simulates many points (stickslip.workflow.planning.batches). Where Snakemake plans,
# the points still to simulate (missing, or written by other simulation code:
# their checksum files tell, stickslip.products.integrity.to_simulate; a truncated one
# is refused here, before any job) are cut into batches; each batch's request
# (its points) is written for a cluster job, which reads this file again.
SIMULATION_CODE = CODE["simulate"]


if workflow.is_main_process:
    try:
        _cores = workflow.cores
    except Exception:  # a dry run without --cores
        _cores = os.cpu_count() or 1
    _threads = max(config_["simulate"]["threads"] for config_, _ in RUNS.values())
    # Snakemake parses this file before it sets up its executor: the command line and profiles tell.
    _local = executes_locally(sys.argv[1:], workflow_profile=str(Path(workflow.basedir) / "profiles/default"))
    _batching = dict(
        slots=max(1, _cores // _threads) if _local else workflow.nodes,
        batch_seconds=batch_seconds(CALL_CONFIG, _local, "call config"),
        strict=not _local,
    )
    # Before the points are listed: a grid of 10^6 points takes a minute and a gigabyte to list.
    check_grid_sizes({name: grid for name, (_, grid) in RUNS.items()}, **_batching, source="call config")
# Each run's points and their files, in grid order: built once, as planning a
# scan of 10^4 points asks for them several times.
RUN_POINTS = {name: grid.points() for name, (_, grid) in RUNS.items()}
RUN_POINT_FILES = {name: [f"results/{point.path}" for point in points] for name, points in RUN_POINTS.items()}
POINT_PATHS = {path: point for name in RUNS for path, point in zip(RUN_POINT_FILES[name], RUN_POINTS[name])}
BATCHES = {}
BATCH_OF = {}
# This call's own name, in each batch request it writes (stickslip.workflow.planning.request).
CALL = call_id()
if workflow.is_main_process:
    _needed, FINISHED = point_states(POINT_PATHS, SIMULATION_CODE)
    _needed = {str(path) for path in _needed}
    # Each run's points in batches of their own (a point two runs share, in
    # the first's), so that a run's dataset and products can be made while
    # another run's points are still simulated.
    for _name in RUNS:
        _points = [point for point, path in zip(RUN_POINTS[_name], RUN_POINT_FILES[_name]) if path in _needed]
        _needed -= set(RUN_POINT_FILES[_name])
        for _batch in batches(_points, **_batching, code=SIMULATION_CODE, prefix=f"{_name}-"):
            BATCHES[_batch.name] = _batch
    BATCH_OF = {f"results/{point.path}": name for name, batch in BATCHES.items() for point in batch.points}


def points_record(name):
    """The list of a run's points that no batch of this call simulates, and their checksums."""
    return f"results/{name}/points.txt"


# Each run's finished points, in one file its dataset waits for (write_points_record).
RECORDED_RUNS = set()
if workflow.is_main_process:
    for _name in RUNS:
        _done = {path: FINISHED[path] for path in RUN_POINT_FILES[_name] if path not in BATCH_OF}
        _pending = len(_done) < len(RUN_POINT_FILES[_name])
        if write_points_record(_done, points_record(_name), f"results/{_name}/dataset.nc", pending=_pending):
            RECORDED_RUNS.add(_name)
        if _pending and not DRY_RUN:
            # Its dataset is made again: dated ahead, it would look newer than this call's batch requests.
            redate_future(f"results/{_name}/dataset.nc")


def batch_request(wildcards):
    """A batch's points (paths) and estimated seconds: planned here, or read from its request (a cluster job)."""
    if wildcards.batch in BATCHES:
        batch = BATCHES[wildcards.batch]
        return request(batch, CALL)
    return json.loads(Path(f"results/batches/{wildcards.batch}.request.json").read_text())


def batch_specs(wildcards):
    """Distribution id -> compact spec, for the distributions a batch's points name."""
    ids = sorted({POINT_PATHS[path].distribution for path in batch_request(wildcards)["points"]})
    return {id_: SPEC_OF_ID[id_] for id_ in ids}


def point_inputs(wildcards):
    """What a run's dataset waits for: the list of its finished points, and the request and record of each batch that simulates one of the others."""
    inputs = [points_record(wildcards.run)] if wildcards.run in RECORDED_RUNS else []
    for path in RUN_POINT_FILES[wildcards.run]:
        if path in BATCH_OF:
            request_file = f"results/batches/{BATCH_OF[path]}.request.json"
            inputs += [request_file] if kept(request_file) else []
            inputs += [f"results/batches/{BATCH_OF[path]}.json"]
    return list(dict.fromkeys(inputs))


# The cost of this call, printed before any job; past max_cpu_hours it is refused.
# Jobs are counted as Snakemake's table counts them: rule all among them, unless --until.
_until = option_values(sys.argv[1:], "--until")
PLAN = plan(
    len(POINT_PATHS),
    list(BATCHES.values()),
    sum(
        run_jobs(
            RUN_PRODUCTS[name],
            figure_inputs(name, *RUNS[name]),
            any(path in BATCH_OF for path in RUN_POINT_FILES[name]),
            until=_until,
        )
        for name in RUNS
    ),
    all_job=not _until,
)
if workflow.is_main_process:
    print(
        describe(PLAN, {name: grid.describe_curves() for name, (_, grid) in RUNS.items()}, RUN_REASONS),
        file=sys.stderr,
    )
check_budget(PLAN, max_cpu_hours(CALL_CONFIG, "call config"), "call config")
# Each batch's request: its points, for its job (a cluster job reads this file
# again, and the request). Written at every call that plans it, a dry run
# too, and newer than the datasets of its points' runs, which are out of date
# (a point of theirs is missing or stale): Snakemake runs a job whose output
# is missing only for a job that needs to run, so a run's dataset waits for
# the request as well as the record. A record an earlier call left for the
# same batch no longer holds. The request names this call (CALL): one an earlier
# call wrote for the same points held other bytes, and Snakemake passes over an
# input that is newer but holds the bytes it held when the dataset was last made.
# A dry run writes the requests only where a dataset that waits for them is
# there (they make it rerun); it removes no record.
if workflow.is_main_process:
    _waiting = {}  # batch -> the runs whose datasets wait for it
    for _name in RUNS:
        for _path in RUN_POINT_FILES[_name]:
            if _path in BATCH_OF:
                _waiting.setdefault(BATCH_OF[_path], set()).add(_name)
    for _name, _batch in BATCHES.items():
        if DRY_RUN and not any(Path(f"results/{run}/dataset.nc").exists() for run in _waiting[_name]):
            continue
        if not DRY_RUN:
            Path(f"results/batches/{_name}.json").unlink(missing_ok=True)
        write_text(json.dumps(request(_batch, CALL)) + "\n", Path(f"results/batches/{_name}.request.json"))


def simulate_minutes(wildcards):
    """SLURM time limit of a batch's job (stickslip.workflow.planning.time_limit_minutes)."""
    return time_limit_minutes(batch_request(wildcards)["seconds"])


def dataset_config(wildcards):
    """The part of a run's config that defines its dataset (fit and figure settings do not)."""
    # `stream` only where the run sets it: a run without it keeps its stamp.
    config_ = run_config(wildcards)
    return {key: config_[key] for key in ("name", "description", "grid", "stream") if key in config_}


def stream_setting(wildcards):
    """{"stream": N} for a run on a force stream other than 1, else {} (the settings as they were before streams)."""
    stream = run_grid(wildcards).stream
    return {} if stream == 1 else {"stream": stream}


def trace_settings(wildcards):
    config_, grid = RUNS[wildcards.run]
    curve = grid.curves()[0]
    return (
        curve
        | config_["trace"]
        | {"spec": grid.distributions[curve["distribution"]].compact_spec}
        | stream_setting(wildcards)
    )


def reconciliation_input(wildcards):
    """The reconciliation the run names (compare.reconciliation) as ``{"reconciliation": path}``, or nothing."""
    other = run_config(wildcards)["compare"]["reconciliation"]
    return {} if other is None else {"reconciliation": f"results/{other}/reconcile.json"}


def comparison_inputs(wildcards):
    """The run's dataset and fits, and the reconciliation it names (compare.reconciliation), if any."""
    return {
        "dataset": f"results/{wildcards.run}/dataset.nc",
        "fits": f"results/{wildcards.run}/fits.nc",
        "stamp": config_stamp("compare")(wildcards),
        "code": code_stamp("compare")(wildcards),
    } | reconciliation_input(wildcards)


def figure_outputs(name, caption):
    """A figure's PDF and PNG, both report items."""
    return {
        "pdf": report(
            f"results/{{run}}/figures/{name}.pdf", caption=caption, category="{run}", subcategory="figures (PDF)"
        ),
        "png": report(f"results/{{run}}/figures/{name}.png", caption=caption, category="{run}", subcategory="figures"),
    }


# The part of a run's configuration each product depends on, by part name:
# what its configuration stamp records, and what the rule's params hold (the
# run's description as its digest: stickslip.workflow.free_text).
CONFIG_PARTS = {
    "config": run_config,
    "dataset": dataset_config,
    "forces": lambda w: {"spec": run_grid(w).distributions[w.label].compact_spec, "forces": run_config(w)["forces"]}
    | stream_setting(w),
    "trace": trace_settings,
    "fit": lambda w: run_config(w)["fit"],
    "compare": lambda w: run_config(w)["compare"],
    "summary": lambda w: run_config(w)["summary"],
    "limits": lambda w: run_config(w)["limits"],
    "flows": lambda w: run_config(w)["flows"],
    "reconcile": lambda w: {"fit": run_config(w)["fit"], "reconcile": run_config(w)["reconcile"]},
}


def code_stamp_path(script, run):
    """The stamp of the code of ``script`` (RULE_SCRIPTS) in a run."""
    return f"results/{run}/stamps/code/{script}.json"


def config_stamp_path(part, w):
    """The stamp of the run's configuration of ``part``."""
    if part == "forces":  # one per force table
        return f"results/{w.run}/stamps/forces/{w.label}.json"
    return f"results/{w.run}/stamps/{part}.json"


def code_stamp(script):
    """Input function: the stamp of the code of ``script`` in the run (refreshed below)."""
    return lambda w: written(code_stamp_path(script, w.run))


def config_stamp(part):
    """Input function: the stamp of the run's configuration of ``part`` (refreshed below)."""
    return lambda w: written(config_stamp_path(part, w))


# Only where Snakemake plans (a cluster job reads this file again, and must not
# write), and not in a dry run. A stamp that a running call has locked is not
# rewritten: this call is refused instead.
# A concise console in a real run (stickslip.workflow.console): no per-job lines, a
# progress line with the time left about every tenth; errors in full.
if workflow.is_main_process and not DRY_RUN:
    install_console(snakemake_logger)
CONFIG_STAMPS = {}
if workflow.is_main_process:
    for _name in RUNS:
        for _part, _content in CONFIG_PARTS.items():
            if _part == "forces":
                _targets = [SimpleNamespace(run=_name, label=label) for label in RUNS[_name][1].distributions]
            else:
                _targets = [SimpleNamespace(run=_name)]
            for _w in _targets:
                CONFIG_STAMPS[config_stamp_path(_part, _w)] = _content(_w)
        for _script in (script for script in RULE_SCRIPTS if script != "simulate"):  # points record their code
            _stamp = code_stamp_path(_script, _name)
            CONFIG_STAMPS[_stamp] = {"script": f"scripts/{_script}.py", "code": CODE[_script]}
    for _stamp in refresh_config_stamps(CONFIG_STAMPS, dry_run=DRY_RUN, lock_dir=lock_dir_of(sys.argv[1:])):
        if DRY_RUN:
            print(f"stickslip: {_stamp} would change: a real run reruns what depends on it", file=sys.stderr)


# Under the lock, before any job: the stamps must still be this call's.
onstart:
    check_config_stamps(CONFIG_STAMPS)


# At the end of a successful call: where each run's main products are.
onsuccess:
    if workflow.is_main_process and not DRY_RUN:
        for _name in RUNS:
            _line = finished_run(_name, run_products(_name))
            if _line is not None:
                print(_line, file=sys.stderr)
