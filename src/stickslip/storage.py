"""Writing results so that a finished file is never half-written.

Every writer goes through :func:`atomic_path`: the data go to a temporary
file in the destination folder, which replaces the destination only once it
is complete. An interrupted run therefore leaves either the old file, or no
file, never a truncated one where a finished one is expected.

:func:`write_dataset` also makes every NetCDF product follow the CF
conventions, version 1.10, in one place: it sets ``Conventions`` and appends
a ``history`` line, keeps ``_FillValue`` off coordinates, and stores string
dimension coordinates as character arrays. :func:`write_numeric_dataset` writes
numeric datasets the same way (the same rules, from the same functions)
without xarray, for the processes that do not otherwise load it: the
Snakemake process that plans a call (it stores empirical tables,
:mod:`stickslip.forces.tables`, as NetCDF-4 with netCDF4) and the batches of
points (CDF-5, encoded by :mod:`stickslip.cdf`).
"""

from __future__ import annotations

import contextlib
import datetime
import errno
import json
import logging
import math
import os
import re
import secrets
import signal
import stat
import sys
import threading
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from . import __version__

if TYPE_CHECKING:
    # Imported where a dataset is read or written with it: planning a call
    # and simulating a batch never import xarray (nor pandas, which it loads).
    import xarray as xr

#: The CF version the products follow (the global ``Conventions`` attribute).
CF_CONVENTIONS = "CF-1.10"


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


def write_dataset(ds: xr.Dataset, path, *, writer: str = "stickslip.storage.write_dataset") -> None:
    """Write a dataset as compressed NetCDF-4 following CF-1.10, atomically.

    Only attributes and encodings are added; the values read back are those of
    ``ds``.

    Parameters
    ----------
    ds : xarray.Dataset
        The product; it should carry a ``title`` attribute. It is not modified.
    path : str or pathlib.Path
        Destination file.
    writer : str
        What wrote the file (a Snakemake rule, a script, a function), named in
        the ``history`` line.
    """
    out = ds.copy(deep=False)
    out.attrs = cf_attributes(ds.attrs, writer)
    with atomic_path(path) as tmp:
        out.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=cf_encoding(out))


def cf_attributes(attrs: dict, writer: str) -> dict:
    """``attrs`` with ``Conventions`` set and a line for this write appended to ``history``.

    The history line is ``<UTC time, ISO 8601> stickslip <version>: <writer>``;
    lines already in ``history`` (from a dataset that was read and is written
    again) are kept above it, as CF asks of an audit trail.
    """
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    line = f"{now} stickslip {__version__}: {writer}"
    previous = attrs.get("history", "")
    # Conventions first so that a reader of the header sees it before anything else.
    return {"Conventions": CF_CONVENTIONS, **attrs, "history": f"{previous}\n{line}" if previous else line}


def cf_encoding(ds: xr.Dataset) -> dict:
    """NetCDF encoding of every variable of ``ds``: compression, and what CF-1.10 asks of coordinates.

    * Numeric arrays are compressed (zlib, level 4).
    * Coordinates and bounds variables get no ``_FillValue``: CF allows no
      missing values there, and xarray would otherwise give every float one.
      Writing without it changes no value (NaN would still be stored as NaN).
    * String dimension coordinates are stored as character arrays (``S1``,
      with a ``string<N>`` dimension): as NetCDF-4 variable-length strings they
      would be 1-D variables named after their dimension, which is CF's
      definition of a (numeric, monotonic) coordinate variable; a character
      array is a string-valued auxiliary coordinate, CF's form for labels.
      xarray reads either back to the same strings.
    """
    bounds = {var.attrs["bounds"] for var in ds.variables.values() if "bounds" in var.attrs}
    return {
        name: _variable_encoding(var.dtype, var.ndim, name in ds.coords or name in bounds, name in ds.dims)
        for name, var in ds.variables.items()
    }


def _variable_encoding(dtype, ndim: int, no_fill: bool, dimension: bool) -> dict:
    """The rules of :func:`cf_encoding` for one variable (``no_fill``: a coordinate or bounds variable)."""
    enc = {}
    if ndim > 0 and np.issubdtype(dtype, np.number):
        enc.update(zlib=True, complevel=4)
    if no_fill:
        enc["_FillValue"] = None
    if dimension and np.dtype(dtype).kind in "OUS":
        enc["dtype"] = "S1"
    return enc


#: The formats :func:`write_numeric_dataset` writes: NetCDF-4 (HDF5, compressed) and CDF-5 (NetCDF classic, 64-bit).
NUMERIC_FORMATS = ("NETCDF4", "CDF5")


