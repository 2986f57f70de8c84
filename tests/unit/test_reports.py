"""One record per constant, fits read back from NetCDF, and one renderer for every report."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from stickslip import netcdf, render, storage
from stickslip.analysis.checks import summary
from stickslip.analysis.comparison import paper as comparison
from stickslip.analysis.fitting import goodness, least_squares, run_fits
from stickslip.analysis.fitting import product as fits_product
from stickslip.model import laws
from stickslip.model.constants import COMPARED, CONSTANTS, REPORTED
from stickslip.products.datasets import add_pooled_statistics
from stickslip.reports import comparison as comparison_report
from stickslip.reports import summary as summary_report

# -- the records -------------------------------------------------------------------


def test_every_table_of_constants_derives_from_the_records():
    assert laws.PAPER_CONSTANTS == {n: CONSTANTS[n].paper for n in COMPARED}
    assert laws.PAPER_ROUNDING == {n: CONSTANTS[n].paper_rounding for n in COMPARED}
    assert set(COMPARED) == {n for n in REPORTED if CONSTANTS[n].paper is not None}
    for name, constant in CONSTANTS.items():
        law = laws.LAWS[constant.law]
        assert name in law.parameters
        (primary,) = (c for c in law.conventions if c.name == constant.primary_convention)
        assert name in primary.constants
        assert constant.units == "1" and constant.long_name and constant.latex.startswith("$")
    for name, convention in least_squares.PRIMARY_CONVENTION.items():
        assert convention == CONSTANTS[name].primary_convention
        assert name in least_squares.CONVENTION_CONSTANTS[convention]
    assert summary.MU_SCALING == {"alpha": 0, "beta": 0, "c1": 1, "c2": "2-beta", "slip_length": 1, "T_yield": 0}
    assert CONSTANTS["c2"].scaled_symbol == "c2/μ^(2−β)" and CONSTANTS["slip_length"].scaled_symbol == "k/μ"


def test_each_law_predicts_with_its_declared_parameters():
    T = np.array([0.2, 0.5, 0.8])
    fit = {"alpha": 0.3, "c1": 0.5, "c2": 1.2, "beta": 1.5, "slip_length": 0.2, "T_yield": 0.1}
    V = laws.velocity_force_law(T, 0.3, 0.5)
    np.testing.assert_array_equal(goodness.law_prediction("tangential-unweighted", fit, T, V), V)
    np.testing.assert_array_equal(
        goodness.law_prediction("loglog-unweighted", fit, T, V), laws.temperature_law(V, 1.2, 1.5)
    )
    np.testing.assert_array_equal(
        goodness.law_prediction("navier-fixed-yield", fit, T, V), laws.velocity_navier_modified(T, 0.2, 0.1)
    )
    law = laws.LAWS["limits_law_sqrt"]
    np.testing.assert_array_equal(
        law.predict(T, {"K0": 0.4, "gamma": 2.0}, mu=0.6, K1=0.3, n=3.0),
        laws.velocity_limits_law(T, 0.6, 0.4, 0.3, 2.0, 3.0, "sqrt"),
    )


# -- fits through NetCDF ------------------------------------------------------------

FIT = {"T_min": 0.05, "T_max": 0.95, "bootstrap": 30, "seed": 0, "mu_s": None, "mu_2": None}


def _scan(rng, labels=("zeta", "alpha"), scales=(1.0, 2.0), mu=0.6438):
    """A run along ``distribution`` whose curves follow eq1 with c1 = 0.5 x scale and eq2, labels not in sorted order."""
    T = np.array([0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9])
    R = 6
    mean = np.array([laws.velocity_force_law(T, 0.3, 0.5 * s) for s in scales])[:, :, None]
    noisy = mean * (1 + 0.02 * rng.standard_normal((len(scales), T.size, R)))
    ds = xr.Dataset(
        {
            "velocity_mean": (("distribution", "T", "replica"), noisy),
            # theta' = <V'^2> - <V'>^2 = 1.2 V'^1.5: eq2 with beta = 1.5.
            "velocity_square_mean": (("distribution", "T", "replica"), noisy**2 + 1.2 * noisy**1.5),
            "sliding_fraction": (("distribution", "T", "replica"), np.ones_like(noisy)),
            "distribution_variance": ("distribution", [0.6] * len(scales)),
        },
        coords={
            "distribution": list(labels),
            "T": T,
            "distribution_spec": ("distribution", [json.dumps({"family": "exponential"})] * len(scales)),
            "replica": np.arange(R),
            "fluctuating": "P",
            "tau": 1.0,
            "mu": mu,
            "intervals": 1000,
            "burn_in": 10,
            "replicas": R,
            "seed": 0,
        },
        attrs={"run": "synthetic"},
    )
    return add_pooled_statistics(ds)


def _through_netcdf(fits, ds, tmp_path):
    netcdf.write_dataset(fits_product.run_fit_dataset(fits, ds), tmp_path / "fits.nc")
    return netcdf.read_dataset(tmp_path / "fits.nc")


def test_fits_read_back_from_netcdf_are_the_fits(tmp_path):
    ds = _scan(np.random.default_rng(4))
    fits = run_fits.fit_run(ds, FIT)
    table = _through_netcdf(fits, ds, tmp_path)
    assert table["distribution"].values.tolist() == ["alpha", "zeta"]  # unstacking sorts the labels
    for curve in fits["curves"]:
        fit = fits_product.curve_fit(table, curve["selection"])
        result = curve["result"]
        for name, entry in result["constants"].items():
            for convention, sub in entry["conventions"].items():
                for key in ("estimate", "ci_low", "ci_high"):
                    np.testing.assert_equal(fits_product.estimate_of(fit, name, convention, key), sub[key])
            np.testing.assert_equal(fits_product.estimate_of(fit, name), entry["estimate"])
        goodness = fits_product.goodness_from_dataset(fit)
        assert goodness.keys() == result["goodness"].keys()
        for convention, expected in result["goodness"].items():
            assert list(goodness[convention]) == list(expected)
            for key, value in expected.items():
                np.testing.assert_equal(goodness[convention][key], value)
                assert type(goodness[convention][key]) is type(value), (convention, key)
        assert float(fit["T_yield_fixed"]) == result["settings"]["T_yield_fixed"]
    # The summary's table is on the run's own order of curves, each curve its own fit.
    constants = summary.constants_table(ds, table)
    assert constants["distribution"].values.tolist() == ["zeta", "alpha"]
    c1 = constants["estimate"].sel(constant="c1").values
    assert c1.tolist() == [fits["curves"][i]["result"]["constants"]["c1"]["estimate"] for i in (0, 1)]
    assert c1[1] == pytest.approx(2 * c1[0], rel=0.1)  # the scales of the synthetic curves


def test_a_failed_fit_stays_nan_downstream(tmp_path):
    # mu_s/mu above every T': the fixed-yield Navier fit has no point to use.
    ds = _scan(np.random.default_rng(5), labels=("one",), scales=(1.0,)).isel(distribution=0)
    fits = run_fits.fit_run(ds, FIT | {"mu_s": 10.0})
    compared = comparison.compare_with_paper(_through_netcdf(fits, ds, tmp_path), ds)
    (fixed,) = (r for r in compared["rows"] if r["convention"] == "navier-fixed-yield")
    assert math.isnan(fixed["estimate"]) and math.isnan(fixed["ci_low"]) and fixed["paper_inside_ci"] is False
    assert fixed["n_points"] == 0 and isinstance(fixed["n_points"], int)
    assert math.isnan(compared["goodness"]["navier-fixed-yield"]["chi2_dof"])
    assert compared["T_yield_fixed"] == pytest.approx(10.0 / 0.6438)
    text = comparison_report.comparison_markdown(compared)
    assert "over 0 points" not in text and "- **navier-fixed-yield**: no fit." in text
    assert "over 7 points" in text  # integer counts, not 7.0


# -- the renderer --------------------------------------------------------------------

DOCUMENT = [
    render.Heading("Title <1>", 1),
    render.Paragraph("A **bold** claim about `a & b`."),
    render.Table(["x", "y < z"], [["1", "<script>"], ["**no**", "–"]]),
    render.Bullets(["one", ("two", ["two a", "two b"])]),
    render.Heading("Section", 3),
]


def test_markdown_separates_blocks_by_a_blank_line():
    assert render.markdown(DOCUMENT) == (
        "# Title <1>\n\nA **bold** claim about `a & b`.\n\n| x | y < z |\n|---|---|\n| 1 | <script> |\n"
        "| **no** | – |\n\n- one\n- two\n  - two a\n  - two b\n\n### Section\n"
    )


def test_html_escapes_every_text_and_keeps_the_marks():
    page = render.html(DOCUMENT, "a <b> & c")
    assert "<script>" not in page and "&lt;script&gt;" in page
    assert "<title>a &lt;b&gt; &amp; c</title>" in page and "<h1>Title &lt;1&gt;</h1>" in page
    assert "A <b>bold</b> claim about <code>a &amp; b</code>." in page
    assert "<th>y &lt; z</th>" in page and "<td><b>no</b></td>" in page
    assert "<li>two<ul><li>two a</li><li>two b</li></ul></li>" in page
    assert page.startswith("<!DOCTYPE html>") and page.endswith("</body></html>\n")


def test_reports_escape_the_values_they_show(tmp_path):
    ds = _scan(np.random.default_rng(6), labels=("<i>odd</i>",), scales=(1.0,)).isel(distribution=0)
    fits = _through_netcdf(run_fits.fit_run(ds, FIT), ds, tmp_path)
    page = comparison_report.comparison_html(comparison.compare_with_paper(fits, ds))
    assert "<i>" not in page and "&lt;i&gt;odd&lt;/i&gt; forces" in page
    run = summary.summarize(ds, fits, summary.constants_table(ds, fits), coulomb=False)
    assert "<i>" not in summary_report.summary_html(run | {"description": "<i>x</i>"})


def test_missing_values_and_intervals_are_written_one_way():
    assert render.number(None) == render.number(math.nan) == "–"
    assert render.number(math.inf) == "∞" and render.number(-math.inf) == "−∞"
    assert render.interval(0.123456, math.nan, 0.2) == "0.1235 [–, 0.2]"


def test_the_scan_summary_is_the_same_to_the_bit_in_one_process_or_two(tmp_path):
    # Three curves over two workers: one takes two of them, the other one.
    ds = _scan(np.random.default_rng(7), labels=("zeta", "alpha", "beta"), scales=(1.0, 2.0, 1.5))
    fits = _through_netcdf(run_fits.fit_run(ds, FIT), ds, tmp_path)
    tables = [summary.constants_table(ds, fits, workers=workers) for workers in (1, 2, 3)]
    assert np.isfinite(tables[0]["estimate"].values).any()
    for table in tables[1:]:
        xr.testing.assert_identical(table, tables[0])
        for name in table.data_vars:
            assert table[name].values.tobytes() == tables[0][name].values.tobytes(), name
    runs = [summary.summarize(ds, fits, tables[0], coulomb=True, workers=workers) for workers in (1, 2)]
    labels = [curve["selection"]["distribution"] for curve in runs[1]["constants"]["curves"]]
    assert labels == ["zeta", "alpha", "beta"]
    for n, run in enumerate(runs):
        storage.write_json(run, tmp_path / f"summary{n}.json")
    assert (tmp_path / "summary0.json").read_bytes() == (tmp_path / "summary1.json").read_bytes()
    # Each curve's entry is its own fit's, not a neighbour's: the curves differ in scale.
    c1 = [curve["values"]["c1"]["estimate"] for curve in runs[1]["constants"]["curves"]]
    assert len(set(c1)) == 3 and c1 == [float(tables[0]["estimate"].sel(distribution=label, constant="c1"))
                                        for label in ("zeta", "alpha", "beta")]  # fmt: skip


def test_the_fits_are_the_same_to_the_bit_in_one_process_or_two(tmp_path):
    # Three curves over two workers: one fits two of them, the other one, each with its bootstrap.
    ds = _scan(np.random.default_rng(5), labels=("zeta", "alpha", "beta"), scales=(1.0, 2.0, 1.5))
    one, two = run_fits.fit_run(ds, FIT, workers=1), run_fits.fit_run(ds, FIT, workers=2)
    assert [curve["label"] for curve in two["curves"]] == [curve["label"] for curve in one["curves"]]
    storage.write_json(one, tmp_path / "one.json"), storage.write_json(two, tmp_path / "two.json")
    assert (tmp_path / "one.json").read_bytes() == (tmp_path / "two.json").read_bytes()
    a, b = fits_product.run_fit_dataset(one, ds), fits_product.run_fit_dataset(two, ds)
    for name in [*a.data_vars, *a.coords]:
        # Numbers byte for byte (NaN and -0.0 as they are); labels (objects) by value.
        if a[name].dtype.kind == "O":
            assert a[name].values.tolist() == b[name].values.tolist(), name
        else:
            assert a[name].values.tobytes() == b[name].values.tobytes(), name
