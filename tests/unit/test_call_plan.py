"""The plan of a call (stickslip.workflow.call_plan.CallPlan), in-process, without Snakemake.

Each test builds plans in a results folder of its own (the working directory
is a tmp_path) over a copy of the workflow's config folder whose scans are two
tiny runs, ``a`` (T' 0.2, 0.4, 0.5) and ``b`` (T' 0.4, 0.6, 0.7): they share the point at
T' = 0.4. Finished points are stand-ins: a file and the checksum file a
simulation writes beside it (the plan reads the checksum files only).
"""

from __future__ import annotations

import copy
import json
import re
import shutil
from pathlib import Path

import pytest
import yaml

from stickslip.products import integrity
from stickslip.products.integrity import CorruptPoint
from stickslip.workflow import planning
from stickslip.workflow.call_plan import CONFIG_PARTS, RULE_SCRIPTS, CallPlan
from stickslip.workflow.configuration import call_config
from stickslip.workflow.products import figure_inputs, run_products

REPO = Path(__file__).resolve().parents[2]
CODE = {script: f"code-of-{script}" for script in RULE_SCRIPTS}
TINY = {"intervals": [2000], "burn_in": [10], "replicas": [2]}
SCANS = {"a": {"grid": {"T": [0.2, 0.4, 0.5], **TINY}}, "b": {"grid": {"T": [0.4, 0.6, 0.7], **TINY}}}


@pytest.fixture
def workflow(tmp_path, monkeypatch):
    """A workflow folder whose config/scans holds the scans ``SCANS``, and the working directory of the calls."""
    folder = tmp_path / "workflow"
    shutil.copytree(REPO / "config", folder / "config", ignore=shutil.ignore_patterns("scans"))
    (folder / "config/scans").mkdir()
    for name, scan in SCANS.items():
        (folder / f"config/scans/{name}.yaml").write_text(yaml.safe_dump(scan))
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    return folder


def _plan(workflow, *, scan="all", code=CODE, configfiles=(), args=None, **options) -> CallPlan:
    """The plan of ``snakemake --config scan=<scan>`` (or of --configfile files) in the working directory."""
    config = yaml.safe_load((workflow / "config/config.yaml").read_text())
    args = ({} if scan is None else {"scan": scan}) | (args or {})
    config.update(copy.deepcopy(args))
    merged = call_config(config, configfiles, args)
    options = {"cores": 2, "seconds_per_batch": 1e-3} | options
    return CallPlan(merged, code, configfiles=configfiles, workflow_dir=workflow, **options)


def _finish(paths, code=CODE["simulate"]):
    """Stand-ins of finished points: a file each and its checksum file, recording ``code``."""
    for path in paths:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_bytes(f"point {path}".encode())
        integrity.write_checksum(path, code)


def _files(folder="results"):
    return {str(path): path.read_bytes() for path in Path(folder).rglob("*") if path.is_file()}


def test_the_runs_are_the_calls_and_each_says_why(workflow, tmp_path):
    plan = _plan(workflow)
    assert list(plan.runs) == ["a", "b"]
    assert plan.reasons == {"a": "from config/scans/a.yaml", "b": "from config/scans/b.yaml"}
    assert plan.line().endswith(
        "; run a: 1 curve (distribution mueth), from config/scans/a.yaml; run b: 1 curve (distribution mueth), from config/scans/b.yaml"
    )
    mine = tmp_path / "mine.yaml"
    mine.write_text(yaml.safe_dump({"name": "mine", "grid": {"T": [0.3, 0.5, 0.7], **TINY}}))
    plan = _plan(workflow, scan=None, configfiles=[mine])
    # A --configfile run does not pull in the paper's reconciliation.
    assert list(plan.runs) == ["mine"] and plan.reasons == {"mine": f"from --configfile {mine}"}
    assert len(plan.point_paths) == 3


