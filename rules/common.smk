# What the rules share: the plan of this call (stickslip.workflow.call_plan),
# which decides what runs and why, and the functions that turn a job's
# wildcards into its inputs, parameters and sizes from it.

import os
import sys

from snakemake.logging import logger as snakemake_logger

from stickslip.workflow.call_plan import CallPlan, rule_code_digests
from stickslip.workflow.configuration import call_config
from stickslip.workflow.console import finished_run
from stickslip.workflow.console import install as install_console
from stickslip.workflow.free_text import digest_free_text
from stickslip.workflow.planning import time_limit_minutes
from stickslip.workflow.products import FIGURES
from stickslip.workflow.snakemake_call import dry_run, executes_locally, lock_dir_of, option_values
from stickslip.workflow.stamps import check_config_stamps

# Snakemake reads this file before it sets up its executor: the command line
# and the profiles tell whether this is a dry run and where jobs run.
DRY_RUN = dry_run(sys.argv[1:])
try:
    _cores = workflow.cores
except Exception:  # a dry run without --cores
    _cores = os.cpu_count() or 1
_local = executes_locally(sys.argv[1:], workflow_profile=str(Path(workflow.basedir) / "profiles/default"))
CODE = rule_code_digests(Path(workflow.basedir) / "scripts")
PLAN = CallPlan(
    # A --configfile merges as a scan does: a null removes the key.
    call_config(config, workflow.config_settings.configfiles, workflow.config_settings.config),
    CODE,
    configfiles=workflow.config_settings.configfiles,
    workflow_dir=workflow.basedir,
    cores=_cores,
    local=_local,
    # The cluster jobs Snakemake keeps submitted: the batches that run at once.
    nodes=1 if _local or not workflow.is_main_process else workflow.nodes,
    dry_run=DRY_RUN,
    until=option_values(sys.argv[1:], "--until"),
    # A cluster job reads this file again: it plans nothing and writes nothing.
    main_process=workflow.is_main_process,
)
RUNS = PLAN.runs

if workflow.is_main_process:
    print(PLAN.line(), file=sys.stderr)
    if DRY_RUN:
        PLAN.write_for_dry_run()  # only where a dataset is out of date: else Snakemake lists no job
        for _note in PLAN.dry_run_notes():
            print(_note, file=sys.stderr)
    else:
        # A concise console (stickslip.workflow.console): no per-job lines, a
        # progress line with the time left about every tenth; errors in full.
        install_console(snakemake_logger)
        PLAN.write_before_jobs(lock_dir=lock_dir_of(sys.argv[1:]))


def run_config(wildcards):
    return PLAN.runs[wildcards.run][0]


def run_grid(wildcards):
    return PLAN.runs[wildcards.run][1]


def run_products(name):
    """Every product of one run (stickslip.workflow.products.run_products): what `rule all` asks for."""
    return PLAN.product_files(name)


def table_inputs(*specs):
    """The table files the compact specs name; ancient, as their names are their content and their times tell nothing."""
    return [ancient(path) for path in PLAN.table_inputs(*specs)]


def kept(path):
    """``path`` as an input, unless a dry run leaves it out (stickslip.workflow.call_plan.CallPlan.kept)."""
    return path if PLAN.kept(path) else []


def config_stamp(part):
    """Input function: the stamp of the run's configuration of ``part`` (stickslip.workflow.call_plan.CONFIG_PARTS)."""
    return lambda w: kept(PLAN.stamp_path(part, w.run, w.label if part == "forces" else None))


def code_stamp(script):
    """Input function: the stamp of the code of ``script`` in the run."""
    return lambda w: kept(PLAN.code_stamp_path(script, w.run))


def point_inputs(wildcards):
    """What a run's dataset waits for: its points record, and the batches that simulate its other points."""
    return PLAN.dataset_inputs(wildcards.run)


def batch_request(wildcards):
    return PLAN.batch_request(wildcards.batch)


def batch_specs(wildcards):
    return PLAN.batch_specs(wildcards.batch)


def simulate_minutes(wildcards):
    """SLURM time limit of a batch's job (stickslip.workflow.planning.time_limit_minutes)."""
    return time_limit_minutes(batch_request(wildcards)["seconds"])


def stream_setting(wildcards):
    return PLAN.stream_setting(wildcards.run)


def dataset_config(wildcards):
    return PLAN.part("dataset", wildcards.run)


def trace_settings(wildcards):
    return PLAN.part("trace", wildcards.run)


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


# Under the lock, before any job: the stamps must still be this call's.
onstart:
    check_config_stamps(PLAN.stamps)


# At the end of a successful call: where each run's main products are.
onsuccess:
    if workflow.is_main_process and not DRY_RUN:
        for _name in PLAN.runs:
            _line = finished_run(_name, run_products(_name))
            if _line is not None:
                print(_line, file=sys.stderr)
