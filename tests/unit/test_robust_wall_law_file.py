"""A damaged wall_law.nc: a ValueError naming it, never opened in the reading process, and a good file loads after it.

The NetCDF library, on some damaged files, fails on every file opened after
them in the same process (good ones too) or crashes it. ``WallLaw.from_file``
compares the bytes with the checksum written beside the product, or, with
none, has a child process read the file first.
"""

from __future__ import annotations

import numpy as np
import pytest
from damaged import damaged_copy
from test_wall_law_contract import product_file

from stickslip import WallLaw
from stickslip.products.integrity import checksum_path, write_checksum


@pytest.fixture
def good(tmp_path):
    return product_file(tmp_path / "good.nc", ["distribution=mine"], ["mine"]).read_bytes()


def _opened_in_process(monkeypatch):
    """The paths the NetCDF library of this process is asked to open."""
    import netCDF4

    opened, real = [], netCDF4.Dataset

    def spy(path, *args, **kwargs):
        opened.append(str(path))
        return real(path, *args, **kwargs)

    monkeypatch.setattr(netCDF4, "Dataset", spy)
    return opened


def test_with_its_checksum_every_flipped_byte_is_named_and_never_opened(tmp_path, good, monkeypatch):
    path = tmp_path / "wall_law.nc"
    path.write_bytes(good)
    write_checksum(path)
    assert WallLaw.from_file(path).curve == "distribution=mine"
    rng = np.random.default_rng(34)
    # Single flipped bits anywhere (most land in the data, which the library reads without complaint)
    # and the damage where the library itself fails.
    cases = [bytes(good[:i]) + bytes([good[i] ^ (1 << int(rng.integers(8)))]) + bytes(good[i + 1 :]) for i in
             rng.choice(len(good), 60, replace=False)]  # fmt: skip
    (tmp_path / "library").mkdir()
    cases.append(damaged_copy(tmp_path / "good.nc", tmp_path / "library").read_bytes())
    opened = _opened_in_process(monkeypatch)
    for damaged in cases:
        path.write_bytes(damaged)
        with pytest.raises(ValueError, match=f"wall law file '{path}' is damaged: .*delete it and run snakemake"):
            WallLaw.from_file(path)
        assert opened == []
    # The same path, good again after every refusal: it loads in this process (nothing of the refused
    # files was kept, and none of them reached the library to leave it failing).
    path.write_bytes(good)
    assert WallLaw.from_file(path).curve == "distribution=mine"
    assert opened == [str(path)]


def test_without_a_checksum_a_file_the_library_fails_on_is_named_and_only_a_child_opens_it(tmp_path, good, monkeypatch):
    (tmp_path / "library").mkdir()
    damaged = damaged_copy(tmp_path / "good.nc", tmp_path / "library")
    assert not checksum_path(damaged).exists()
    opened = _opened_in_process(monkeypatch)
    with pytest.raises(ValueError, match=f"wall law file '{damaged}' cannot be read as NetCDF: .*damaged"):
        WallLaw.from_file(damaged)
    assert opened == []
    damaged.write_bytes(good)
    assert WallLaw.from_file(damaged).curve == "distribution=mine"
    assert opened == [str(damaged)]


def test_a_checksum_of_another_file_is_refused_naming_it(tmp_path, good):
    path = tmp_path / "wall_law.nc"
    path.write_bytes(good)
    write_checksum(path)
    checksum_path(path).write_text(checksum_path(path).read_text().replace("wall_law.nc", "other.nc"))
    with pytest.raises(ValueError, match="names another file or is damaged; delete it and run snakemake"):
        WallLaw.from_file(path)