def test_points_missing_stale_and_unfinished_are_simulated_and_a_damaged_one_refused(workflow):
    fresh = _plan(workflow, scan="a")
    files = fresh.run_point_files["a"]
    assert len(files) == 3 and fresh.to_simulate == files
    assert fresh.simulation_reasons() == dict.fromkeys(files, "missing")

    _finish(files)
    done = _plan(workflow, scan="a")
    assert done.to_simulate == [] and done.batches == {} and list(done.finished) == files

    _finish(files[:1], code="older simulation code")
    integrity.checksum_path(files[1]).unlink()  # a write that never finished
    plan = _plan(workflow, scan="a")
    assert plan.simulation_reasons() == {files[0]: "stale", files[1]: "unfinished"}
    assert _plan(workflow, scan="a", code=CODE | {"simulate": "new simulation code"}).to_simulate == files

    # Damaged: a point whose size is not the recorded one, a truncated checksum file.
    _finish(files)
    Path(files[0]).write_bytes(b"short")
    checksum = integrity.checksum_path(files[1])
    checksum.write_bytes(checksum.read_bytes()[:20])
    with pytest.raises(CorruptPoint, match="2 damaged point file") as refused:
        _plan(workflow, scan="a")
    assert files[0] in str(refused.value) and f"{files[1]}: its checksum file" in str(refused.value)
    assert "stickslip verify --remove" in str(refused.value)


def test_batches_cut_each_runs_points_and_a_shared_point_goes_with_the_first_run(workflow):
    plan = _plan(workflow, cores=2)
    shared = [path for path in plan.run_point_files["a"] if path in plan.run_point_files["b"]]
    assert len(shared) == 1 and len(plan.point_paths) == 5
    by_run = {run: [name for name in plan.batches if name.startswith(f"{run}-")] for run in plan.runs}
    # Two cores, one thread a batch, little work: two batches for a's three points, two for b's two left.
    assert [len(by_run["a"]), len(by_run["b"])] == [2, 2]
    assert plan.batch_of[shared[0]] in by_run["a"]
    simulated = [f"results/{point.path}" for batch in plan.batches.values() for point in batch.points]
    assert sorted(simulated) == sorted(plan.to_simulate) and len(set(simulated)) == 5
    # b's dataset waits for the batch of a that simulates its shared point, and its own.
    waits = plan.dataset_inputs("b")
    assert {f"results/batches/{plan.batch_of[path]}.json" for path in plan.run_point_files["b"]} <= set(waits)
    assert "results/b/points.txt" not in waits  # none of b's points is finished

    # One slot and a floor of an hour of simulation a batch: one batch a run.
    single = _plan(workflow, cores=1, seconds_per_batch=3600.0)
    assert [len(batch.points) for batch in single.batches.values()] == [3, 2]
    # On a cluster, a floor holds even if it leaves jobs idle.
    cluster = _plan(workflow, local=False, nodes=50, seconds_per_batch=3600.0)
    assert len(cluster.batches) == 2 and cluster.batching["strict"]
    # Batches are those of planning.batches over the points of each run still to simulate.
    again = planning.batches(plan.run_points["a"], slots=2, batch_seconds=1e-3, code=CODE["simulate"], prefix="a-")
    assert [batch.name for batch in again] == by_run["a"]


def test_points_records_are_written_for_the_runs_with_finished_points_only(workflow):
    first = _plan(workflow)
    _finish(first.run_point_files["a"])  # a's points, the shared one among them
    plan = _plan(workflow)
    assert plan.to_simulate == [path for path in plan.run_point_files["b"] if path not in plan.run_point_files["a"]]
    Path("results/b").mkdir(parents=True)
    Path("results/b/points.txt").write_text("an earlier call's\n")
    plan.write_points_records()
    files = plan.run_point_files["a"]
    expected = "".join(f"{integrity.recorded(path).sha256}  {path}\n" for path in files)
    assert Path("results/a/points.txt").read_text() == expected
    shared = plan.run_point_files["b"][0]
    assert Path("results/b/points.txt").read_text() == f"{integrity.recorded(shared).sha256}  {shared}\n"
    assert plan.dataset_inputs("a") == ["results/a/points.txt"]
    # Nothing finished: no record, and an earlier one removed.
    Path(shared).unlink()
    integrity.checksum_path(shared).unlink()
    _plan(workflow).write_points_records()
    assert not Path("results/b/points.txt").exists() and Path("results/a/points.txt").exists()


