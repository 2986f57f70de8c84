"""The planning and job-start benchmarks measure what they say (no timed assertions)."""

from __future__ import annotations

import itertools
import json

import pytest
import xarray as xr

from stickslip.benchmarks import pipeline as pipeline_benchmark
from stickslip.cli import main


@pytest.mark.parametrize("n_points", [0, 19, 30, -20])
def test_synthetic_grid_refuses_sizes_it_cannot_make(n_points):
    with pytest.raises(ValueError, match=f"points = {n_points}: must be a positive multiple of 20"):
        pipeline_benchmark.synthetic_grid(n_points)


def test_synthetic_grid_has_the_points_asked_for():
    grid = pipeline_benchmark.synthetic_grid(1_000)
    assert len(grid["T"]) * len(grid["mu"]) == 1_000
    assert len(set(grid["mu"])) == len(grid["mu"]) and len(set(grid["T"])) == len(grid["T"])
    assert all(0 <= T < 1 for T in grid["T"]) and all(mu > 0 for mu in grid["mu"])


def test_a_folder_without_a_workflow_is_named(tmp_path):
    with pytest.raises(ValueError, match=f"--workflow {tmp_path}: not a stickslip workflow folder"):
        pipeline_benchmark.find_workflow(tmp_path)
    assert main(["benchmark", "--plan", "40", "--workflow", str(tmp_path)]) == 1


def _benchmark_file(path, wall, cpu):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(
        "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
        f"{wall}\t0:00:00\t1\t1\t1\t1\t0\t0\t50\t{cpu}\n"
    )
    return path


def test_the_scan_grid_differs_in_seeds_and_refuses_sizes_it_cannot_make():
    from stickslip.benchmarks import scan as scan_benchmark

    grid = scan_benchmark.scan_grid(1_000)
    assert len(grid["T"]) == 100 and grid["seed"] == list(range(1, 11))
    assert grid["intervals"] == [100_000] and grid["replicas"] == [8] and "mu" not in grid and "tau" not in grid
    assert len(set(grid["T"])) == 100 and all(0 < T < 1 for T in grid["T"])
    for bad in (0, 50, 150):
        with pytest.raises(ValueError, match=f"--scan {bad}: must be a positive multiple of 100"):
            scan_benchmark.scan_grid(bad)


def test_the_scan_benchmark_sums_each_stage_and_takes_the_ratio_to_the_simulation(tmp_path):
    from stickslip.benchmarks import scan as scan_benchmark

    root = tmp_path / "results/benchmarks"
    files = [
        _benchmark_file(root / "batches/0.tsv", 10.0, 9.5),
        _benchmark_file(root / "batches/1.tsv", 12.0, 10.5),
        _benchmark_file(root / "scan/forces/mueth.tsv", 2.0, 1.0),
        _benchmark_file(root / "scan/fit.tsv", 4.0, 7.0),
        _benchmark_file(root / "scan/figure_constants_seed.tsv", 1.5, 1.25),
        _benchmark_file(root / "scan/figure_constants_T.tsv", 1.5, 1.0),
    ]
    costs = scan_benchmark.stage_costs(files)
    assert costs == {
        "batches": {"jobs": 2, "wall": 22.0, "cpu": 20.0},
        "forces": {"jobs": 1, "wall": 2.0, "cpu": 1.0},
        "fit": {"jobs": 1, "wall": 4.0, "cpu": 7.0},
        "figure_constants": {"jobs": 2, "wall": 3.0, "cpu": 2.25},
    }
    found = scan_benchmark.scan_figures(costs, seconds=25.0, cores=2, n_points=500, simulation=20.0)
    # 25 s of wall against 20 s of simulation on 2 cores: 2.5 times.
    assert found["ratio"] == 2.5 and found["simulation_seconds"] == 20.0
    assert found["stages"]["fit"]["ms_per_point"] == 14.0
    text = scan_benchmark.report(found | {"cpu_seconds": 40.0, "jobs": {}})
    assert "= 25.0 / (20.0 / 2) = 2.50" in text and text.index("batches") < text.index("fit")
    assert "whole CPU / simulation CPU = 40.0 / 20.0 = 2.00" in text
    with pytest.raises(ValueError, match="no batch was timed"):
        scan_benchmark.scan_figures({"fit": costs["fit"]}, seconds=1.0, cores=1, n_points=100, simulation=1.0)
    with pytest.raises(ValueError, match="no batch was timed"):
        scan_benchmark.scan_figures(costs, seconds=1.0, cores=1, n_points=100, simulation=0.0)


def test_the_simulation_s_cpu_is_that_of_its_first_curves_simulated_again_times_the_curves(tmp_path, monkeypatch):
    from stickslip.benchmarks import scan as scan_benchmark
    from stickslip.forces.distributions import DEFAULT_SPEC, make_distribution
    from stickslip.products.points import simulate_batch
    from stickslip.simulation import replicas
    from stickslip.simulation.grid import Point, distribution_id

    distribution = make_distribution(DEFAULT_SPEC)
    ident = distribution_id(distribution)
    points = [Point(ident, "P", "exact", 1.0, 0.6438, 200, 10, 2, seed, T) for seed in (1, 2, 3) for T in (0.3, 0.6)]
    results = tmp_path / "results"
    paths = [str(results / point.path) for point in points]
    simulate_batch(paths, {ident: DEFAULT_SPEC}, {}, threads=1, code="code", record=tmp_path / "b.json", writer="t")
    (results / "scan").mkdir()
    xr.Dataset(coords={"distribution_spec": json.dumps(distribution.compact_spec)}).to_netcdf(
        results / "scan/dataset.nc"
    )
    calls = []
    simulate_dict = replicas.simulate_dict

    def counted(T, **kwargs):
        calls.append((list(T), kwargs["seed"], kwargs["threads"]))
        return simulate_dict(T, **kwargs)

    monkeypatch.setattr(replicas, "simulate_dict", counted)
    clock = itertools.count()  # each simulation then takes one second of CPU
    monkeypatch.setattr(scan_benchmark.time, "process_time", lambda: float(next(clock)))
    seconds = scan_benchmark.simulation_cpu(results, sample=2)
    # A point to load the kernels, then the first two curves whole, as their batch ran them; three curves in all.
    assert calls == [([0.3], 1, 1), ([0.3, 0.6], 1, 1), ([0.3, 0.6], 2, 1)]
    assert seconds == 3.0
    with pytest.raises(ValueError, match="no point under"):
        scan_benchmark.simulation_cpu(tmp_path / "empty")


def test_the_scan_records_give_a_table_and_a_plot(tmp_path):
    from stickslip.benchmarks import scan as scan_benchmark
    from stickslip.storage import write_json

    costs = {"batches": {"jobs": 1, "wall": 2.0, "cpu": 2.0}, "fit": {"jobs": 1, "wall": 1.0, "cpu": 0.5}}
    records = [scan_benchmark.scan_figures(costs, 3.0, 2, n, 2.0) | {"cpu_seconds": 5.0} for n in (100, 1000)]
    write_json(records, tmp_path / "scan.json")
    table = scan_benchmark.markdown_table(tmp_path / "scan.json")
    assert "| fit | 5.00 | 0.50 |" in table and "| whole / (simulation CPU / cores) | 3.00 | 3.00 |" in table
    assert "| whole CPU / simulation CPU | 2.50 | 2.50 |" in table
    scan_benchmark.plot_scan_records(tmp_path / "scan.json", tmp_path / "scan.png")
    assert (tmp_path / "scan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
