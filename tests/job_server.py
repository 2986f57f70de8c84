"""A Snakemake job's ``python SCRIPT`` without its imports each time: forked from a process that has them.

Every ``script:`` job of a run is ``{sys.executable} SCRIPT`` (Snakemake's
``PythonScript.execute_script``), a new interpreter that imports numpy,
scipy, xarray, netCDF4 and matplotlib before its first line of work: most of
what a job of a tiny test run costs. For the Snakemake calls that
``runs.snakemake`` forks, ``sys.executable`` is :data:`LAUNCHER`, written at
start-up next to the socket: it hands the job's standard streams, folder and
environment to this server, which forks a child that is what ``python
SCRIPT`` would be (the script as ``__main__``, its folder first on
``sys.path``, then PYTHONPATH, then the interpreter's own; ``stickslip`` is
never imported here, so a workflow copy's ``src`` is the one a job runs),
and returns its exit status. Signals the launcher receives (Snakemake
cancelling a job) go on to the child. Anything other than one ``.py``
argument, or a server that does not answer, makes the launcher ``exec`` the
real interpreter, unchanged.

Protocol on the Unix socket, per job: the launcher sends an 8-byte length
with its descriptors 0, 1 and 2 attached, then that many bytes of JSON
``{"script", "cwd", "env"}``; the server answers one JSON line ``{"pid"}``
when the child starts and ``{"status"}`` (the wait status) when it ends. The
server ends when its standard input closes (the test process that started it
ended). After each job it writes the CPU seconds of all its finished jobs so
far (their user + system time, and their children's) to ``SOCKET.cpu``.
"""

import gc
import json
import os
import runpy
import select
import shutil
import signal
import socket
import struct
import sys
from pathlib import Path

# What a job imports before its own code. They define and do not run anything.
import matplotlib
import matplotlib.backends.backend_agg
import matplotlib.backends.backend_pdf
import matplotlib.figure  # noqa: F401
import netCDF4  # noqa: F401
import numba  # noqa: F401
import numpy  # noqa: F401
import pandas  # noqa: F401
import scipy.integrate
import scipy.optimize
import scipy.special  # noqa: F401
import snakemake.iocontainers
import snakemake.logging
import snakemake.script  # noqa: F401
import xarray  # noqa: F401
import yaml  # noqa: F401
from forked import python_path, run_as_program

#: sys.path of this process past its script's folder: the interpreter's own and site-packages.
BASE_PATH = sys.path[1:]

LAUNCHER = """#!{python} -SE
import json, os, signal, socket, struct, sys

def real_interpreter():
    os.execv({python!r}, [{python!r}, *sys.argv[1:]])

arguments = sys.argv[1:]
if len(arguments) != 1 or not arguments[0].endswith(".py"):
    real_interpreter()
server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
try:
    server.connect({socket_path!r})
except OSError:
    real_interpreter()
request = json.dumps({{"script": os.path.abspath(arguments[0]), "cwd": os.getcwd(), "env": dict(os.environ)}}).encode()
socket.send_fds(server, [struct.pack("!Q", len(request))], [0, 1, 2])
server.sendall(request)
replies = server.makefile("rb")
pid = json.loads(replies.readline())["pid"]
for number in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
    signal.signal(number, lambda received, frame: os.kill(pid, received))
code = os.waitstatus_to_exitcode(json.loads(replies.readline())["status"])
if code < 0:
    signal.signal(-code, signal.SIG_DFL)
    os.kill(os.getpid(), -code)
sys.exit(code)
"""


def receive(connection: socket.socket) -> tuple[dict, list[int]]:
    header, fds, _flags, _address = socket.recv_fds(connection, 8, 3)
    (length,) = struct.unpack("!Q", header)
    data = b""
    while len(data) < length:
        data += connection.recv(length - len(data))
    return json.loads(data), fds


def run_job(request: dict, fds: list[int]) -> None:
    """Become ``python SCRIPT`` in the request's folder and environment, on its streams (never returns)."""
    for target, fd in enumerate(fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["env"])
    script = request["script"]
    sys.path[:] = python_path(os.path.dirname(script), request["env"], BASE_PATH)
    sys.argv = [script]
    run_as_program(lambda: runpy.run_path(script, run_name="__main__"))


def serve(socket_path: str) -> None:
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(socket_path)
    listener.listen(16)
    cpu_file = Path(socket_path + ".cpu")
    cpu_seconds = 0.0
    jobs: dict[int, socket.socket] = {}  # child pid -> its launcher's connection
    # Out of the garbage collector's sight: a child's collections need not walk (and copy) the imports.
    gc.collect()
    gc.freeze()
    print("ready", flush=True)
    while True:
        ready, _, _ = select.select([listener, sys.stdin, *jobs.values()], [], [], 0.05)
        if sys.stdin in ready and not sys.stdin.readline():
            for pid in jobs:
                os.kill(pid, signal.SIGTERM)
            shutil.rmtree(Path(socket_path).parent, ignore_errors=True)  # the folder runs.JobServer made for it
            return
        if listener in ready:
            connection, _ = listener.accept()
            request, fds = receive(connection)
            pid = os.fork()
            if pid == 0:
                listener.close()
                for other in jobs.values():
                    other.close()
                connection.close()
                run_job(request, fds)
            for fd in fds:
                os.close(fd)
            connection.sendall(json.dumps({"pid": pid}).encode() + b"\n")
            jobs[pid] = connection
        for pid, connection in list(jobs.items()):
            # A launcher that went away (killed) takes its job with it.
            if connection in ready and not connection.recv(1):
                os.kill(pid, signal.SIGKILL)
        while jobs:
            pid, status, usage = os.wait4(-1, os.WNOHANG)
            if pid == 0:
                break
            connection = jobs.pop(pid)
            try:
                connection.sendall(json.dumps({"status": status}).encode() + b"\n")
            except OSError:
                pass  # the launcher is gone
            connection.close()
            cpu_seconds += usage.ru_utime + usage.ru_stime
            temporary = cpu_file.with_name(cpu_file.name + ".tmp")
            temporary.write_text(repr(cpu_seconds))
            temporary.replace(cpu_file)


if __name__ == "__main__":
    path = sys.argv[1]
    Path(path + ".launcher").write_text(LAUNCHER.format(python=sys.executable, socket_path=path))
    os.chmod(path + ".launcher", 0o755)
    serve(path)
