"""Numba's cache of the package's kernels, filled while the suite's workers start.

On a cold cache (a fresh clone, or a kernel just edited) every process that
simulates compiles the kernels it runs, and the first runs of both workers,
each with several jobs, would all compile the same kernels at once. Instead
the controller compiles them in two processes side by side (stream 1, and
stream 2 with the other kernels) while the workers collect; a run built for
the session (:func:`runs.built_once`) waits for them and then loads every
kernel from the cache, and so does a test that simulates in its own process
(:func:`wait_before_compiling`): it would compile the kernels the controller
is compiling, on the same cores, at the same time. Nothing here is checked:
a kernel left out is compiled where it is first used, as without this.
"""

from __future__ import annotations

import fcntl
import os
import re
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

#: The environment variable naming the lock the controller holds while it compiles.
LOCK_VARIABLE = "STICKSLIP_TEST_KERNEL_LOCK"

#: What a process of each stream runs once: every integrator, either force fluctuating, one replica and
#: the 16 side by side of a batch (the vector path); for stream 2 also an empirical law (argv[2], its
#: data file), the recorded trajectory and the Euler reference.
_COMPILE = """
import sys
import numpy as np
from stickslip.model import dynamics
from stickslip.simulation.replicas import simulate_dict
from stickslip.simulation.trajectory import trajectory
stream = int(sys.argv[1])
for integrator in ("exact", "euler-0.1"):
    for fluctuating in ("P", "T"):
        for replicas in (1, 16):
            simulate_dict([0.5], mu=0.6, intervals=50, burn_in=5, replicas=replicas, stream=stream,
                          integrator=integrator, fluctuating=fluctuating)
if stream == 2:
    simulate_dict([0.5], mu=0.6, intervals=50, burn_in=5, replicas=1, stream=2,
                  distribution={"family": "empirical", "file": sys.argv[2]})
    trajectory(0.5, mu=0.6, intervals=3, burn_in=5, samples_per_interval=4)
    dynamics.euler_reference(np.ones(4), 0.5, 0.6, 1.0, False, 0, 0.1)
"""

#: A cached numba function the others do not inline: it has a cache index of its own.
_KERNEL = re.compile(r"^@numba\.njit\((?![^)]*inline=)[^)]*cache=True[^)]*\)\ndef (\w+)", re.MULTILINE)


def kernels(package: Path) -> list[tuple[Path, str]]:
    """(module, function name) of every cached numba function of the package that is not inlined."""
    return [(path, name) for path in sorted(package.rglob("*.py")) for name in _KERNEL.findall(path.read_text())]


def cache_is_warm(package: Path) -> bool:
    """Whether every kernel has a cache index beside its module, newer than the module's source."""
    for source, name in kernels(package):
        indexes = list((source.parent / "__pycache__").glob(f"{source.stem}.{name}-*.nbi"))
        if not indexes or max(index.stat().st_mtime for index in indexes) < source.stat().st_mtime:
            return False
    return True


def start_compiling(package: Path, forces_file: Path) -> None:
    """Unless the cache is warm, compile the kernels of ``package`` in the background, under a lock.

    The lock (a file named by :data:`LOCK_VARIABLE` in the environment the
    workers inherit) is held until both compiling processes end.
    ``forces_file`` is a force data file of the empirical family.
    """
    if cache_is_warm(package):
        return
    descriptor, path = tempfile.mkstemp(prefix="stickslip-kernels-", suffix=".lock")
    lock = os.fdopen(descriptor, "w")
    fcntl.flock(lock, fcntl.LOCK_EX)
    processes = [subprocess.Popen([sys.executable, "-c", _COMPILE, str(stream), str(forces_file)]) for stream in (1, 2)]

    def release():
        for process in processes:
            process.wait()
        fcntl.flock(lock, fcntl.LOCK_UN)
        lock.close()

    threading.Thread(target=release, daemon=True).start()
    os.environ[LOCK_VARIABLE] = path


def wait_for_kernels() -> None:
    """Return once the kernels the controller compiles are in the cache (at once if it compiles none)."""
    path = os.environ.get(LOCK_VARIABLE)
    if path and os.path.exists(path):
        with open(path) as lock:
            fcntl.flock(lock, fcntl.LOCK_SH)


def wait_before_compiling() -> None:
    """While the controller compiles, have this process wait for it before numba compiles a kernel of the package.

    numba compiles a function when it is first called with new argument
    types (``Dispatcher.compile``), after looking in the cache: so the first
    kernel a test calls waits for the controller's processes to end, and is
    then loaded from the cache they filled, as every later one is. A process
    that calls no kernel never waits. Nothing changes once the kernels are
    in the cache, or when the controller compiles none.
    """
    path = os.environ.get(LOCK_VARIABLE)
    if not path or not os.path.exists(path):
        return
    from numba.core.dispatcher import Dispatcher

    compile_ = Dispatcher.compile

    def compile_after_the_controller(self, sig):
        if getattr(self.py_func, "__module__", "").startswith("stickslip."):
            wait_for_kernels()
            Dispatcher.compile = compile_  # the lock is free from now on
        return compile_(self, sig)

    Dispatcher.compile = compile_after_the_controller


def stop_compiling() -> None:
    """Remove the lock file, once the session is over."""
    path = os.environ.pop(LOCK_VARIABLE, None)
    if path:
        Path(path).unlink(missing_ok=True)
