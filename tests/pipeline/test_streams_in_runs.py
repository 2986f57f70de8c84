"""Force streams in the pipeline: the shipped runs are on stream 2 and never read a stream-1 point."""

from __future__ import annotations

import xarray as xr
from runs import jobs_planned


def test_the_shipped_runs_are_stream_two_and_never_read_stream_one_points(tiny_run, tiny_run_copy):
    # The shipped config sets stream 2, and a --configfile merged onto it (the
    # tiny run's config/test.yaml) inherits it. Bit-identity across cores,
    # orders and incremental runs is tested on these runs by test_pipeline.py and
    # test_scans.py.
    stored = sorted(p.relative_to(tiny_run) for p in (tiny_run / "results/points").rglob("*.nc"))
    assert len(stored) == 4 and all("_stream2/" in str(p) for p in stored)
    with xr.open_dataset(tiny_run / "results/test/dataset.nc") as ds:
        assert ds.attrs["force_stream"] == 2
    # The same run on stream 1, in the same results folder, has none of its points (on stream 2 it has
    # nothing to do: test_pipeline.py's second run).
    workdir = tiny_run_copy
    target = "results/test/dataset.nc"
    planned = jobs_planned(workdir, "--configfile=config/test.yaml", "--config", "stream=1", "--", target)
    assert planned["points"] == len(stored)
