"""What the two fork servers share (tests/snakemake_server.py, tests/job_server.py): a child that ends as a program.

Imported by those scripts only; it imports nothing heavy, so either server's
own imports stay what it says they are.
"""

import os
import sys


def python_path(first: str, env: dict, base: list[str]) -> list[str]:
    """``sys.path`` as a new interpreter sets it: ``first`` (script folder or working folder), PYTHONPATH, ``base``."""
    extra = [entry for entry in env.get("PYTHONPATH", "").split(os.pathsep) if entry]
    return [first, *extra, *base]


def run_as_program(run) -> None:
    """Call ``run()`` and end the process as ``python`` ending that code would (never returns).

    ``SystemExit`` gives its exit status (a non-integer code printed to stderr,
    status 1); any other exception goes to ``sys.excepthook``, which the code
    may have set (a job's log), and gives status 1. Then the interpreter shuts
    down as any process's does: atexit handlers (logging's flush among them).
    """
    code = 0
    try:
        run()
    except SystemExit as exit_:
        code = exit_.code if isinstance(exit_.code, int) else (0 if exit_.code is None else 1)
        if not isinstance(exit_.code, (int, type(None))):
            print(exit_.code, file=sys.stderr)
    except BaseException:
        sys.excepthook(*sys.exc_info())
        code = 1
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)
