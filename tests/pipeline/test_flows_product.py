"""The flows as the pipeline writes them: the tiny run's ``flows`` and ``flows_figures`` rules, its dataset, report and figures."""

from __future__ import annotations

import numpy as np

from stickslip.netcdf import read_dataset
from stickslip.workflow.products import FLOW_FIGURES


def test_the_flows_rule_writes_its_products_from_the_runs_wall_law(tiny_run):
    for path in ("flows.nc", "flows.md", *(f"figures/{name}.{ext}" for name in FLOW_FIGURES for ext in ("pdf", "png"))):
        assert (tiny_run / "results/test" / path).stat().st_size > 0, path
    ds = read_dataset(tiny_run / "results/test/flows.nc")
    assert ds.attrs["Conventions"].startswith("CF-1.10")
    assert ds.attrs["law_source"] == "results/test/wall_law.nc" and ds.attrs["law_curve"] == "mueth"
    # The tiny run's flows section: two angles, one depth, both sides of the plane shear's static bulk
    assert ds["chute_angle"].values.tolist() == [24.0, 28.0] and ds.sizes["chute_point"] == 21
    assert ds["shear_regime"].sel(condition="wall_law").values.ravel().tolist() == ["bulk_static", "flowing"]
    law = ds["chute_flow_rate"].sel(condition="wall_law")
    no_slip = ds["chute_flow_rate"].sel(condition="no_slip")
    assert np.all(law > no_slip)  # the law slips where no slip does not
    # The figures are a job of their own, after the flows job: each has its log and benchmark.
    for job in ("flows", "flows_figures"):
        assert (tiny_run / f"results/logs/test/{job}.log").is_file()
        assert (tiny_run / f"results/benchmarks/test/{job}.tsv").is_file()
    assert "wrote" in (tiny_run / "results/logs/test/flows_figures.log").read_text()
    report = (tiny_run / "results/test/flows.md").read_text()
    assert "## Inclined chute" in report and "bulk static" in report


def test_the_flows_navier_wall_is_the_fixed_yield_reading_under_the_fits_rheology(tiny_run):
    from stickslip.analysis.fitting.curves import mu_2_of, mu_s_of
    from stickslip.analysis.fitting.product import I0_of, fit_settings_of
    from stickslip.model import laws

    flows = read_dataset(tiny_run / "results/test/flows.nc")
    fits = read_dataset(tiny_run / "results/test/fits.nc")
    settings = fit_settings_of(fits)
    # one mu(I): the flows' bulk is the one the fits' Navier reading assumed
    assert flows.attrs["rheology_mu_s"] == mu_s_of(settings) and flows.attrs["rheology_mu_2"] == mu_2_of(settings)
    assert flows.attrs["rheology_I_0"] == I0_of(settings)
    fixed, free = (
        float(fits["estimate"].sel(constant="slip_length", convention=c).squeeze())
        for c in ("navier-fixed-yield", "navier-free-yield")
    )
    assert fixed != free
    np.testing.assert_array_equal(flows["navier_constant"].values, fixed)
    d, area = flows.attrs["grains_diameter"], flows.attrs["grains_contact_area"]
    lam = d * laws.slip_length_over_d(fixed, I0_of(settings), area / d**2)
    np.testing.assert_allclose(flows["navier_slip_length"].values, lam, rtol=1e-15)
    assert flows.attrs["navier_free_yield_constant"] == free
    assert "free-yield fit" in (tiny_run / "results/test/flows.md").read_text()
