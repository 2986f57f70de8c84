"""NetCDF products following the CF conventions, version 1.10, written atomically and read back.

:func:`write_dataset` makes every NetCDF product follow CF-1.10 in one
place: it sets ``Conventions`` and appends a ``history`` line, keeps
``_FillValue`` off coordinates, and stores string dimension coordinates as
character arrays. :func:`write_numeric_dataset` writes numeric datasets the
same way (the same rules, from the same functions) without xarray, for the
processes that do not otherwise load it: the Snakemake process that plans a
call (it stores empirical tables, :mod:`stickslip.forces.tables`, as
NetCDF-4 with netCDF4) and the batches of points (CDF-5, encoded by
:mod:`stickslip.cdf`). Every file goes through
:func:`stickslip.storage.atomic_path` (docs/guide/reproducing.md).
"""

from __future__ import annotations

import contextlib
import datetime
from typing import TYPE_CHECKING

import numpy as np

from . import __version__
from .storage import atomic_path

if TYPE_CHECKING:
    # Imported where a dataset is read or written with it: planning a call
    # and simulating a batch never import xarray (nor pandas, which it loads).
    import xarray as xr

#: The CF version the products follow (the global ``Conventions`` attribute).
CF_CONVENTIONS = "CF-1.10"


def write_dataset(ds: xr.Dataset, path, *, writer: str = "stickslip.netcdf.write_dataset") -> None:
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
    contents: dict, path, *, writer: str = "stickslip.netcdf.write_numeric_dataset", format: str = "NETCDF4"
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
