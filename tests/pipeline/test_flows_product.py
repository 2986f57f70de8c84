"""The flows as the pipeline writes them: the tiny run's ``flows`` rule, its dataset, report and figures."""

from __future__ import annotations

import numpy as np

from stickslip.flows.product import FIGURES, flow_products
from stickslip.storage import read_dataset


def test_the_flows_rule_writes_its_products_from_the_runs_wall_law(tiny_run):
    for path in flow_products("test"):
        assert (tiny_run / path).stat().st_size > 0, path
    assert {f"results/test/figures/{name}.png" for name in FIGURES} <= set(flow_products("test"))
    ds = read_dataset(tiny_run / "results/test/flows.nc")
    assert ds.attrs["Conventions"].startswith("CF-1.10")
    assert ds.attrs["law_source"] == "results/test/wall_law.nc" and ds.attrs["law_curve"] == "mueth"
    # The tiny run's flows section: two angles, one depth, both sides of the plane shear's static bulk
    assert ds["chute_angle"].values.tolist() == [24.0, 28.0] and ds.sizes["chute_point"] == 21
    assert ds["shear_regime"].sel(condition="wall_law").values.ravel().tolist() == ["bulk_static", "flowing"]
    law = ds["chute_flow_rate"].sel(condition="wall_law")
    no_slip = ds["chute_flow_rate"].sel(condition="no_slip")
    assert np.all(law > no_slip)  # the law slips where no slip does not
    for name in ("flows.log", "flows.tsv"):
        folder = "logs" if name.endswith(".log") else "benchmarks"
        assert (tiny_run / f"results/{folder}/test/{name}").is_file()
    report = (tiny_run / "results/test/flows.md").read_text()
    assert "## Inclined chute" in report and "bulk static" in report
