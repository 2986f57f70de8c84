"""A call's stamps: the configuration, and the code, each product depends on, one small file each.

A product takes its stamps as inputs; a changed configuration (or code)
rewrites its stamp, which is then newer than the product, so the product
reruns by modification time alone, even without Snakemake's records
(``.snakemake/``). A stamp another running call uses is never rewritten: the
call is refused instead.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from ..storage import write_text


def refresh_config_stamp(content, path, *, write: bool = True) -> bool:
    """Record the configuration a product depends on; rewrite the file only when it changed.

    A run-level product takes its stamp, ``results/<run>/stamps/<part>.json``,
    as an input, and a real run refreshes every stamp before its jobs. A
    changed configuration rewrites the stamp, which is then newer than the
    product, so the product reruns by modification time alone, even where
    Snakemake's own records of parameters (``.snakemake/``) are gone or
    ``results/`` was copied into a fresh checkout. An unchanged configuration
    leaves the file, and its time, alone. A dry run passes ``write=False``:
    it changes nothing, and the caller says which stamps a real run rewrites.

    Parameters
    ----------
    content : dict
        The configuration the product depends on (JSON-serialisable).
    path : str or Path
        The stamp file.
    write : bool
        Rewrite a stamp that differs; with False only report it.

    Returns
    -------
    bool
        Whether the stamp differed from ``content`` (and, with ``write``, was rewritten).
    """
    text = json.dumps(content, indent=2, sort_keys=True) + "\n"
    path = Path(path)
    try:
        # Bytes, not text: a damaged stamp (not UTF-8) differs, and is rewritten.
        if path.read_bytes() == text.encode():
            return False
    except OSError:
        pass
    if write:
        write_text(text, path)
    return True


#: Where Snakemake keeps the locks of the calls running in a working
#: directory (its default, file-based records): ``<n>.input.lock`` lists the
#: inputs of every job of a call's DAG, ``<n>.output.lock`` the outputs of the
#: jobs it will run, one path a line, as the rules write them.
SNAKEMAKE_LOCKS = Path(".snakemake/locks")


class StampConflict(RuntimeError):
    """A configuration stamp this call would rewrite, or has written, belongs to another running call."""


def locked_paths(lock_dir=SNAKEMAKE_LOCKS) -> dict[str, Path]:
    """Every path the running Snakemake calls have locked (absolute) -> the lock file that lists it."""
    found: dict[str, Path] = {}
    for lock in sorted(Path(lock_dir).glob("*.lock")):
        try:
            lines = lock.read_text().splitlines()
        except OSError:  # removed while being read: that call has ended
            continue
        for line in lines:
            if line.strip():
                found.setdefault(os.path.abspath(line.strip()), lock)
    return found


def refresh_config_stamps(stamps: dict, *, dry_run: bool = False, lock_dir=SNAKEMAKE_LOCKS) -> list[str]:
    """Refresh a call's stamps (:func:`refresh_config_stamp`), unless a running call holds one to rewrite.

    A real run refreshes them when the Snakefile is read, so that the DAG Snakemake
    then builds sees a changed configuration as a newer stamp. Snakemake
    takes its lock only after that, and refuses a call whose jobs overlap a
    running call's. A stamp that a running call lists in its lock is an
    input of that call's jobs: rewritten now, it would record this call's
    configuration while that call writes products of its own, and this call
    would be refused anyway. So the call is refused here, before any stamp
    is written. A stamp no running call lists is an input of no running job,
    and is rewritten whatever Snakemake then decides.

    Parameters
    ----------
    stamps : dict
        Stamp path -> the configuration it records.
    dry_run : bool
        A dry run changes nothing: it writes no stamp (the plan leaves
        a missing one out of the inputs of a dry run: the product it stamps
        is missing too, or was made before stamps were), and is not refused.
    lock_dir : path or None
        Snakemake's lock folder (:data:`SNAKEMAKE_LOCKS`); None: no check
        (``--nolock``, ``--unlock``; :func:`lock_dir_of`).

    Returns
    -------
    list of str
        The existing stamps that differed from their configuration (in a
        dry run, those a real run would rewrite).

    Raises
    ------
    StampConflict
        If a stamp to rewrite is listed in a running call's lock; nothing is written then.
    """
    existed = {path: Path(path).exists() for path in stamps}
    differing = [path for path, content in stamps.items() if refresh_config_stamp(content, path, write=False)]
    to_write = [] if dry_run else differing
    if lock_dir is not None and to_write:
        locked = locked_paths(lock_dir)
        held = [path for path in to_write if os.path.abspath(path) in locked]
        if held and not dry_run:
            more = f" (and {len(held) - 1} more stamps)" if len(held) > 1 else ""
            raise StampConflict(
                f"{held[0]}{more} would change, but a running Snakemake call uses it (its lock "
                f"{locked[os.path.abspath(held[0])]}): this call is refused before any stamp is rewritten, "
                "as Snakemake refuses a call whose files another is using. Wait for that call to end; if none "
                "is running (a killed call leaves its lock), `snakemake --unlock` with this call's arguments "
                "removes the lock"
            )
        to_write = [path for path in to_write if path not in held]
    for path in to_write:
        refresh_config_stamp(stamps[path], path)
    if not dry_run:
        _redate_future(path for path in stamps if path not in differing and existed[path])
    return [path for path in differing if existed[path]]


def _redate_future(paths) -> None:
    """Date now the files dated in the future (a copy that kept times, a clock ahead).

    A stamp dated ahead is newer than what depends on it at every call, whose
    job, once run, is older than the stamp: Snakemake then refuses the job's
    output as a clock skew. Dated now, it is older than what is made after it:
    what depends on it reruns at most once (not at all where Snakemake's
    records show the stamp's content unchanged).
    """
    import time

    now = time.time_ns()
    for path in paths:
        try:
            if os.stat(path).st_mtime_ns > now:
                os.utime(path, ns=(now, now))
        except FileNotFoundError:
            continue


def check_config_stamps(stamps: dict) -> None:
    """Refuse to start jobs if a stamp no longer records this call's configuration.

    For when the call holds Snakemake's lock (the Snakefile's ``onstart``):
    a call started at about the same time can have rewritten a stamp after
    this one read the Snakefile and before it took the lock; this call's
    products would then be recorded under the other's configuration.

    Parameters
    ----------
    stamps : dict
        Stamp path -> the configuration it must record.

    Raises
    ------
    StampConflict
        Naming the first stamp that differs.
    """
    changed = [path for path, content in stamps.items() if refresh_config_stamp(content, path, write=False)]
    if changed:
        raise StampConflict(
            f"{changed[0]} was rewritten by another Snakemake call after this one read its configuration: "
            "no job started; run this call again once the other has ended"
        )
