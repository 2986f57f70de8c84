"""A really full device: writes onto a 256 KiB tmpfs fail naming the file, and leave nothing behind.

Needs root (or CAP_SYS_ADMIN) to mount the tmpfs; elsewhere the test is
skipped, saying why, except under CI (``CI=true``), where it fails
(tests/system/conftest.py).
"""

import errno
import subprocess

import numpy as np
import pytest
import xarray as xr

from stickslip import netcdf, storage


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


@pytest.mark.parametrize("kind", ["netcdf", "numeric-netcdf", "json", "text"])
def test_a_really_full_device_is_named_with_the_file(tiny_filesystem, kind):
    big = 1 << 20  # four times the device
    noise = xr.Dataset({"v": ("x", np.random.default_rng(1).random(big // 8))}, attrs={"title": "t"})
    write = {
        "netcdf": lambda path: netcdf.write_dataset(noise, path),
        "numeric-netcdf": lambda path: netcdf.write_numeric_dataset(noise.to_dict(data="array"), path),
        "json": lambda path: storage.write_json({"x": "a" * big}, path),
        "text": lambda path: storage.write_text("a" * big, path),
    }[kind]
    target = tiny_filesystem / f"product.{kind}"
    with pytest.raises(OSError, match=f"No space left on the device while writing {target}") as caught:
        write(target)
    assert caught.value.errno == errno.ENOSPC
    assert list(tiny_filesystem.iterdir()) == []
