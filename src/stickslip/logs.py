"""A job's log: its records, warnings and uncaught exception in the rule's ``log:`` file (docs/guide/reproducing.md)."""

from __future__ import annotations

import logging
import sys
from pathlib import Path

#: The ``sys.excepthook`` that :func:`start_log` found, called after the error is logged.
_previous_excepthook = sys.excepthook


def _log_uncaught(kind, value, traceback) -> None:
    """``sys.excepthook`` of a job: the error and its traceback to the job's log, then to stderr as before."""
    logging.getLogger("stickslip").critical("%s: %s", kind.__name__, value, exc_info=(kind, value, traceback))
    _previous_excepthook(kind, value, traceback)


def start_log(path) -> logging.Logger:
    """Send this process's log records, warnings and uncaught exception to ``path`` (a rule's ``log:`` file).

    Snakemake shows a failed script's traceback on its own stderr only; the
    job's log holds it too, so that every job's error is where its log is.
    """
    global _previous_excepthook
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    logging.basicConfig(
        filename=path, filemode="w", level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s", force=True
    )
    logging.captureWarnings(True)
    if sys.excepthook is not _log_uncaught:
        _previous_excepthook = sys.excepthook
        sys.excepthook = _log_uncaught
    return logging.getLogger("stickslip")
