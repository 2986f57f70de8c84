"""Writing results so that a finished file is never half-written.

Every writer goes through :func:`atomic_path`: the data go to a temporary
file in the destination folder, which replaces the destination only once it
is complete. An interrupted run therefore leaves either the old file, or no
file, never a truncated one where a finished one is expected. JSON and text
are written here (:func:`write_json`, :func:`write_text`), NetCDF in
:mod:`stickslip.netcdf`, a job's log set up in :mod:`stickslip.logs`
(docs/guide/reproducing.md).
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import re
import secrets
import signal
import stat
import threading
from pathlib import Path

import numpy as np

#: Temporary files of the atomic writes under way in this process, removed by
#: the SIGTERM handler of :func:`_removed_on_sigterm`.
_PENDING: set[str] = set()


def _remove_pending_and_terminate(signum, frame):
    """SIGTERM handler: remove the temporary files under way, then die of SIGTERM as by default.

    It raises no exception: an exception raised at an arbitrary point of the
    writing library (xarray, netCDF4) unwinds through its cleanup code while
    it holds its locks, and xarray then deadlocks closing the file. Removing
    a file another part of the process still has open is safe on POSIX.
    """
    for tmp in list(_PENDING):
        with contextlib.suppress(OSError):
            os.unlink(tmp)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.raise_signal(signal.SIGTERM)


@contextlib.contextmanager
def _removed_on_sigterm(tmp: str):
    """Within the block, a SIGTERM removes ``tmp`` (and the other writes' temporary files) before the process ends.

    Python's default for SIGTERM ends the process at once, running no
    ``finally`` or ``except`` block, so the temporary file of a write under
    way would stay behind (Snakemake sends SIGTERM to the jobs it cancels).
    The handler is installed only where it can be and is ours to change: in
    the main thread (``signal.signal`` works nowhere else) and when SIGTERM
    has its default action (a handler the program installed, or SIG_IGN, is
    left alone; a nested write finds ours and leaves it). Whoever installed
    it restores the default on leaving the block.
    """
    install = (
        threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    )
    _PENDING.add(tmp)
    try:
        if install:
            signal.signal(signal.SIGTERM, _remove_pending_and_terminate)
        yield
    finally:
        if install:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
        _PENDING.discard(tmp)


#: The name :func:`_temporary_name` gives a temporary file: hidden, the
#: destination's stem, eight hex digits, ``.tmp`` and the destination's suffix.
TEMPORARY_NAME = re.compile(r"\.(?P<stem>.+)\.[0-9a-f]{8}\.tmp(?P<suffix>\.[^.]*)?")


def _temporary_name(path: Path) -> Path:
    """A name for a temporary file beside ``path`` (:data:`TEMPORARY_NAME`); the file is not made."""
    return path.parent / f".{path.stem}.{secrets.token_hex(4)}.tmp{path.suffix}"


def _create_empty(tmp: Path) -> None:
    """Create ``tmp``, new and empty, with the mode a plain ``open(tmp, "w")`` would give.

    ``tempfile.mkstemp`` creates files readable by their owner only (0600),
    so products moved into place from one could not be read by colleagues on
    a shared file system. ``os.open`` with mode 0666 applies the process's
    umask, as ``open()`` does, without reading the umask (which means setting
    it, racing with other threads).
    """
    os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))


#: Below this many free bytes a failed write is reported as a full disk: the
#: NetCDF library reports ENOSPC as "NetCDF: HDF error", without an errno.
_FULL_DISK_BYTES = 1 << 20


def _disk_full(error: BaseException, folder: Path) -> bool:
    """Whether ``error`` (or what caused it) is a full device or quota, or ``folder``'s device says it is full.

    An error that carries a system errno says what went wrong, and only
    ENOSPC or EDQUOT is a full disk. The device is asked only for an error
    without one (the NetCDF library's), and a file system without blocks
    (``/proc``, ``/sys``: f_blocks is 0) is not a full one.
    """
    cause = error
    while cause is not None:
        if isinstance(cause, OSError) and cause.errno is not None and cause.errno > 0:
            return cause.errno in (errno.ENOSPC, errno.EDQUOT)
        cause = cause.__cause__ or cause.__context__
    try:
        device = os.statvfs(folder)
    except OSError:
        return False
    return device.f_blocks > 0 and device.f_bavail * device.f_frsize < _FULL_DISK_BYTES


def _kind_of(mode: int) -> str | None:
    """What a file of this ``st_mode`` is, or None for a regular file."""
    kinds = (
        (stat.S_ISLNK, "a symbolic link"),
        (stat.S_ISDIR, "a directory"),
        (stat.S_ISFIFO, "a FIFO (named pipe)"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    )
    for test, kind in kinds:
        if test(mode):
            return kind
    return None if stat.S_ISREG(mode) else "not a regular file"


def check_target(path) -> None:
    """Refuse a destination that exists and is not a regular file (a device, FIFO, symbolic link, ...).

    The writers move a finished temporary file onto the destination, which
    would replace whatever it is: ``/dev/full`` would become an HDF5 file, a
    symbolic link a file of its own. A regular file, or no file, passes.

    Raises
    ------
    FileExistsError
        Naming the file and what it is.
    """
    path = Path(path)
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return
    kind = _kind_of(mode)
    if kind is not None:
        if stat.S_ISLNK(mode):
            kind += f" (to {os.readlink(path)})"
        raise FileExistsError(
            errno.EEXIST,
            f"{path} exists and is {kind}, not a regular file: refusing to replace it (write to another path, "
            "or remove it first)",
        )


def leftover_temporaries(folder) -> list[Path]:
    """The temporary files of :func:`atomic_path` under ``folder``, sorted.

    A write interrupted by SIGKILL (or a power cut) has no chance to remove
    its temporary file; neither does a write under way right now.
    """
    return sorted(
        path for path in Path(folder).rglob(".*.tmp*") if TEMPORARY_NAME.fullmatch(path.name) and path.is_file()
    )


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path`` (same suffix); move it into place on success.

    Every product goes through here: NetCDF, JSON, text and figures. The
    finished file has the permissions ``open()`` would give it under the
    user's umask. On any other exit (an exception, KeyboardInterrupt,
    SIGTERM) the temporary file is removed and the previous ``path``, if any,
    is untouched; after a SIGTERM the process still ends as killed by
    SIGTERM. A write that fails because the device is full raises
    ``OSError(ENOSPC)`` naming the file, whatever the library said. A
    destination that exists and is not a regular file is refused
    (:func:`check_target`), before the write and again before the rename.
    """
    path = Path(path)
    check_target(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        _raise_cannot_create(error, path)
    for _ in range(100):
        tmp = _temporary_name(path)
        # Named, and in the removal's care, before it exists: an interrupt
        # arriving as the file is made (a KeyboardInterrupt just after the
        # system call, a SIGTERM) still finds it to remove.
        with _removed_on_sigterm(str(tmp)):
            try:
                try:
                    _create_empty(tmp)
                except FileExistsError:
                    tmp = None  # another write's file, not ours to remove: draw another name
                    continue
                except OSError as error:
                    # Not made, so not to remove: on a read-only file system the
                    # removal would fail too, naming the temporary file.
                    tmp = None
                    _raise_cannot_create(error, path)
                yield tmp
                # Again: the destination may have been made a link or a device while the data were written.
                check_target(path)
                os.replace(tmp, path)
                return
            except BaseException as error:
                if tmp is not None:
                    with contextlib.suppress(FileNotFoundError):
                        os.unlink(tmp)
                if isinstance(error, Exception) and _disk_full(error, path.parent):
                    raise _full_disk_error(path) from error
                raise
    raise FileExistsError(f"no free temporary name beside {path}")


def _raise_cannot_create(error: OSError, path: Path) -> None:
    """Raise, from ``error``, what to say when the folder or the temporary file of ``path`` cannot be made."""
    if _disk_full(error, path.parent if path.parent.exists() else Path(".")):
        raise _full_disk_error(path) from error
    if error.errno is not None and error.errno > 0:
        # The error names the temporary file, which the user never asked for.
        raise OSError(error.errno, f"cannot write {path}: {error.strerror}") from error
    raise error


def _full_disk_error(path: Path) -> OSError:
    return OSError(
        errno.ENOSPC,
        f"No space left on the device while writing {path} (nothing was written; a previous version, if any, is "
        "untouched). Free some space, or point results/ elsewhere, and rerun",
        str(path),
    )


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")


def write_json(obj, path) -> None:
    """Write JSON (numpy scalars and arrays allowed; NaN written as null), atomically."""
    text = json.dumps(none_for_nan(obj), indent=2, sort_keys=False, default=_json_default, allow_nan=False)
    write_text(text + "\n", path)


def none_for_nan(value):
    """``value`` with every non-finite float (NaN, inf) as None, inside dicts, lists and tuples too.

    JSON has no NaN, and the analysis records a missing number (a failed fit,
    an unset setting) as NaN: this is the one way the package writes it as
    null, and :func:`nan_for_none` the way back. Tuples come back as lists;
    anything else is returned as it is.
    """
    if isinstance(value, dict):
        return {k: none_for_nan(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [none_for_nan(v) for v in value]
    if isinstance(value, (float, np.floating)) and not np.isfinite(value):
        return None
    return value


def nan_for_none(value):
    """``value`` with every None as NaN, inside dicts and lists too: :func:`none_for_nan` undone.

    For what a missing number comes back as from JSON (null) or an unset
    setting (None), where an array or a NetCDF attribute needs a float.
    """
    if value is None:
        return math.nan
    if isinstance(value, dict):
        return {k: nan_for_none(v) for k, v in value.items()}
    if isinstance(value, list):
        return [nan_for_none(v) for v in value]
    return value


def write_text(text: str, path) -> None:
    """Write a text file atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
