"""NetCDF files in the CDF-5 classic format, encoded and decoded in memory without the NetCDF library.

A simulated point is a few hundred numbers under a few dozen attributes. The
NetCDF library spends most of the time of such a file setting up its header
(HDF5 for NetCDF-4, and still its own machinery for the classic formats),
far more than the file system needs to store the bytes. This module writes
the classic format of the NetCDF specification, version 5 (``CDF-5``: 64-bit
sizes and offsets, every integer and float type), directly: the header, then
each variable's values, big-endian, each padded to four bytes. The files are
ordinary NetCDF files: the NetCDF library, ``ncdump`` and xarray read them
(``tests/unit/test_cdf.py`` compares with the library's reading).

Only what the numeric datasets need is written: fixed-size dimensions (no
record dimension), numeric variables, numeric and text attributes.
:func:`decode` reads such files back; other files (NetCDF-4, a record
dimension) are for the NetCDF library (:func:`is_cdf5` tells).
"""

from __future__ import annotations

import math
import struct

import numpy as np

#: The first bytes of a CDF-5 file.
MAGIC = b"CDF\x05"

_DIMENSION, _VARIABLE, _ATTRIBUTE = 10, 11, 12
_CHAR = 2
#: NetCDF external type -> numpy dtype (big-endian, as stored).
_DTYPES = {
    1: np.dtype(">i1"),
    3: np.dtype(">i2"),
    4: np.dtype(">i4"),
    5: np.dtype(">f4"),
    6: np.dtype(">f8"),
    7: np.dtype(">u1"),
    8: np.dtype(">u2"),
    9: np.dtype(">u4"),
    10: np.dtype(">i8"),
    11: np.dtype(">u8"),
}
_TYPES = {dtype.newbyteorder("="): code for code, dtype in _DTYPES.items()}


class CDFError(ValueError):
    """Bytes that are not a CDF-5 file this module can decode (damaged, truncated, or another format)."""


def is_cdf5(head: bytes) -> bool:
    """Whether bytes starting a file are those of a CDF-5 file."""
    return head[:4] == MAGIC


def _pad(n: int) -> bytes:
    return b"\0" * (-n % 4)


def _name(name: str) -> bytes:
    raw = name.encode("utf-8")
    return struct.pack(">q", len(raw)) + raw + _pad(len(raw))


def _type_of(dtype) -> int:
    try:
        return _TYPES[np.dtype(dtype).newbyteorder("=")]
    except KeyError:
        raise TypeError(f"{np.dtype(dtype)} has no NetCDF classic type") from None


def _attribute(name: str, value) -> bytes:
    """One attribute: text as characters (UTF-8), a number or numbers in their type (booleans as bytes)."""
    if isinstance(value, str):
        raw, code, count = value.encode("utf-8"), _CHAR, len(value.encode("utf-8"))
    else:
        array = np.asarray(value)
        if array.dtype.kind == "b":
            array = array.astype("i1")
        if array.dtype.kind not in "iuf":
            raise TypeError(f"attribute {name!r}: {array.dtype} is neither text nor numbers")
        code, count = _type_of(array.dtype), array.size
        raw = np.ascontiguousarray(array.ravel(), dtype=_DTYPES[code]).tobytes()
    return _name(name) + struct.pack(">iq", code, count) + raw + _pad(len(raw))


def _attributes(attrs: dict) -> bytes:
    if not attrs:
        return struct.pack(">iq", 0, 0)
    return struct.pack(">iq", _ATTRIBUTE, len(attrs)) + b"".join(_attribute(k, v) for k, v in attrs.items())


def encode(dimensions: dict, variables: dict, attrs: dict) -> bytes:
    """A CDF-5 file's bytes.

    Parameters
    ----------
    dimensions : dict
        Dimension name -> size (a positive int), in the file's order.
    variables : dict
        Variable name -> ``(dims, array, attrs)``: the names of its dimensions,
        its values (numeric, of the shape the dimensions give), its attributes.
    attrs : dict
        The global attributes: text, or numbers.

    Returns
    -------
    bytes
        The file, values stored exactly (big-endian, as the format asks).
    """
    index = {name: i for i, name in enumerate(dimensions)}
    for name, size in dimensions.items():
        if int(size) < 1:
            raise ValueError(f"dimension {name!r}: size {size}; only fixed sizes of at least 1 are written")
    arrays = {}
    for name, (dims, data, _) in variables.items():
        array = np.asarray(data)
        shape = tuple(int(dimensions[dim]) for dim in dims)
        if array.shape != shape:
            raise ValueError(f"variable {name!r}: shape {array.shape}, but its dimensions {tuple(dims)} give {shape}")
        arrays[name] = np.ascontiguousarray(array, dtype=_DTYPES[_type_of(array.dtype)]).tobytes()
    head = [MAGIC, struct.pack(">q", 0)]
    if dimensions:
        head.append(struct.pack(">iq", _DIMENSION, len(dimensions)))
        head += [_name(name) + struct.pack(">q", int(size)) for name, size in dimensions.items()]
    else:
        head.append(struct.pack(">iq", 0, 0))
    head.append(_attributes(attrs))
    # Each variable's entry ends with its offset, 8 bytes whatever its value: the header's
    # length is known before the offsets are.
    entries = []
    for name, (dims, data, var_attrs) in variables.items():
        entry = _name(name) + struct.pack(">q", len(dims)) + b"".join(struct.pack(">q", index[d]) for d in dims)
        size = len(arrays[name])
        vsize = size + -size % 4
        entries.append(entry + _attributes(var_attrs) + struct.pack(">iq", _type_of(np.asarray(data).dtype), vsize))
    head.append(struct.pack(">iq", _VARIABLE, len(variables)) if variables else struct.pack(">iq", 0, 0))
    offset = sum(map(len, head)) + sum(len(entry) + 8 for entry in entries)
    body = []
    for entry, name in zip(entries, variables, strict=True):
        head.append(entry + struct.pack(">q", offset))
        body.append(arrays[name] + _pad(len(arrays[name])))
        offset += len(body[-1])
    return b"".join(head + body)


