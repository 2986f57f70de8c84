"""Writing results so that a finished file is never half-written.

Every writer goes through :func:`atomic_path`: the data go to a temporary
file in the destination folder, which replaces the destination only once it
is complete. An interrupted run therefore leaves either the old file, or no
file, never a truncated one where a finished one is expected.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path`` (same suffix); move it into place on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}")
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_dataset(ds: xr.Dataset, path) -> None:
    """Write a dataset as compressed NetCDF-4, atomically."""
    encoding = {
        name: {"zlib": True, "complevel": 4}
        for name, var in ds.variables.items()
        if var.ndim > 0 and np.issubdtype(var.dtype, np.number)
    }
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)


def read_dataset(path) -> xr.Dataset:
    """Open a NetCDF file fully into memory (so that it can be replaced later)."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")


def write_json(obj, path) -> None:
    """Write JSON (numpy scalars and arrays allowed; NaN written as null), atomically."""
    text = json.dumps(_nan_to_none(obj), indent=2, sort_keys=False, default=_json_default, allow_nan=False)
    write_text(text + "\n", path)


def _nan_to_none(obj):
    if isinstance(obj, dict):
        return {k: _nan_to_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_nan_to_none(v) for v in obj]
    if isinstance(obj, (float, np.floating)) and not np.isfinite(obj):
        return None
    return obj


def write_text(text: str, path) -> None:
    """Write a text file atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def start_log(path) -> logging.Logger:
    """Send this process's log records and warnings to ``path`` (a rule's ``log:`` file)."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    logging.basicConfig(
        filename=path, filemode="w", level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s", force=True
    )
    logging.captureWarnings(True)
    return logging.getLogger("stickslip")
