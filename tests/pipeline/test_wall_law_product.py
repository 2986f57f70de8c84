"""The wall law as the pipeline writes it: the product of the tiny run's ``wall_law`` rule, read back.

Its CF compliance is checked in tests/system/test_cf.py.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest
import xarray as xr
from damaged import damaged_copy

from stickslip.analysis.wall_law.law import REGIONS, WallLaw
from stickslip.netcdf import read_dataset, write_dataset

MUETH = {"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}


@pytest.fixture(scope="module")
def product(tiny_run):
    return tiny_run / "results/test/wall_law.nc"


def test_round_trip_file_to_callables_to_the_dataset(tiny_run, product):
    ds = read_dataset(tiny_run / "results/test/dataset.nc")
    fits = read_dataset(tiny_run / "results/test/fits.nc")
    law = WallLaw.from_file(product)  # one curve: no curve= needed
    assert law.curve == "mueth" and law.mu == float(ds["mu"])
    T, V, theta = ds["T"].values, ds["velocity_mean_pooled"].values, ds["temperature_pooled"].values
    np.testing.assert_array_equal(law.slip_velocity(T), V)
    np.testing.assert_array_equal(law.temperature(V), theta)
    np.testing.assert_array_equal(law.tangential_force(V), T)
    assert law.metadata["distribution_spec"] == MUETH
    for name in ("alpha", "c1", "beta", "c2", "slip_length"):
        primary = str(fits["primary_convention"].sel(constant=name).values)
        entry = law.constants[name]
        assert entry["convention"] == primary
        assert entry["estimate"] == float(fits["estimate"].sel(constant=name, convention=primary))
        assert entry["ci_low"] <= entry["estimate"] <= entry["ci_high"]

    out = read_dataset(product)
    np.testing.assert_array_equal(out["velocity"].values[0], V)
    np.testing.assert_array_equal(out["velocity_se"].values[0], ds["velocity_mean_se"].values)
    # The dense table is the callables on the grid, and its jackknife SE equals the replica SE at the points
    grid = out["T_grid"].values
    np.testing.assert_array_equal(out["slip_velocity"].values[0], law.slip_velocity(grid))
    np.testing.assert_array_equal(out["wall_temperature"].values[0], law.temperature(law.slip_velocity(grid)))
    names = [name for name, _ in REGIONS.values()]
    assert [names[code] for code in out["region"].values[0]] == law.region(grid).tolist()
    at = [int(np.flatnonzero(np.isclose(grid, t, rtol=0, atol=1e-12))[0]) for t in T]
    np.testing.assert_allclose(out["slip_velocity_se"].values[0, at], ds["velocity_mean_se"].values, rtol=1e-10)


def test_the_csv_is_the_dense_table(tiny_run, product):
    out = read_dataset(product)
    with open(tiny_run / "results/test/wall_law.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["curve", "distribution_id", "mu", "T", "V", "V_se", "theta", "theta_se", "region"]
    assert len(rows) == out.sizes["T_grid"]  # unit-mean forces: every T' of the grid is below T'_C = 1
    for column, variable in (
        ("T", "T_grid"),
        ("V", "slip_velocity"),
        ("V_se", "slip_velocity_se"),
        ("theta", "wall_temperature"),
        ("theta_se", "wall_temperature_se"),
    ):
        values = out[variable].values if variable == "T_grid" else out[variable].values[0]
        np.testing.assert_array_equal([float(r[column]) for r in rows], values)
    names = [name for name, _ in REGIONS.values()]
    assert [r["region"] for r in rows] == [names[c] for c in out["region"].values[0]]
    assert {r["distribution_id"] for r in rows} == {str(out["distribution_id"].values[0])}


def test_the_rule_writes_a_cf_product_with_its_log_and_benchmark(tiny_run, product):
    assert (tiny_run / "results/logs/test/wall_law.log").read_text().count("mueth: regions") == 1
    assert (tiny_run / "results/benchmarks/test/wall_law.tsv").is_file()
    out = xr.open_dataset(product)
    for name, var in out.variables.items():
        assert "long_name" in var.attrs, name
        if var.dtype.kind in "fiu":
            assert var.attrs.get("units") == "1", name
    assert out.attrs["estimator"] == "time" and "Snakemake rule wall_law" in out.attrs["history"]
    for key in ("stickslip_version", "git_commit", "config", "source_dataset", "source_fits"):
        assert out.attrs.get(key), key
    out.close()


def test_a_curve_is_chosen_by_name(tmp_path, product):
    one = read_dataset(product)
    two = xr.concat(
        [one, one.assign_coords(curve=["other"])], dim="curve", data_vars="minimal", coords="different", compat="equals"
    )
    path = tmp_path / "two.nc"
    write_dataset(two, path)
    with pytest.raises(ValueError, match=r"holds 2 curves: choose one with curve= \('mueth', 'other'\)"):
        WallLaw.from_file(path)
    with pytest.raises(ValueError, match=r"curve = 'nonesuch' is not in .*two\.nc': choose one of 'mueth', 'other'"):
        WallLaw.from_file(path, curve="nonesuch")
    assert WallLaw.from_file(path, curve="other").curve == "other"


def test_a_damaged_product_is_a_value_error_naming_it(tmp_path, product):
    damaged = damaged_copy(product, tmp_path)
    with pytest.raises(ValueError, match=f"wall law file '{damaged}' cannot be read as NetCDF"):
        WallLaw.from_file(damaged)