class _Reader:
    """Reads the header's fields in order, from a position."""

    def __init__(self, data: bytes):
        self.data, self.at, self.end = data, 0, len(data)

    def _unpack(self, fmt: struct.Struct):
        if self.at + fmt.size > self.end:
            raise CDFError("the file ends before its header does (truncated)")
        value = fmt.unpack_from(self.data, self.at)
        self.at += fmt.size
        return value

    def take(self, n: int) -> bytes:
        """``n`` bytes, then the padding to four."""
        if n < 0 or self.at + n > self.end:
            raise CDFError("the file ends before its header does (truncated)")
        chunk = self.data[self.at : self.at + n]
        self.at += n + -n % 4
        return chunk

    def int32(self) -> int:
        return self._unpack(_INT32)[0]

    def int64(self) -> int:
        return self._unpack(_INT64)[0]

    def name(self) -> str:
        return self.take(self.int64()).decode("utf-8")

    def values(self, code: int, count: int):
        if code == _CHAR:
            return self.take(count).decode("utf-8")
        if code not in _DTYPES:
            raise CDFError(f"unknown NetCDF type {code}")
        dtype = _DTYPES[code]
        array = np.frombuffer(self.take(count * dtype.itemsize), dtype).astype(dtype.newbyteorder("="))
        # As the NetCDF library gives them: one number as a numpy scalar.
        return array[0] if count == 1 else array

    def attributes(self) -> dict:
        tag, count = self._unpack(_TAG)
        if tag not in (0, _ATTRIBUTE) or (tag == 0 and count):
            raise CDFError("damaged attribute list")
        attrs = {}
        for _ in range(count):
            name = self.name()
            code, n = self._unpack(_TAG)
            attrs[name] = self.values(code, n)
        return attrs


_INT32, _INT64, _TAG = struct.Struct(">i"), struct.Struct(">q"), struct.Struct(">iq")


def decode(data: bytes) -> tuple[dict, dict, dict]:
    """The dimensions, variables and global attributes of a CDF-5 file's bytes (:func:`encode` undone).

    Returns
    -------
    dimensions : dict
        Name -> size.
    variables : dict
        Name -> ``(dims, array, attrs)``, the arrays in native byte order,
        a scalar variable as a 0-d array.
    attrs : dict
        The global attributes: text as ``str``, one number as a numpy
        scalar, several as an array (as the NetCDF library reads them).

    Raises
    ------
    CDFError
        If the bytes are not a CDF-5 file without a record dimension, or
        are truncated.
    """
    if not is_cdf5(data):
        raise CDFError("not a CDF-5 file")
    read = _Reader(data)
    read.at = 4
    if read.int64() != 0:
        raise CDFError("a file with a record dimension (not written here)")
    tag, count = read.int32(), read.int64()
    if tag not in (0, _DIMENSION):
        raise CDFError("damaged dimension list")
    dimensions = {}
    for _ in range(count):
        name = read.name()
        dimensions[name] = read.int64()
    names = list(dimensions)
    attrs = read.attributes()
    tag, count = read.int32(), read.int64()
    if tag not in (0, _VARIABLE):
        raise CDFError("damaged variable list")
    variables = {}
    for _ in range(count):
        name = read.name()
        ndims = read.int64()
        try:
            dims = tuple(names[read.int64()] for _ in range(ndims))
        except IndexError:
            raise CDFError(f"variable {name!r} names a dimension the file has not") from None
        var_attrs = read.attributes()
        code, _vsize, begin = read.int32(), read.int64(), read.int64()
        if code not in _DTYPES:
            raise CDFError(f"variable {name!r}: unknown NetCDF type {code}")
        dtype = _DTYPES[code]
        shape = tuple(dimensions[dim] for dim in dims)
        size = math.prod(shape) * dtype.itemsize
        if begin < 0 or begin + size > len(data):
            raise CDFError(f"variable {name!r}: the file ends before its values do (truncated)")
        array = np.frombuffer(data, dtype, count=size // dtype.itemsize, offset=begin).reshape(shape)
        variables[name] = (dims, array.astype(dtype.newbyteorder("=")), var_attrs)
    return dimensions, variables, attrs
