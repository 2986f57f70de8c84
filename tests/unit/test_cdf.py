"""The point format: CDF-5 encoded without the NetCDF library, read back to the bit, damage found, NetCDF-4 points read."""

import netCDF4
import numpy as np
import pytest
import xarray as xr

from stickslip import cdf, netcdf
from stickslip.forces.distributions import DEFAULT_SPEC, make_distribution
from stickslip.products import integrity
from stickslip.products.points import POINT_FORMAT, simulate_batch
from stickslip.simulation.grid import Point, distribution_id

DISTRIBUTION = distribution_id(make_distribution(DEFAULT_SPEC))
POINT = Point(DISTRIBUTION, "P", "exact", 1.0, 0.6438, 2000, 50, 3, 7, 0.4, stream=2)

#: Values a careless encoder loses: signed zero, NaN, infinities, subnormals, the extremes.
AWKWARD = np.array([0.0, -0.0, np.nan, np.inf, -np.inf, 5e-324, np.finfo(float).max, 1 / 3])


def _contents():
    """A dataset in simulate_dict's form, with every type and attribute kind a point has, and awkward values."""
    return {
        "coords": {
            "T": {"dims": ("T",), "data": np.array([0.4]), "attrs": {"long_name": "T'", "units": "1"}},
            "replica": {"dims": ("replica",), "data": np.arange(8, dtype=np.int64), "attrs": {"long_name": "r"}},
        },
        "data_vars": {
            "v": {"dims": ("T", "replica"), "data": AWKWARD[None, :], "attrs": {"long_name": "μ v", "units": "m s-1"}},
            "n": {"dims": ("T", "replica"), "data": np.iinfo(np.int64).max - np.arange(8)[None, :], "attrs": {}},
            "f": {"dims": ("replica",), "data": np.linspace(0, 1, 8, dtype=np.float32), "attrs": {"scale": 2.5}},
            "mu": {"dims": (), "data": np.float64(0.6438), "attrs": {"long_name": "mu", "units": "1"}},
        },
        "attrs": {"title": "t", "seed": 7, "tau": 1.0, "flags": np.array([1, 2], dtype=np.int32), "empty": ""},
    }


def test_a_cdf5_point_reads_back_to_the_bit_and_as_the_netcdf4_form_reads(tmp_path):
    netcdf.write_numeric_dataset(_contents(), tmp_path / "new.nc", writer="w", format="CDF5")
    netcdf.write_numeric_dataset(_contents(), tmp_path / "old.nc", writer="w", format="NETCDF4")
    assert (tmp_path / "new.nc").read_bytes()[:4] == cdf.MAGIC
    new, old = netcdf.read_numeric_dataset(tmp_path / "new.nc"), netcdf.read_numeric_dataset(tmp_path / "old.nc")
    for name, var in {**_contents()["coords"], **_contents()["data_vars"]}.items():
        expected = np.asarray(var["data"])
        assert new[name].dtype == expected.dtype and new[name].dims == tuple(var["dims"]), name
        # Byte for byte: NaN, -0.0 and the subnormal as written.
        assert new[name].values.tobytes() == expected.tobytes(), name
    new.attrs.pop("history"), old.attrs.pop("history")  # the second of writing
    xr.testing.assert_identical(new, old)
    # The NetCDF library (and xarray through it) reads the file as this package does: an ordinary NetCDF file.
    with netCDF4.Dataset(tmp_path / "new.nc") as nc:
        assert nc.data_model == "NETCDF3_64BIT_DATA"
        library = {name: nc[name][...].data for name in nc.variables}
        assert nc["v"].getncattr("long_name") == "μ v" and nc["n"].dtype == np.int64
    assert all(library[name].tobytes() == new[name].values.tobytes() for name in library)
    through = xr.open_dataset(tmp_path / "new.nc").load()
    through.attrs.pop("history")
    xr.testing.assert_identical(through, new)


def test_a_batch_writes_its_points_in_cdf5_and_a_netcdf4_point_reads_the_same(tmp_path):
    path = tmp_path / POINT.path
    simulate_batch([str(path)], {DISTRIBUTION: DEFAULT_SPEC}, {}, threads=1, code="c", record=tmp_path / "r.json",
                   writer="t")  # fmt: skip
    assert POINT_FORMAT == "CDF5" and path.read_bytes()[:4] == cdf.MAGIC
    new = integrity.read_verified_point(path)
    # The same point as an older pipeline wrote it: NetCDF-4, its checksum beside it.
    old_path = tmp_path / "old" / POINT.path
    netcdf.write_numeric_dataset(new.to_dict(data="array"), old_path, format="NETCDF4")
    integrity.write_checksum(old_path, "c")
    assert old_path.read_bytes()[:4] == b"\x89HDF"
    old = integrity.read_verified_point(old_path)
    for name in [*new.data_vars, *new.coords]:
        assert old[name].values.tobytes() == new[name].values.tobytes(), name
    assert integrity.to_simulate([path, old_path], "c") == []  # read, not simulated again, with the same code


def test_a_damaged_cdf5_point_is_found(tmp_path):
    path = tmp_path / POINT.path
    simulate_batch([str(path)], {DISTRIBUTION: DEFAULT_SPEC}, {}, threads=1, code="c", record=tmp_path / "r.json",
                   writer="t")  # fmt: skip
    content = path.read_bytes()
    flipped = bytearray(content)
    flipped[-3] ^= 1  # one bit of the last value
    path.write_bytes(bytes(flipped))
    assert "sha256 mismatch" in integrity.damage(path)
    with pytest.raises(integrity.CorruptPoint, match="sha256 mismatch"):
        integrity.read_verified_point(path)
    path.write_bytes(content[:-16])
    assert "truncated" in integrity.damage(path, full=False)
    with pytest.raises(integrity.CorruptPoint):
        integrity.to_simulate([path], "c")
    # Read without its checksum, a truncated file is named, not decoded into garbage.
    with pytest.raises(ValueError, match=f"truncated.* while reading {path}"):
        netcdf.read_numeric_dataset(path)
    path.write_bytes(content[:200])
    with pytest.raises(ValueError, match=f"while reading {path}"):
        netcdf.read_numeric_dataset(path)


def test_the_encoder_refuses_what_it_cannot_store():
    with pytest.raises(TypeError, match="has no NetCDF classic type"):
        cdf.encode({"x": 2}, {"s": (("x",), np.array(["a", "b"]), {})}, {})
    with pytest.raises(TypeError, match="attribute 'when'"):
        cdf.encode({}, {}, {"when": np.datetime64("2000-01-01")})
    with pytest.raises(ValueError, match="shape"):
        cdf.encode({"x": 2}, {"v": (("x",), np.zeros(3), {})}, {})
    with pytest.raises(ValueError, match="size 0"):
        cdf.encode({"x": 0}, {}, {})
    with pytest.raises(cdf.CDFError, match="not a CDF-5 file"):
        cdf.decode(b"\x89HDF\r\n")