def test_the_stamps_record_each_part_and_a_change_changes_exactly_its_stamps(workflow):
    plan = _plan(workflow, scan="a")
    config, grid = plan.runs["a"]
    (label,) = grid.distributions
    parts = {f"results/a/stamps/{part}.json" for part in CONFIG_PARTS if part != "forces"}
    codes = {f"results/a/stamps/code/{script}.json" for script in RULE_SCRIPTS if script != "simulate"}
    assert set(plan.stamps) == parts | codes | {f"results/a/stamps/forces/{label}.json"}
    assert plan.stamps["results/a/stamps/fit.json"] == config["fit"]
    assert plan.stamps["results/a/stamps/config.json"] == config
    # What defines the dataset: not the fit's or the figures' settings (the paper's config sets stream 2).
    dataset = {"name": "a", "description": config["description"], "grid": config["grid"], "stream": 2}
    assert plan.stamps["results/a/stamps/dataset.json"] == dataset
    assert plan.stamps["results/a/stamps/code/fit.json"] == {"script": "scripts/fit.py", "code": "code-of-fit"}
    assert plan.stamps["results/a/stamps/trace.json"]["T"] == config["trace"]["T"]
    assert plan.stamps[f"results/a/stamps/forces/{label}.json"]["forces"] == config["forces"]

    assert plan.write_stamps(lock_dir=None) == []  # none existed
    for path, content in plan.stamps.items():
        assert json.loads(Path(path).read_text()) == json.loads(json.dumps(content))
    times = {path: Path(path).stat().st_mtime_ns for path in plan.stamps}

    def changed(**kwargs):
        new = _plan(workflow, scan="a", **kwargs)
        return {path for path, content in new.stamps.items() if content != plan.stamps[path]}

    assert changed() == set()
    assert changed(code=CODE | {"fit": "edited"}) == {"results/a/stamps/code/fit.json"}
    (workflow / "config/scans/a.yaml").write_text(yaml.safe_dump(SCANS["a"] | {"fit": {"T_max": 0.7}}))
    # The fit's settings: its own stamp, the whole config's, and the reconciliation's (it fits too).
    fit = {"results/a/stamps/fit.json", "results/a/stamps/config.json", "results/a/stamps/reconcile.json"}
    assert changed() == fit
    new = _plan(workflow, scan="a")
    assert sorted(new.write_stamps(lock_dir=None)) == sorted(fit)
    assert {path for path in plan.stamps if Path(path).stat().st_mtime_ns != times[path]} == fit

    # Back to the earlier config: the products now describe T_max = 0.7, so the same stamps are rewritten
    # again (a stamp records what the config says, whichever config it said before).
    (workflow / "config/scans/a.yaml").write_text(yaml.safe_dump(SCANS["a"]))
    times = {path: Path(path).stat().st_mtime_ns for path in plan.stamps}
    back = _plan(workflow, scan="a")
    assert back.stamps == plan.stamps
    assert sorted(back.write_stamps(lock_dir=None)) == sorted(fit)
    assert {path for path in plan.stamps if Path(path).stat().st_mtime_ns != times[path]} == fit


def test_each_runs_products_are_those_of_run_products(workflow):
    plan = _plan(workflow)
    for name, (config, grid) in plan.runs.items():
        assert plan.products[name] == run_products(name, config, grid)
        assert plan.product_files(name) == [
            path for files in run_products(name, config, grid).values() for path in files
        ]
    assert "results/a/dataset.nc" in plan.product_files("a") and "results/b/fits.json" in plan.product_files("b")


def test_a_dry_run_writes_nothing_and_says_what_a_real_run_rewrites(workflow):
    dry = _plan(workflow, dry_run=True)
    for write in (dry.write_stamps, dry.write_force_tables, dry.write_points_records, dry.write_batch_requests):
        with pytest.raises(RuntimeError, match="a dry run writes nothing"):
            write()
    with pytest.raises(RuntimeError, match="a dry run writes nothing"):
        dry.write_before_jobs()
    dry.write_for_dry_run()  # on a fresh clone: nothing
    assert dry.dry_run_notes() == [] and not Path("results").exists()
    # What it has not written it leaves out of the inputs; a batch's record, a job's output, stays in.
    batch = dry.batch_of["results/" + dry.run_points["a"][0].path]
    assert dry.dataset_inputs("a") == [f"results/batches/{name}.json" for name in dry.batches if name.startswith("a-")]
    assert not dry.kept(dry.stamp_path("fit", "a")) and not dry.kept(dry.request_path(batch))

    real = _plan(workflow)
    real.write_before_jobs(lock_dir=None)
    written = _files()
    assert set(real.stamps) | {real.request_path(name) for name in real.batches} == set(written)
    assert {json.loads(written[real.request_path(name)])["call"] for name in real.batches} == {real.call}

    # A changed config, and an earlier call's batch record: a dry run says so, and changes nothing.
    Path(real.batch_record(batch)).write_text("{}\n")
    (workflow / "config/scans/a.yaml").write_text(yaml.safe_dump(SCANS["a"] | {"fit": {"T_max": 0.7}}))
    before = _files()
    notes = _plan(workflow, dry_run=True).dry_run_notes()
    assert notes[:3] == [
        f"stickslip: results/a/stamps/{part}.json would change: a real run reruns what depends on it"
        for part in ("config", "fit", "reconcile")
    ]
    assert notes[3:] == [
        f"stickslip: results/batches/{batch}.json is an earlier call's: a real run simulates its points again"
    ]
    assert _files() == before

    # An existing dataset out of date: the dry run writes the requests of the batches it waits for, no other file.
    for request in Path("results/batches").glob("*.request.json"):
        request.unlink()
    Path("results/b/dataset.nc").write_bytes(b"an earlier dataset")
    dry = _plan(workflow, dry_run=True)
    before = _files()
    dry.write_for_dry_run()
    waited = {dry.batch_of[path] for path in dry.run_point_files["b"]}
    assert set(_files()) - set(before) == {dry.request_path(name) for name in waited}
    assert {path: data for path, data in _files().items() if path in before} == before
    assert waited & {name for name in dry.batches if name.startswith("a-")}  # the shared point's batch too


