"""The atomic writers: permissions under the umask, a full disk named as such, the two NetCDF writers alike."""

import errno
import os

import numpy as np
import pytest
import xarray as xr

from stickslip import __version__, netcdf, storage
from stickslip.figures.dynamics import figure_schematic
from stickslip.figures.style import save_figure


def _dataset(n=16):
    return xr.Dataset({"v": ("x", np.arange(n, dtype=float), {"long_name": "v", "units": "1"})}, attrs={"title": "t"})


def _numeric_contents(n=16):
    """A dataset in xarray's dict form, as stickslip.simulation.replicas.simulate_dict gives one."""
    return _dataset(n).to_dict(data="array")


def _write_each_kind(folder):
    """One product of each kind the pipeline writes; returns their paths."""
    netcdf.write_dataset(_dataset(), folder / "a.nc")
    netcdf.write_numeric_dataset(_numeric_contents(), folder / "point.nc")
    storage.write_json({"x": 1.0}, folder / "a.json")
    storage.write_text("# a\n", folder / "a.md")
    return [
        folder / "a.nc",
        folder / "point.nc",
        folder / "a.json",
        folder / "a.md",
        *save_figure(figure_schematic(), folder / "fig"),
    ]


def test_a_failed_write_keeps_the_previous_file_and_leaves_no_temporary(tmp_path):
    storage.write_text("old\n", tmp_path / "a.md")
    with pytest.raises(RuntimeError), storage.atomic_path(tmp_path / "a.md") as tmp:
        tmp.write_text("half")
        raise RuntimeError("interrupted")
    assert (tmp_path / "a.md").read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.md"]


def test_a_library_error_on_a_full_device_is_reported_as_no_space(tmp_path, monkeypatch):
    """netCDF4 says "NetCDF: HDF error" when the disk fills; the writer checks the device and says so."""
    netcdf.write_dataset(_dataset(), tmp_path / "a.nc")
    before = (tmp_path / "a.nc").read_bytes()

    def hdf_error(self, *args, **kwargs):
        raise RuntimeError("NetCDF: HDF error")

    full = os.statvfs_result((4096, 4096, 1000, 0, 0, 1000, 0, 0, 0, 255))
    monkeypatch.setattr(xr.Dataset, "to_netcdf", hdf_error)
    monkeypatch.setattr(storage.os, "statvfs", lambda folder: full)
    with pytest.raises(OSError, match=r"No space left on the device while writing .*a\.nc") as caught:
        netcdf.write_dataset(_dataset(), tmp_path / "a.nc")
    assert caught.value.errno == errno.ENOSPC
    assert (tmp_path / "a.nc").read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.nc"]


def test_other_errors_are_not_called_a_full_disk(tmp_path, monkeypatch):
    def hdf_error(self, *args, **kwargs):
        raise RuntimeError("NetCDF: HDF error")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", hdf_error)
    with pytest.raises(RuntimeError, match="HDF error"):
        netcdf.write_dataset(_dataset(), tmp_path / "a.nc")


def _layout(path):
    """What a NetCDF reader sees of a file but its history line.

    The dimensions, and per variable its type, dimensions, compression,
    chunking and attributes (with their types).
    """
    import netCDF4

    def attributes(thing):
        # repr: a NaN _FillValue then equals itself.
        return {
            k: (type(v).__name__, repr(np.asarray(v).tolist())) for k, v in thing.__dict__.items() if k != "history"
        }

    with netCDF4.Dataset(path) as nc:
        return {
            "dimensions": {name: len(dim) for name, dim in nc.dimensions.items()},
            "attributes": attributes(nc),
            "variables": [
                (name, str(v.dtype), v.dimensions, v.filters(), v.chunking(), attributes(v))
                for name, v in nc.variables.items()
            ],
        }


def test_the_numeric_writer_writes_what_write_dataset_writes(tmp_path):
    """A point as scripts/simulate.py writes it (netCDF4 alone) and as write_dataset writes simulate's dataset."""
    from stickslip import provenance
    from stickslip.simulation.replicas import simulate, simulate_dict

    arguments = dict(mu=0.6438, intervals=2000, burn_in=10, replicas=3, seed=7, stream=2)
    contents = simulate_dict([0.3, 0.6], **arguments)
    contents["attrs"].update(provenance.attributes())
    netcdf.write_numeric_dataset(contents, tmp_path / "numeric.nc", writer="w")
    dataset = simulate([0.3, 0.6], **arguments)
    dataset.attrs.update(provenance.attributes())
    netcdf.write_dataset(dataset, tmp_path / "xarray.nc", writer="w")

    assert _layout(tmp_path / "numeric.nc") == _layout(tmp_path / "xarray.nc")
    numeric, reference = netcdf.read_dataset(tmp_path / "numeric.nc"), netcdf.read_dataset(tmp_path / "xarray.nc")
    assert numeric.attrs.pop("history").endswith("stickslip " + __version__ + ": w")
    reference.attrs.pop("history")
    xr.testing.assert_identical(numeric, reference)
    assert "mu" in numeric.coords and numeric["velocity_mean"].encoding["zlib"]

    # Its own reader gives what xarray reads, missing values (NaN) and the variables' order included.
    contents["data_vars"]["velocity_mean"]["data"][0, 1] = np.nan
    netcdf.write_numeric_dataset(contents, tmp_path / "numeric.nc", writer="w")
    by_xarray, by_netcdf4 = (
        netcdf.read_dataset(tmp_path / "numeric.nc"),
        netcdf.read_numeric_dataset(tmp_path / "numeric.nc"),
    )
    xr.testing.assert_identical(by_netcdf4, by_xarray)
    assert list(by_netcdf4.variables) == list(by_xarray.variables) and np.isnan(by_netcdf4["velocity_mean"][0, 1])
    assert {name: var.dtype for name, var in by_netcdf4.variables.items()} == {
        name: var.dtype for name, var in by_xarray.variables.items()
    }


def test_the_numeric_reader_refuses_a_file_that_needs_decoding_and_names_a_damaged_one(tmp_path):
    # Written by write_dataset: a time, which xarray decodes and the numeric reader would not.
    times = xr.Dataset({"t": ("x", np.array(["2020-01-01", "2020-01-02"], dtype="datetime64[ns]"))})
    netcdf.write_dataset(times, tmp_path / "times.nc")
    with pytest.raises(ValueError, match=r"times\.nc: variable 't' is not one write_numeric_dataset writes"):
        netcdf.read_numeric_dataset(tmp_path / "times.nc")
    netcdf.write_numeric_dataset(_numeric_contents(4000), tmp_path / "point.nc")
    data = (tmp_path / "point.nc").read_bytes()
    (tmp_path / "point.nc").write_bytes(data[: len(data) // 2])
    with pytest.raises((ValueError, OSError), match=r"point\.nc"):
        netcdf.read_numeric_dataset(tmp_path / "point.nc")


@pytest.mark.parametrize("values, dtype", [(["a", "b"], "<U1"), ([True, False], "bool")])
def test_the_numeric_writer_refuses_what_is_not_numeric(tmp_path, values, dtype):
    contents = xr.Dataset({"label": ("x", np.array(values))}).to_dict(data="array")
    with pytest.raises(TypeError, match=f"label: {dtype} is not numeric"):
        netcdf.write_numeric_dataset(contents, tmp_path / "a.nc")
    assert list(tmp_path.iterdir()) == []
