"""The planning and job-start benchmarks run the workflow and measure what they say (no timed assertions)."""

from __future__ import annotations

from runs import REPO

from stickslip.benchmarks import pipeline as pipeline_benchmark


def test_plan_builds_the_graph_of_the_synthetic_scan():
    result = pipeline_benchmark.time_plan(REPO, 40)
    # 40 points, one run: its analysis jobs once each, whatever the grid size.
    # The tiny points' 40 come in one batch per core (each far below batch_seconds).
    assert result["points"] == 40 and result["jobs"]["simulate"] == 1
    assert result["jobs"]["aggregate"] == 1
    assert result["seconds"] > 0
    # Snakemake's own CPU and memory, not the test process's: it imports snakemake, so it holds more than this
    # process before it (pytest with the package) and takes CPU of its own; a wrong usage (of no child) is zero.
    assert 0 < result["cpu_seconds"] and 50 < result["max_rss_mb"] < 2000


def test_job_start_times_come_in_the_order_of_the_job():
    (run,) = pipeline_benchmark.job_start(REPO, repeat=1)
    times = [run[mark] for mark in pipeline_benchmark.JOB_MARKS]
    assert set(run) == set(pipeline_benchmark.JOB_MARKS)
    assert 0 < times[0] and times == sorted(times) and len(set(times)) == len(times), run