def write_numeric_dataset(
    contents: dict, path, *, writer: str = "stickslip.storage.write_numeric_dataset", format: str = "NETCDF4"
) -> None:
    """Write a dataset of numeric arrays as :func:`write_dataset` writes it, with netCDF4 alone.

    For the processes that do not otherwise load xarray (and pandas with
    it): planning a call, which stores empirical tables, and a batch of
    points. The file reads back with xarray to the
    dataset ``xarray.Dataset.from_dict(contents)``, with the encoding
    :func:`cf_encoding` gives it (tests/unit/test_io.py compares the two writers).

    Parameters
    ----------
    contents : dict
        The form of ``xarray.Dataset.to_dict(data="array")``: ``"data_vars"``
        and ``"coords"`` map names to ``{"dims", "data", "attrs"}``,
        ``"attrs"`` holds the global attributes. Every variable holds
        integers or floats (no strings, times or booleans); a coordinate is
        a dimension coordinate (named after its one dimension) or one its
        data variables share.
    path : str or pathlib.Path
        Destination file.
    writer : str
        What wrote the file, named in the ``history`` line.
    format : {"NETCDF4", "CDF5"}
        NetCDF-4, its numeric arrays compressed (what the tables are: large
        arrays); or CDF-5, the NetCDF classic format with 64-bit sizes,
        uncompressed, which :mod:`stickslip.cdf` encodes in memory without
        the NetCDF library: a small file (a point) costs a fraction of the
        time, its values and attributes the same.
    """
    if format not in NUMERIC_FORMATS:
        raise ValueError(f"write_numeric_dataset: format {format!r} is not one of {', '.join(NUMERIC_FORMATS)}")
    coords, data_vars = contents["coords"], contents["data_vars"]
    variables = {**{name: (var, True) for name, var in data_vars.items()}, **{n: (v, False) for n, v in coords.items()}}
    arrays = {name: np.asarray(var["data"]) for name, (var, _) in variables.items()}
    sizes = {}
    for name, (var, _) in variables.items():
        if arrays[name].dtype.kind not in "iuf":  # booleans too: xarray stores them as int8 with a flag
            raise TypeError(f"{name}: {arrays[name].dtype} is not numeric; write it with write_dataset")
        sizes.update(zip(var["dims"], arrays[name].shape, strict=True))
    # As xarray writes them: the coordinates that are not dimensions, named on
    # the data variables they belong to.
    auxiliary = [name for name, var in coords.items() if tuple(var["dims"]) != (name,)]
    if format == "CDF5":
        _write_cdf5(variables, arrays, sizes, auxiliary, coords, cf_attributes(contents.get("attrs", {}), writer), path)
        return
    import netCDF4

    with atomic_path(path) as tmp, netCDF4.Dataset(tmp, "w", format="NETCDF4") as nc:
        for dim, size in sizes.items():
            nc.createDimension(dim, size)
        for name, (var, is_data) in variables.items():
            data = arrays[name]
            enc = _variable_encoding(data.dtype, data.ndim, not is_data, tuple(var["dims"]) == (name,))
            fill = enc.get("_FillValue", np.nan if data.dtype.kind == "f" else None)
            out = nc.createVariable(
                name, data.dtype, var["dims"], zlib=enc.get("zlib", False), complevel=enc.get("complevel", 4),
                shuffle=enc.get("zlib", False), fill_value=fill,
            )  # fmt: skip
            attrs = dict(var.get("attrs", {}))
            if is_data:
                mine = [c for c in auxiliary if set(coords[c]["dims"]) <= set(var["dims"])]
                if mine:
                    attrs["coordinates"] = " ".join(mine)
            out.setncatts(attrs)
            out[...] = data
        nc.setncatts(cf_attributes(contents.get("attrs", {}), writer))


def _write_cdf5(variables, arrays, sizes, auxiliary, coords, global_attrs, path) -> None:
    """The CDF-5 form of :func:`write_numeric_dataset`: its variables as the NetCDF-4 form has them, encoded in memory."""
    from . import cdf

    encoded = {}
    for name, (var, is_data) in variables.items():
        data = arrays[name]
        attrs = dict(var.get("attrs", {}))
        if is_data and data.dtype.kind == "f":
            # The fill value the NetCDF-4 form records (np.nan): missing values read as NaN either way.
            attrs = {"_FillValue": np.array(np.nan, dtype=data.dtype), **attrs}
        if is_data:
            mine = [c for c in auxiliary if set(coords[c]["dims"]) <= set(var["dims"])]
            if mine:
                attrs["coordinates"] = " ".join(mine)
        encoded[name] = (tuple(var["dims"]), data, attrs)
    content = cdf.encode(sizes, encoded, global_attrs)
    with atomic_path(path) as tmp:
        tmp.write_bytes(content)


def read_numeric_dataset(path) -> xr.Dataset:
    """Read a file :func:`write_numeric_dataset` wrote, in either format, opened once: what :func:`read_dataset` gives.

    Such a file needs no decoding: a float's fill value is NaN, which its
    values already hold where they are missing, and nothing is scaled or a
    time. A CDF-5 file is decoded from its bytes (:mod:`stickslip.cdf`), a
    NetCDF-4 one (a point an earlier version wrote, a table) with netCDF4.

    Raises
    ------
    ValueError
        Naming the file, if a variable is not as :func:`write_numeric_dataset`
        writes it (read that file with :func:`read_dataset`), or where the
        NetCDF library fails to read it (a damaged file).
    OSError
        If the file does not exist or cannot be opened (the error names it).
    """
    return dataset_from_parts(read_numeric_parts(path))


