"""What needs a real process: a job's error in its Snakemake log, and a closed pipe at the command's exit.

The in-process tests of the same fixes are in tests/unit/test_robust_files.py.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

from runs import jobs_planned, snakemake

from stickslip.cli import main
from stickslip.products import integrity

# One value: --configfile takes several, and would swallow the targets after it.
CONFIG = ("--configfile=config/test.yaml",)
DATASET = "results/test/dataset.nc"


def test_a_misnamed_point_fails_aggregate_with_the_remedy_in_its_log_and_verify_removes_it(tiny_run_copy, capsys):
    run = tiny_run_copy
    low, high = sorted((run / "results/points").rglob("T*.nc"))[:2]
    # Another point under this name, its checksum recomputed (and its simulation code kept): the checksums agree.
    shutil.copy(low, high)
    integrity.write_checksum(high, integrity.recorded(low).code)
    relative = str(high.relative_to(run))

    failed = snakemake(run, DATASET, "--cores", "1", *CONFIG, "--forcerun", "aggregate", check=False)
    assert failed.returncode != 0
    log = (run / "results/logs/test/aggregate.log").read_text()
    assert "CRITICAL CorruptPoint" in log and relative in log and "it holds another point" in log
    assert "stickslip verify --remove" in log and "Traceback" in log

    assert main(["verify", str(run / "results")]) == 1
    assert str(high) in capsys.readouterr().out
    assert main(["verify", "--remove", str(run / "results")]) == 0
    assert not high.exists() and low.exists()
    assert jobs_planned(run, *CONFIG, DATASET)["points"] == 1


def test_info_into_a_closed_pipe_exits_quietly(tmp_path):
    path = tmp_path / "run.nc"
    assert main(["simulate", "0.5", "--intervals", "50", "--replicas", "2", "--output", str(path)]) == 0
    read, write = os.pipe()
    os.close(read)  # `| head` that has already gone
    try:
        result = subprocess.run(
            [sys.executable, "-m", "stickslip", "info", str(path)], stdout=write, stderr=subprocess.PIPE, text=True
        )
    finally:
        os.close(write)
    assert result.returncode == 1
    assert result.stderr == ""
