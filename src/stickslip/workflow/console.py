"""A concise console for a pipeline call: the plan, a few progress lines with an ETA, and errors in full.

Snakemake prints, for every job, its rule block, a "Select jobs to
execute...", an "Execute 1 jobs...", a time stamp, a "Finished jobid" and a
progress line: about 15 lines a job, thousands for a scan. Its ``--quiet
rules`` would hide the rule blocks but also the "Error in rule" block of a
failed job, with its log (``show-failed-logs``). So ``rules/common.smk``
installs :class:`ConsoleFilter` and :class:`ConsoleFormatter` on Snakemake's
console handler only, in a real (not dry) run: the per-job lines go, the
errors and every other message stay, and the progress line is printed at
about every tenth of the call, with an estimate of the time left. The log
file under ``.snakemake/log/`` keeps everything, and ``snakemake -n`` still
lists each job and its reason.
"""

from __future__ import annotations

import logging
import time

#: Events of Snakemake's logging (``snakemake_interface_logger_plugins.common.LogEvent``
#: values) that the console leaves out: what each job prints when it starts and ends.
_PER_JOB_EVENTS = {"job_info", "group_info", "job_started", "job_finished", "shellcmd"}
#: Messages without an event that the console leaves out (one per scheduling round).
_PER_ROUND_MESSAGES = {"Select jobs to execute..."}
#: A progress line is printed when at least this share of the jobs has finished since the last one...
PROGRESS_STEP = 0.1
#: ... and at least this many seconds have passed (the last job's line always).
PROGRESS_SECONDS = 5.0


def _event(record: logging.LogRecord) -> str | None:
    event = getattr(record, "event", None)
    return None if event is None else str(getattr(event, "value", event))


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


class ConsoleFilter(logging.Filter):
    """Drops the per-job lines and all but about every tenth progress line.

    Parameters
    ----------
    clock : callable
        Seconds, monotonic (for the tests).
    """

    def __init__(self, clock=time.monotonic):
        super().__init__()
        self.clock = clock
        self.started = clock()
        self.shown_done = 0
        self.shown_at = self.started

    def filter(self, record: logging.LogRecord) -> bool:
        event = _event(record)
        if event in _PER_JOB_EVENTS:
            return False
        if event is None and record.getMessage() in _PER_ROUND_MESSAGES:
            return False
        if event == "progress":
            done, total = int(record.done), int(record.total)
            now = self.clock()
            due = done - self.shown_done >= PROGRESS_STEP * total and now - self.shown_at >= PROGRESS_SECONDS
            if not (done >= total or due):
                return False
            self.shown_done, self.shown_at = done, now
        return True

    def time_left(self, done: int, total: int) -> str:
        """The estimate of the time left, from the elapsed time per finished job; "" before any."""
        if done <= 0 or done >= total:
            return ""
        elapsed = self.clock() - self.started
        return f", about {_duration(elapsed / done * (total - done))} left"


class ConsoleFormatter(logging.Formatter):
    """Snakemake's formatter, with the progress line's share done, elapsed time and time left."""

    def __init__(self, formatter: logging.Formatter, console: ConsoleFilter):
        super().__init__()
        self.formatter, self.console = formatter, console

    def format(self, record: logging.LogRecord) -> str:
        if _event(record) != "progress":
            return self.formatter.format(record)
        done, total = int(record.done), int(record.total)
        share = 100.0 * done / total if total else 100.0
        elapsed = _duration(self.console.clock() - self.console.started)
        return (
            f"stickslip: {done} of {total} jobs done ({share:.0f} %) in {elapsed}{self.console.time_left(done, total)}"
        )


def install(logger: logging.Logger, handler_name: str = "DefaultStreamHandler") -> bool:
    """Put the concise console on ``logger``'s handler named ``handler_name``; False if there is none.

    Only that handler (Snakemake's console) changes: a logger plugin's
    handlers and the log file keep every line.
    """
    for handler in logger.handlers:
        if handler.name == handler_name and handler.formatter is not None:
            console = ConsoleFilter()
            handler.addFilter(console)
            handler.setFormatter(ConsoleFormatter(handler.formatter, console))
            return True
    return False


#: The products a finished run is named by at the end of a call, in this order: what a reader opens first.
MAIN_PRODUCTS = ("comparison.md", "summary.md", "reconcile.md", "limits.md", "wall_law.nc", "dataset.nc")


def finished_run(name: str, products) -> str | None:
    """One line naming a run's main products that exist, and its figures folder; None if it has none.

    Parameters
    ----------
    name : str
        The run's name.
    products : iterable of path
        Every product of the run (what ``rule all`` asks for of it).
    """
    from pathlib import Path

    existing = [Path(product) for product in products if Path(product).exists()]
    main = sorted((p for p in existing if p.name in MAIN_PRODUCTS), key=lambda p: MAIN_PRODUCTS.index(p.name))
    figures = sorted({str(p.parent) for p in existing if p.parent.name == "figures"})
    if not main and not figures:
        return None
    named = [str(p) for p in main] + [f"figures in {folder}/" for folder in figures]
    return f"stickslip: run {name}: {', '.join(named)}"