def test_a_job_reads_its_batch_from_the_request_the_planning_call_wrote(workflow):
    planner = _plan(workflow)
    planner.write_batch_requests()
    job = _plan(workflow, main_process=False)
    assert job.batches == {} and job.stamps == {} and job.cost is None
    for name in planner.batches:
        assert job.batch_request(name) == planner.batch_request(name)
        assert job.batch_specs(name) == planner.batch_specs(name)


def test_the_plan_line_says_the_cost_and_counts_the_jobs_snakemake_runs(workflow):
    fresh = _plan(workflow, scan="a")
    products, figures = fresh.products["a"], figure_inputs("a", *fresh.runs["a"])
    # Every product missing: each of its jobs, the force tables, trace and phases, the batches and rule all.
    assert fresh.cost.other_jobs == len(products) + len(figures)
    jobs = len(fresh.batches) + len(products) + len(figures) + 1
    cost = fresh.cost
    line = fresh.line()
    assert line.startswith("stickslip: 3 points, 3 to simulate in 2 batches: about ")
    assert f" of CPU for {jobs} jobs ({cost.total_cpu_hours:.3g} CPU-hours at the measured rates" in line
    assert f", 2 batch starts at 2.5 s, {cost.other_jobs} other jobs at 1.7 s, and rule all); the largest" in line
    assert line.endswith(f"({cost.largest_job}); run a: 1 curve (distribution mueth), from config/scans/a.yaml")
    assert fresh.line() == planning.describe(cost, {"a": "1 curve (distribution mueth)"}, fresh.reasons)
    # With --until aggregate only the dataset counts, and no rule all.
    assert _plan(workflow, scan="a", until=["aggregate"]).cost.jobs == len(fresh.batches) + 1

    _finish(fresh.run_point_files["a"])
    for path in [*fresh.product_files("a"), *(path for files in figures.values() for path in files)]:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).touch()
    assert _plan(workflow, scan="a").line() == (
        "stickslip: 3 points, all simulated already, nothing else to do; run a: 1 curve (distribution mueth), from config/scans/a.yaml"
    )


def test_a_call_past_max_cpu_hours_is_refused_before_anything_is_written(workflow):
    with pytest.raises(ValueError, match="call config: max_cpu_hours = 1e-09: this call would take about"):
        _plan(workflow, scan="a", args={"max_cpu_hours": 1e-9})
    assert not Path("results").exists()


def test_a_call_whose_stamp_another_running_call_uses_is_refused_before_it_writes_anything(workflow):
    from stickslip.workflow.stamps import StampConflict

    _plan(workflow, scan="a").write_stamps(lock_dir=None)
    (workflow / "config/scans/a.yaml").write_text(yaml.safe_dump(SCANS["a"] | {"fit": {"T_max": 0.7}}))
    lock = Path(".snakemake/locks/0.input.lock")
    lock.parent.mkdir(parents=True)
    lock.write_text(str(Path("results/a/stamps/fit.json").resolve()) + "\n")  # a running call's input
    before = _files()
    with pytest.raises(StampConflict, match=re.escape("results/a/stamps/fit.json would change")):
        _plan(workflow, scan="a").write_before_jobs(lock_dir=lock.parent)
    assert _files() == before  # no stamp, no batch request, no points record
