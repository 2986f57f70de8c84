"""A NetCDF file damaged where the library itself fails: for the tests of the readers' errors."""

import netCDF4
import pytest


def damaged_copy(source, tmp_path):
    """A copy of ``source`` with 3 bytes flipped where netCDF4 itself then raises a RuntimeError reading the data."""
    data = source.read_bytes()
    damaged = tmp_path / "damaged.nc"
    for offset in range(len(data) - 3, 0, -13):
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
