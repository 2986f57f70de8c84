"""``python -m snakemake`` without its imports each time: a process that imports them once and forks per call.

Most of what a Snakemake call costs before its first job is imports: Snakemake's
own, and the numba and scipy that the Snakefile's ``stickslip`` modules import.
This server (started by ``runs.snakemake``, one per test process) imports those
third-party modules once, then for each call forks a child that is what
``python -m snakemake ARGS`` would be: the given folder, environment, argv and
``sys.path`` (``stickslip`` itself is never imported here, so a workflow copy's
``src`` on PYTHONPATH is the one its child imports), output to the given files.

Protocol, one JSON line each way on stdin/stdout: a request ``{"args", "cwd",
"env", "stdout", "stderr"}``; the reply ``{"pid"}`` as the child starts, then
``{"returncode", "cpu_seconds"}`` (the child's and its waited-for descendants'
user + system CPU) when it ends.
"""

import gc
import json
import os
import runpy
import sys
from pathlib import Path

# What every call imports before its own code: Snakemake (what a run of it imports, its plugins' interfaces),
# and the third-party modules of the Snakefile's ``stickslip`` modules. They define and do not run anything;
# the one value one of them takes from the process it is imported in (the folder) is set again per call.
import jsonschema  # noqa: F401
import numba  # noqa: F401
import numpy  # noqa: F401
import pulp  # noqa: F401
import scipy.integrate
import scipy.optimize
import scipy.spatial
import scipy.special  # noqa: F401
import snakemake.api
import snakemake.cli
import snakemake.dag
import snakemake.executors.dryrun
import snakemake.executors.local
import snakemake.persistence
import snakemake.report.html_reporter
import snakemake.scheduling.greedy
import snakemake.scheduling.milp
import snakemake.script
import snakemake.workflow
import yaml  # noqa: F401
from forked import python_path, run_as_program

#: sys.path of this process past its script's folder: the interpreter's own and site-packages.
BASE_PATH = sys.path[1:]

# What the imports made is never freed: out of the garbage collector's sight, a
# forked call's collections do not walk it (nor copy its pages to mark them),
# which would otherwise cost it more CPU than its own work in a dry run.
gc.collect()
gc.freeze()


def run_child(request: dict) -> None:
    """Become ``python -m snakemake ARGS`` in the request's folder and environment (never returns)."""
    os.chdir(request["cwd"])
    # The one value that Snakemake takes from where it was imported rather than from where it runs.
    snakemake.workflow.Workflow._rundir = str(Path.cwd().absolute())
    os.environ.clear()
    os.environ.update(request["env"])
    for fd, target in ((0, os.devnull), (1, request["stdout"]), (2, request["stderr"])):
        replacement = os.open(target, os.O_RDONLY if fd == 0 else os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
        os.dup2(replacement, fd)
        os.close(replacement)
    # As `python -m` sets it: the current folder, then PYTHONPATH, then the interpreter's own.
    sys.path[:] = python_path(os.getcwd(), request["env"], BASE_PATH)
    sys.argv = ["-m", *request["args"]]
    # The interpreter of the call's script jobs: tests/job_server.py's launcher, which forks them warm.
    if launcher := request["env"].get("STICKSLIP_TEST_JOB_LAUNCHER"):
        sys.executable = launcher
    run_as_program(lambda: runpy.run_module("snakemake", run_name="__main__", alter_sys=True))


def serve() -> None:
    for line in sys.stdin:
        request = json.loads(line)
        pid = os.fork()
        if pid == 0:
            run_child(request)
        print(json.dumps({"pid": pid}), flush=True)
        _, status, usage = os.wait4(pid, 0)
        print(
            json.dumps(
                {
                    "returncode": os.waitstatus_to_exitcode(status),
                    "cpu_seconds": usage.ru_utime + usage.ru_stime,
                }
            ),
            flush=True,
        )


if __name__ == "__main__":
    serve()
