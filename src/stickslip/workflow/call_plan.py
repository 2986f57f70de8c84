"""The plan of one call of the pipeline: what it runs, why, and what it must write before its jobs.

``rules/common.smk`` builds one :class:`CallPlan` when Snakemake reads the
Snakefile and gives the rules their inputs and parameters from it; it
decides nothing itself. The plan holds the call's runs and why each is
there, each run's points and which of them to simulate (missing, stale),
the batches those are cut into, each run's list of finished points (its
points record), the stamps of the configuration and code each product
depends on, each run's products, and the cost line printed before any job.

Building a plan writes nothing. A real run's main process then writes,
before its jobs, what the rules' inputs name (:meth:`CallPlan.write_before_jobs`):
the stamps, the force tables, the points records and the batch requests. A
dry run writes no stamp and no table, and leaves a missing one out of the
inputs (:meth:`CallPlan.kept`); what a real run would rewrite it says
instead (:meth:`CallPlan.dry_run_notes`). Where a run's dataset is there
and out of date, a dry run writes its points record and the requests of the
batches it waits for (:meth:`CallPlan.write_for_dry_run`): Snakemake reruns
an existing dataset only for an input newer than it, so without them the
dry run would list no job that a real run runs. On a fresh clone that is
nothing: ``results/`` is left as it was.

Paths are relative to the working directory, whose ``results/`` folder
holds every product (as :func:`stickslip.workflow.products.run_products`
names them).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from ..code_digests import code_digest
from ..forces.tables import store_table, table_path
from ..products.integrity import point_states, redate_future, write_points_record
from ..storage import write_text
from .configuration import runs_and_reasons
from .planning import (
    batch_seconds,
    batches,
    call_id,
    check_budget,
    check_grid_sizes,
    describe,
    max_cpu_hours,
    plan,
    request,
    run_jobs,
)
from .products import figure_inputs, run_products
from .stamps import SNAKEMAKE_LOCKS, refresh_config_stamp, refresh_config_stamps

#: The rules' scripts (``scripts/<name>.py``). Each rule that runs one gets its
#: code digest among its params, so that an edit of any package module the
#: script loads, directly or not, reruns it; and, but simulate (its points
#: record their code), the stamp of that code in each run, so that the
#: products know what code made them even without Snakemake's records. A new
#: rule's script goes here.
RULE_SCRIPTS = (
    "forces",
    "simulate",
    "aggregate",
    "trace",
    "fit",
    "compare",
    "resolved_config",
    "figures",
    "summary",
    "figure_constants",
    "figure_coulomb_limit",
    "limits",
    "reconcile",
    "figure_reconcile",
    "wall_law",
    "phases",
    "flows",
    "flows_figures",
)

#: The parts of a run's configuration a product depends on, each recorded in
#: a stamp of its own (:meth:`CallPlan.part`); ``forces`` has one per force table.
CONFIG_PARTS = ("config", "dataset", "forces", "trace", "fit", "compare", "summary", "limits", "flows", "reconcile")


def rule_code_digests(scripts_dir) -> dict[str, str]:
    """Script name (:data:`RULE_SCRIPTS`) -> its code digest (:func:`stickslip.code_digests.code_digest`)."""
    return {script: code_digest(Path(scripts_dir) / f"{script}.py") for script in RULE_SCRIPTS}


class CallPlan:
    """The plan of one Snakemake call of the pipeline, built from its config and command line.

    Parameters
    ----------
    config : dict
        The call's merged config (:func:`stickslip.workflow.configuration.call_config`).
    code : dict
        Script name -> code digest, for every one of :data:`RULE_SCRIPTS` (:func:`rule_code_digests`).
    configfiles : sequence of path
        The call's ``--configfile`` files (the run they make is "from" them).
    workflow_dir : path
        The workflow's folder: its ``config/`` and ``config/schema.yaml``.
    cores : int
        The call's cores.
    local : bool
        Whether its jobs run where Snakemake runs (else on a cluster:
        :func:`stickslip.workflow.snakemake_call.executes_locally`).
    nodes : int
        The cluster jobs Snakemake keeps submitted (``--jobs``), when not ``local``.
    seconds_per_batch : float, optional
        The least estimated simulation per batch, in CPU-seconds; by default
        the config's ``batch_seconds``, else the local or the cluster default
        (:func:`stickslip.workflow.planning.batch_seconds`).
    dry_run : bool
        A dry run: the plan writes nothing.
    until : sequence of str
        The rules of the call's ``--until`` (they change the jobs counted).
    main_process : bool
        Whether this is the process that plans (Snakemake's main one); a job
        (a cluster job reads the Snakefile again) lists the runs and their
        points only, and reads its batch's request from its file.

    Raises
    ------
    stickslip.workflow.configuration.ConfigError
        For an invalid config, naming the key and the file.
    stickslip.products.integrity.CorruptPoint
        Naming every damaged point file (a size that is not the recorded
        one, a checksum file that cannot be read), before any job.
    ValueError
        For a grid too large to plan, or a cost above ``max_cpu_hours``.
    """

    def __init__(
        self,
        config: dict,
        code: dict,
        *,
        configfiles=(),
        workflow_dir=".",
        cores: int = 1,
        local: bool = True,
        nodes: int = 1,
        seconds_per_batch: float | None = None,
        dry_run: bool = False,
        until=(),
        main_process: bool = True,
    ):
        workflow_dir = Path(workflow_dir)
        self.config = config
        self.code = dict(code)
        self.dry_run = dry_run
        #: This call's own name, in each batch request it writes (:func:`stickslip.workflow.planning.request`).
        self.call = call_id()
        #: Run name -> (its resolved config, its grid); and why the call runs it, for the plan line.
        self.runs, self.reasons = runs_and_reasons(
            config, workflow_dir / "config", workflow_dir / "config/schema.yaml", configfiles
        )
        #: Run name -> its products, by the job that makes them (:func:`stickslip.workflow.products.run_products`).
        self.products = {name: run_products(name, run, grid) for name, (run, grid) in self.runs.items()}
        #: Distribution id -> compact spec (an empirical density's table is stored apart, under its sha256).
        self.spec_of_id = {
            grid.distribution_ids[label]: distribution.compact_spec
            for _, grid in self.runs.values()
            for label, distribution in grid.distributions.items()
        }
        #: The simulate rule's threads: the largest ``simulate.threads`` over the runs.
        self.threads = max(run["simulate"]["threads"] for run, _ in self.runs.values())
        self.batches: dict = {}
        self.batch_of: dict[str, str] = {}
        self.finished: dict[str, str] = {}
        self.to_simulate: list[str] = []
        self.records: dict[str, dict] = {}
        self.stamps: dict[str, dict] = {}
        self.cost = None
        if main_process:
            self.batching = dict(
                slots=max(1, cores // self.threads) if local else nodes,
                batch_seconds=seconds_per_batch
                if seconds_per_batch is not None
                else batch_seconds(config, local, "call config"),
                strict=not local,
            )
            # Before the points are listed: a grid of 10^6 points takes a minute and a gigabyte to list.
            grids = {name: grid for name, (_, grid) in self.runs.items()}
            check_grid_sizes(grids, **self.batching, source="call config")
        # Each run's points and their files, in grid order: listed once, as a scan of 10^4 points asks often.
        self.run_points = {name: grid.points() for name, (_, grid) in self.runs.items()}
        self.run_point_files = {
            name: [f"results/{point.path}" for point in points] for name, points in self.run_points.items()
        }
        self.point_paths = {
            path: point for name in self.runs for path, point in zip(self.run_point_files[name], self.run_points[name])
        }
        if main_process:
            self._plan_points()
            self._plan_stamps()
            self.cost = self._cost(until)
            check_budget(self.cost, max_cpu_hours(config, "call config"), "call config")

    def _plan_points(self) -> None:
        needed, self.finished = point_states(self.point_paths, self.code["simulate"])
        self.to_simulate = [str(path) for path in needed]
        pending = set(self.to_simulate)
        # Each run's points in batches of their own (a point two runs share, in
        # the first's), so that a run's dataset and products can be made while
        # another run's points are still simulated.
        for name in self.runs:
            points = [
                point for point, path in zip(self.run_points[name], self.run_point_files[name]) if path in pending
            ]
            pending -= set(self.run_point_files[name])
            for batch in batches(points, **self.batching, code=self.code["simulate"], prefix=f"{name}-"):
                self.batches[batch.name] = batch
        self.batch_of = {
            f"results/{point.path}": name for name, batch in self.batches.items() for point in batch.points
        }
        # Each run's finished points, in grid order: its points record, which its dataset waits for.
        for name in self.runs:
            self.records[name] = {
                path: self.finished[path] for path in self.run_point_files[name] if path not in self.batch_of
            }

    def _plan_stamps(self) -> None:
        for name, (_, grid) in self.runs.items():
            for part in CONFIG_PARTS:
                for label in grid.distributions if part == "forces" else [None]:
                    self.stamps[self.stamp_path(part, name, label)] = self.part(part, name, label)
            for script in RULE_SCRIPTS:
                if script != "simulate":  # its points record their code
                    stamp = self.code_stamp_path(script, name)
                    self.stamps[stamp] = {"script": f"scripts/{script}.py", "code": self.code[script]}

    def _cost(self, until):
        # Jobs are counted as Snakemake's table counts them: rule all among them, unless --until.
        other_jobs = sum(
            run_jobs(self.products[name], figure_inputs(name, *self.runs[name]), self.pending(name), until=until)
            for name in self.runs
        )
        return plan(len(self.point_paths), list(self.batches.values()), other_jobs, all_job=not until)

    # -- what the plan decided ----------------------------------------------------------------

    def pending(self, run: str) -> bool:
        """Whether a batch of this call simulates a point of ``run`` (its dataset is made again)."""
        return len(self.records.get(run, ())) < len(self.run_point_files[run])

    def simulation_reasons(self) -> dict[str, str]:
        """Point file -> why this call simulates it: ``"missing"``, ``"unfinished"`` (no checksum file) or ``"stale"``.

        Stale: its checksum file records other simulation code than this call's.
        """
        return {
            path: "missing"
            if not os.path.exists(path)
            else "unfinished"
            if not os.path.exists(f"{path}.sha256")
            else "stale"
            for path in self.to_simulate
        }

    def line(self) -> str:
        """The plan line printed at the start of the call (:func:`stickslip.workflow.planning.describe`)."""
        curves = {name: grid.describe_curves() for name, (_, grid) in self.runs.items()}
        return describe(self.cost, curves, self.reasons)

    def product_files(self, run: str) -> list[str]:
        """Every product of one run: what ``rule all`` asks for of it."""
        return [path for files in self.products[run].values() for path in files]

    # -- the rules' inputs and parameters ---------------------------------------------------

    def kept(self, path) -> bool:
        """Whether an input a real run writes before its jobs (a stamp, a table, a request) is an input of this call.

        A dry run writes none, and leaves out one that is not there yet: what
        depends on it is then missing too (or was made before it existed), and
        runs anyway.
        """
        return not self.dry_run or Path(path).exists()

    @staticmethod
    def stamp_path(part: str, run: str, label: str | None = None) -> str:
        """The stamp of a run's configuration of ``part`` (:data:`CONFIG_PARTS`; ``forces``: of force table ``label``)."""
        return f"results/{run}/stamps/forces/{label}.json" if part == "forces" else f"results/{run}/stamps/{part}.json"

    @staticmethod
    def code_stamp_path(script: str, run: str) -> str:
        """The stamp of the code of ``script`` (:data:`RULE_SCRIPTS`) in a run."""
        return f"results/{run}/stamps/code/{script}.json"

    @staticmethod
    def points_record(run: str) -> str:
        """The list of a run's points that no batch of this call simulates, and their checksums."""
        return f"results/{run}/points.txt"

    def stream_setting(self, run: str) -> dict:
        """``{"stream": N}`` for a run on a force stream other than 1, else ``{}`` (the settings as before streams)."""
        stream = self.runs[run][1].stream
        return {} if stream == 1 else {"stream": stream}

    def part(self, part: str, run: str, label: str | None = None) -> dict:
        """What the stamp of a run's ``part`` records, and the rule that reads it gets as params.

        ``dataset`` is what defines the dataset (fit and figure settings do
        not; ``stream`` only where the run sets it, so that a run without it
        keeps its stamp); ``trace`` the first curve, the trace settings and
        its distribution's compact spec; ``forces`` the spec of force table
        ``label`` and the forces settings.
        """
        config, grid = self.runs[run]
        if part == "config":
            return config
        if part == "dataset":
            return {key: config[key] for key in ("name", "description", "grid", "stream") if key in config}
        if part == "forces":
            return {"spec": grid.distributions[label].compact_spec, "forces": config["forces"]} | self.stream_setting(
                run
            )
        if part == "trace":
            curve = grid.curves()[0]
            spec = grid.distributions[curve["distribution"]].compact_spec
            return curve | config["trace"] | {"spec": spec} | self.stream_setting(run)
        if part == "reconcile":
            return {"fit": config["fit"], "reconcile": config["reconcile"]}
        if part in CONFIG_PARTS:
            return config[part]
        raise KeyError(f"{part!r} is no part of a run's configuration ({', '.join(CONFIG_PARTS)})")

    def table_inputs(self, *specs) -> list[str]:
        """The table files the compact specs name, that are inputs of this call (:meth:`kept`)."""
        return [path for path in map(table_path, specs) if path is not None and self.kept(path)]

    def batch_request(self, batch: str) -> dict:
        """A batch's points (paths) and estimated seconds: planned here, or read from its request (a cluster job)."""
        if batch in self.batches:
            return request(self.batches[batch], self.call)
        return json.loads(Path(self.request_path(batch)).read_text())

    @staticmethod
    def request_path(batch: str) -> str:
        """A batch's request: its points, for its job."""
        return f"results/batches/{batch}.request.json"

    @staticmethod
    def batch_record(batch: str) -> str:
        """What a batch's job writes last: the batch is done."""
        return f"results/batches/{batch}.json"

    def batch_specs(self, batch: str) -> dict:
        """Distribution id -> compact spec, for the distributions a batch's points name."""
        ids = sorted({self.point_paths[path].distribution for path in self.batch_request(batch)["points"]})
        return {id_: self.spec_of_id[id_] for id_ in ids}

    def dataset_inputs(self, run: str) -> list[str]:
        """What a run's dataset waits for: its points record, and the request and record of each batch that simulates one of its other points."""
        inputs = [self.points_record(run)] if self.records.get(run) else []
        for path in self.run_point_files[run]:
            if path in self.batch_of:
                batch = self.batch_of[path]
                inputs += [self.request_path(batch)] if self.kept(self.request_path(batch)) else []
                inputs += [self.batch_record(batch)]
        return list(dict.fromkeys(inputs))

    # -- what a real run writes before its jobs ---------------------------------------------

    def _refuse_in_a_dry_run(self, what: str) -> None:
        if self.dry_run:
            raise RuntimeError(f"a dry run writes nothing: {what} are written by a real run only")

    def write_stamps(self, lock_dir=SNAKEMAKE_LOCKS) -> list[str]:
        """Rewrite the stamps that differ (:func:`stickslip.workflow.stamps.refresh_config_stamps`); those it rewrote.

        Raises :class:`stickslip.workflow.stamps.StampConflict`, writing
        nothing, if a running call uses one to rewrite.
        """
        self._refuse_in_a_dry_run("stamps")
        return refresh_config_stamps(self.stamps, lock_dir=lock_dir)

    def write_force_tables(self) -> None:
        """Store each empirical density's table once, under its sha256 (:func:`stickslip.forces.tables.store_table`)."""
        self._refuse_in_a_dry_run("force tables")
        for _, grid in self.runs.values():
            for distribution in grid.distributions.values():
                store_table(distribution, "results")

    def write_points_records(self) -> None:
        """Write each run's points record (:func:`stickslip.products.integrity.write_points_record`).

        A run with points to simulate has its dataset made again: one dated
        ahead is dated now, else it would look newer than this call's batch
        requests.
        """
        self._refuse_in_a_dry_run("points records")
        for name in self.runs:
            record, dataset = self.points_record(name), f"results/{name}/dataset.nc"
            write_points_record(self.records[name], record, dataset, pending=self.pending(name))
            if self.pending(name):
                redate_future(dataset)

    def write_batch_requests(self) -> None:
        """Write each batch's request, and remove the record an earlier call left for the same batch.

        The request is newer than the datasets of its points' runs, which are
        out of date, and names this call (:attr:`call`): one an earlier call
        wrote for the same points held other bytes, and Snakemake passes over
        an input that is newer but holds the bytes it held when the dataset
        was last made.
        """
        self._refuse_in_a_dry_run("batch requests")
        for name, batch in self.batches.items():
            Path(self.batch_record(name)).unlink(missing_ok=True)
            write_text(json.dumps(request(batch, self.call)) + "\n", Path(self.request_path(name)))

    def write_for_dry_run(self) -> None:
        """What a dry run writes so that its job table is a real run's: points records, and requests where a dataset waits.

        Each run's points record (as :meth:`write_points_records`, which
        writes none for a run without finished points), and the request of
        each batch whose points a run's existing dataset waits for: that
        dataset is out of date, and Snakemake reruns an existing output only
        for an input newer than it (a missing batch record it does not count,
        when nothing else needs the dataset to run). No batch record is
        removed, no stamp or table written.
        """
        if not self.dry_run:
            raise RuntimeError("a real run writes what it must before its jobs: write_before_jobs")
        for name in self.runs:
            write_points_record(self.records[name], self.points_record(name), f"results/{name}/dataset.nc")
        waiting: dict[str, set] = {}  # batch -> the runs whose datasets wait for it
        for name in self.runs:
            for path in self.run_point_files[name]:
                if path in self.batch_of:
                    waiting.setdefault(self.batch_of[path], set()).add(name)
        for name, batch in self.batches.items():
            if any(Path(f"results/{run}/dataset.nc").exists() for run in waiting[name]):
                write_text(json.dumps(request(batch, self.call)) + "\n", Path(self.request_path(name)))

    def write_before_jobs(self, lock_dir=SNAKEMAKE_LOCKS) -> None:
        """Everything a real run writes before its jobs, stamps first: a call a running call's lock refuses writes nothing."""
        self.write_stamps(lock_dir)
        self.write_force_tables()
        self.write_points_records()
        self.write_batch_requests()

    def dry_run_notes(self) -> list[str]:
        """What a real run would rewrite before its jobs that a dry run leaves as it is, one line each.

        Stamps that differ from what this call records (what depends on them
        reruns), and the records of batches an earlier call finished for the
        same points (they are simulated again).
        """
        notes = [
            f"stickslip: {path} would change: a real run reruns what depends on it"
            for path, content in self.stamps.items()
            if Path(path).exists() and refresh_config_stamp(content, path, write=False)
        ]
        notes += [
            f"stickslip: {self.batch_record(name)} is an earlier call's: a real run simulates its points again"
            for name in self.batches
            if Path(self.batch_record(name)).exists()
        ]
        return notes
