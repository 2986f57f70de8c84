"""The one atomic writer: permissions under the umask, and a full disk named as such."""

import errno
import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from stickslip import io
from stickslip.plotting import figure_schematic, save_figure


def _dataset(n=16):
    return xr.Dataset({"v": ("x", np.arange(n, dtype=float), {"long_name": "v", "units": "1"})}, attrs={"title": "t"})


def _write_each_kind(folder):
    """One product of each kind the pipeline writes; returns their paths."""
    io.write_dataset(_dataset(), folder / "a.nc")
    io.write_json({"x": 1.0}, folder / "a.json")
    io.write_text("# a\n", folder / "a.md")
    return [folder / "a.nc", folder / "a.json", folder / "a.md", *save_figure(figure_schematic(), folder / "fig")]


@pytest.mark.parametrize("umask", [0o022, 0o027, 0o077])
def test_products_get_the_mode_open_would_give(tmp_path, umask):
    # In a child process: the umask is process-wide, and setting it here would race with other tests' threads.
    code = f"""
import os, pathlib, sys
sys.path.insert(0, {os.path.dirname(__file__)!r})
os.umask({umask})
from test_io import _write_each_kind
folder = pathlib.Path({str(tmp_path)!r})
for path in _write_each_kind(folder):
    print(path.name, oct(path.stat().st_mode & 0o777))
with open(folder / "plain.txt", "w"):
    pass
print("plain.txt", oct((folder / "plain.txt").stat().st_mode & 0o777))
"""
    modes = dict(
        line.split()
        for line in subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        ).stdout.splitlines()
    )
    assert modes.pop("plain.txt") == oct(0o666 & ~umask)
    assert set(modes) == {"a.nc", "a.json", "a.md", "fig.pdf", "fig.png"}
    assert set(modes.values()) == {oct(0o666 & ~umask)}


def test_a_failed_write_keeps_the_previous_file_and_leaves_no_temporary(tmp_path):
    io.write_text("old\n", tmp_path / "a.md")
    with pytest.raises(RuntimeError), io.atomic_path(tmp_path / "a.md") as tmp:
        tmp.write_text("half")
        raise RuntimeError("interrupted")
    assert (tmp_path / "a.md").read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.md"]


def test_a_library_error_on_a_full_device_is_reported_as_no_space(tmp_path, monkeypatch):
    """netCDF4 says "NetCDF: HDF error" when the disk fills; the writer checks the device and says so."""
    io.write_dataset(_dataset(), tmp_path / "a.nc")
    before = (tmp_path / "a.nc").read_bytes()

    def hdf_error(self, *args, **kwargs):
        raise RuntimeError("NetCDF: HDF error")

    full = os.statvfs_result((4096, 4096, 1000, 0, 0, 1000, 0, 0, 0, 255))
    monkeypatch.setattr(xr.Dataset, "to_netcdf", hdf_error)
    monkeypatch.setattr(io.os, "statvfs", lambda folder: full)
    with pytest.raises(OSError, match=r"No space left on the device while writing .*a\.nc") as caught:
        io.write_dataset(_dataset(), tmp_path / "a.nc")
    assert caught.value.errno == errno.ENOSPC
    assert (tmp_path / "a.nc").read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.nc"]


def test_other_errors_are_not_called_a_full_disk(tmp_path, monkeypatch):
    def hdf_error(self, *args, **kwargs):
        raise RuntimeError("NetCDF: HDF error")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", hdf_error)
    with pytest.raises(RuntimeError, match="HDF error"):
        io.write_dataset(_dataset(), tmp_path / "a.nc")


@pytest.fixture
def tiny_filesystem(tmp_path):
    """A 256 KiB tmpfs; where mounting is not permitted (not root, no CAP_SYS_ADMIN) the test is skipped."""
    folder = tmp_path / "tiny"
    folder.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(folder)], capture_output=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a small tmpfs here: {mounted.stderr.decode().strip()}")
    yield folder
    # Lazily: a failed NetCDF write can leave the library holding the file open.
    subprocess.run(["umount", "--lazy", str(folder)], check=True)


@pytest.mark.parametrize("kind", ["netcdf", "json", "text"])
def test_a_really_full_device_is_named_with_the_file(tiny_filesystem, kind):
    big = 1 << 20  # four times the device
    write = {
        "netcdf": lambda path: io.write_dataset(
            xr.Dataset({"v": ("x", np.random.default_rng(1).random(big // 8))}, attrs={"title": "t"}), path
        ),
        "json": lambda path: io.write_json({"x": "a" * big}, path),
        "text": lambda path: io.write_text("a" * big, path),
    }[kind]
    target = tiny_filesystem / f"product.{kind}"
    with pytest.raises(OSError, match=f"No space left on the device while writing {target}") as caught:
        write(target)
    assert caught.value.errno == errno.ENOSPC
    assert list(tiny_filesystem.iterdir()) == []
