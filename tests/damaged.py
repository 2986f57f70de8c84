"""A NetCDF file damaged where the library itself fails: for the tests of the readers' errors."""

import re

import netCDF4
import pytest

#: The signature of an HDF5 version-1 B-tree node: the index of a chunked (compressed) variable's chunks.
#: Damaged, the file still opens, and reading that variable fails in the library itself.
_CHUNK_INDEX = re.compile(rb"TREE")


def damaged_copy(source, tmp_path):
    """A copy of ``source`` with 3 bytes flipped where netCDF4 itself then raises a RuntimeError reading the data.

    The chunk indexes are tried first, the last one first (one try each,
    where a scan of the file from its end takes hundreds), then every 13th
    offset from the end: whatever the layout a library version writes, a
    damage the library fails on is found, and each is checked by reading
    the damaged copy.
    """
    data = source.read_bytes()
    damaged = tmp_path / "damaged.nc"
    indexes = [match.start() for match in _CHUNK_INDEX.finditer(data)][::-1]
    for offset in [*indexes, *range(len(data) - 3, 0, -13)]:
        flipped = bytearray(data)
        flipped[offset : offset + 3] = bytes(b ^ 0xFF for b in flipped[offset : offset + 3])
        damaged.write_bytes(bytes(flipped))
        try:
            with netCDF4.Dataset(damaged) as nc:
                for var in nc.variables.values():
                    var[...]
        except RuntimeError:
            return damaged
        except Exception:
            continue
    pytest.fail(f"no 3 flipped bytes of {source} make netCDF4 raise a RuntimeError")