def dataset_from_parts(parts: dict) -> xr.Dataset:
    """The ``xarray.Dataset`` of :func:`read_numeric_parts`'s form (``xarray.Dataset.to_dict``'s, arrays as data)."""
    import xarray as xr

    data_vars = {name: (v["dims"], v["data"], v["attrs"]) for name, v in parts["data_vars"].items()}
    coords = {name: (v["dims"], v["data"], v["attrs"]) for name, v in parts["coords"].items()}
    return xr.Dataset(data_vars, coords=coords, attrs=parts["attrs"])


def read_numeric_parts(path, content: bytes | None = None) -> dict:
    """:func:`read_numeric_dataset`'s content without building the dataset: ``xarray.Dataset.to_dict``'s form.

    A run's points are read in thousands by the dataset of a large scan,
    which needs only their arrays and attributes: building an
    ``xarray.Dataset`` of each would cost more than reading it.

    Parameters
    ----------
    path : str or Path
        The file (named in errors).
    content : bytes, optional
        Its bytes, if already read (the file is then not opened again).

    Returns
    -------
    dict
        ``{"data_vars": {name: {"dims", "data", "attrs"}}, "coords": {...},
        "attrs": {...}}``: the variables as :func:`read_numeric_dataset`
        gives them (``_FillValue`` and ``coordinates`` taken out of their
        attributes), split into coordinates and data as xarray splits them.

    Raises
    ------
    ValueError, OSError
        As :func:`read_numeric_dataset`.
    """
    if content is None:
        with open(path, "rb") as handle:
            content = handle.read()
    raw, global_attrs = _numeric_variables(path, content)
    variables = {}
    auxiliary = set()
    for name, (dims, data, attrs) in raw.items():
        fill = attrs.pop("_FillValue", None)
        if (
            data.dtype.kind not in "iuf"
            or not _NUMERIC_DECODED.isdisjoint(attrs)
            or " since " in str(attrs.get("units", ""))
            or not (fill is None or (data.dtype.kind == "f" and np.isnan(fill)))
        ):
            raise ValueError(f"{path}: variable {name!r} is not one write_numeric_dataset writes")
        named = attrs.pop("coordinates", None)
        if named is not None:
            auxiliary.update(str(named).split())
        variables[name] = {"dims": tuple(dims), "data": data, "attrs": attrs}
    # As xarray reads them: the dimension coordinates, and those the data variables name.
    coords, data_vars = {}, {}
    for name, variable in variables.items():
        (coords if variable["dims"] == (name,) or name in auxiliary else data_vars)[name] = variable
    return {"data_vars": data_vars, "coords": coords, "attrs": global_attrs}


#: Attributes that ask a reader to decode the values (which a numeric dataset never needs).
_NUMERIC_DECODED = frozenset({"scale_factor", "add_offset", "calendar", "missing_value"})


def _numeric_variables(path, content: bytes) -> tuple[dict, dict]:
    """A NetCDF file's variables (name -> dims, values, attributes) and global attributes, from its bytes.

    A CDF-5 file is decoded here (:mod:`stickslip.cdf`); any other (NetCDF-4)
    is opened by the NetCDF library.
    """
    from . import cdf

    if cdf.is_cdf5(content):
        try:
            _, variables, global_attrs = cdf.decode(content)
        except cdf.CDFError as error:
            raise ValueError(f"{error} while reading {path} (the file is damaged or truncated)") from error
        return variables, global_attrs
    import netCDF4

    variables = {}
    with _damage_named(path), netCDF4.Dataset(path) as nc:
        for name, var in nc.variables.items():
            var.set_auto_maskandscale(False)
            attrs = {key: var.getncattr(key) for key in var.ncattrs()}
            variables[name] = (var.dimensions, var[...], attrs)
        global_attrs = {key: nc.getncattr(key) for key in nc.ncattrs()}
    return variables, global_attrs


def read_dataset(path) -> xr.Dataset:
    """Open a NetCDF file fully into memory (so that it can be replaced later).

    Raises
    ------
    ValueError
        Naming the file, where the NetCDF library fails to read what the
        header promised (a damaged file: the library raises a bare
        ``RuntimeError`` such as "NetCDF: HDF error", or an ``AttributeError``
        "NetCDF: Can't open HDF5 attribute", naming no file).
    OSError
        If the file does not exist or cannot be opened (the error names it).
    """
    import xarray as xr

    with _damage_named(path), xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


@contextlib.contextmanager
def _damage_named(path):
    """Turn what the NetCDF library raises on a damaged file (naming no file) into a ``ValueError`` naming ``path``.

    A bare ``RuntimeError`` such as "NetCDF: HDF error", or an error whose
    message starts "NetCDF:" (an ``AttributeError`` "NetCDF: Can't open HDF5
    attribute"); an ``OSError`` already names the file and passes.
    """
    try:
        yield
    except OSError:
        raise
    except Exception as error:
        if not (isinstance(error, RuntimeError) or str(error).startswith("NetCDF:")):
            raise
        raise ValueError(f"{error} while reading {path} (the file is damaged or truncated)") from error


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
