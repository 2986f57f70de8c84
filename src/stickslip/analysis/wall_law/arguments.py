"""The checks of the values a solver passes to :class:`stickslip.analysis.wall_law.law.WallLaw`, and its results in the form of its input.

The law's contract: real numbers in, the same shape (and, for an
``xarray.DataArray`` or a ``pandas.Series``, the same kind) out; a clear
error naming the method, the argument, the value and its position otherwise.
"""

from __future__ import annotations

import numbers

import numpy as np


def real_array(values, name: str, method: str) -> np.ndarray:
    """``values`` as a float array of its shape, or TypeError for what is not real numbers.

    The contract of the callables of :class:`WallLaw`: real numbers in (a
    Python or numpy number, a nested sequence of them, an array of integer
    or floating dtype, an ``xarray.DataArray`` or ``pandas.Series`` of
    them), the same shape out. Refused with TypeError: None, strings and
    bytes (``"0.5"`` is not read as 0.5), booleans, complex numbers, other
    objects, and masked arrays (the law has no value for a masked element,
    and ignoring the mask would compute one: pass ``.filled(...)`` or
    ``.compressed()``).
    """
    if isinstance(values, np.ma.MaskedArray):
        raise TypeError(
            f"{method}: {name} is a masked array; the law has no value for a masked element: "
            "pass values.filled(...) or values.compressed()"
        )
    if values is None or isinstance(values, (str, bytes, bool, np.bool_)):
        raise TypeError(f"{method}: {name} = {values!r}: must be real numbers, got {type(values).__name__}")
    x = np.asarray(values)
    if x.dtype.kind == "O":  # a sequence holding something other than numbers (None, a string, ...)
        flat = x.ravel()
        bad = [v for v in flat if isinstance(v, bool) or not isinstance(v, numbers.Real)]
        if bad:
            i = next(j for j, v in enumerate(flat) if v is bad[0])
            raise TypeError(
                f"{method}: {name} = {bad[0]!r} (element {i} of {flat.size}): must be a real number, "
                f"got {type(bad[0]).__name__}"
            )
        x = x.astype(float)
    if x.dtype.kind not in "iuf":
        kind = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes", "M": "dates", "m": "durations"}
        raise TypeError(
            f"{method}: {name} holds {kind.get(x.dtype.kind, x.dtype.name)} ({x.dtype}): must be real numbers"
        )
    return x.astype(float, copy=False)


def checked_array(values, name: str, method: str, *, high: float | None, high_text: str = "") -> np.ndarray:
    """``values`` as a float array (:func:`real_array`), refusing NaN, negative values and values at or above ``high``."""
    x = real_array(values, name, method)
    flat = x.ravel()

    def first(bad):
        i = int(np.flatnonzero(bad.ravel())[0])
        return i, float(flat[i])

    bad = np.isnan(x)
    if bad.any():
        i, _ = first(bad)
        raise ValueError(f"{method}: {name} = nan (element {i} of {x.size}): not a number")
    bad = x < 0
    if bad.any():
        i, value = first(bad)
        hint = {
            "slip_velocity": "the law is odd: a reversed shear -T' slips at -V'(T')",
            "region": "the law is odd: a reversed shear -T' slips at -V'(T')",
            "tangential_force": "the law is odd: a reversed slip -V' needs -T'(V')",
            "temperature": "theta' depends on the slip's magnitude only: use theta'(|V'|)",
            "wall_slip": "give the shear stress's magnitude: the law is odd, a reversed shear slips the other way",
        }[method]
        raise ValueError(f"{method}: {name} = {value!r} (element {i} of {x.size}) is negative: {hint}")
    if high is None:
        bad = ~np.isfinite(x)
        if bad.any():
            i, value = first(bad)
            raise ValueError(f"{method}: {name} = {value!r} (element {i} of {x.size}): {name}' must be finite")
    else:
        bad = x >= high
        if bad.any():
            i, value = first(bad)
            raise ValueError(
                f"{method}: {name} = {value!r} (element {i} of {x.size}) is outside [0, {high:g}){high_text}"
            )
    return x


def shaped_like(values, result: np.ndarray, name: str, long_name: str):
    """``result`` in the form of the input ``values``: a DataArray keeps its dims and coordinates, a Series its index.

    (A DataFrame keeps its index and columns.)

    Neither xarray nor pandas is imported here: an input of theirs means they
    are loaded already. Anything else gives a numpy array of the input's
    shape, or a numpy float (a Python float) for a scalar.
    """
    module = type(values).__module__.split(".")[0]
    if module == "xarray" and hasattr(values, "coords"):
        out = values.copy(data=result)
        out.name = name
        out.attrs = {"long_name": long_name, "units": "1"}
        return out
    if module == "pandas" and hasattr(values, "columns"):  # a DataFrame: its index and columns
        return type(values)(result, index=values.index, columns=values.columns)
    if module == "pandas" and hasattr(values, "index"):
        return type(values)(result, index=values.index, name=name)
    return result[()] if result.ndim == 0 else result
