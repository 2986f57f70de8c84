"""What a user sees, where it takes another process: scripts/in_venv.py run from elsewhere, the plan of a dry run."""

from __future__ import annotations

import re
import subprocess
import sys

import yaml
from runs import REPO, TINY_CONSOLE, copy_workflow, snakemake


def test_in_venv_keeps_the_callers_working_folder(tmp_path):
    (tmp_path / "my_script.py").write_text("import os, sys\nprint(os.getcwd(), sys.prefix)\n")
    out = subprocess.run(
        [sys.executable, str(REPO / "scripts/in_venv.py"), "python", "my_script.py"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    cwd, prefix = out.stdout.split()
    assert cwd == str(tmp_path.resolve())
    assert prefix == str(REPO / ".venv")  # and in the project's environment


def test_a_users_configfile_plans_its_own_points_only(tmp_path):
    workdir = copy_workflow(tmp_path / "wf")
    mine = {"name": "mine", "grid": {"T": [0.3, 0.5, 0.7], "intervals": [20000], "replicas": [4]}}
    (workdir / "my.yaml").write_text(yaml.safe_dump(mine))
    out = snakemake(workdir, "-n", "--configfile", "my.yaml")
    (line,) = [line for line in out.stderr.splitlines() if line.startswith("stickslip: ")]
    assert line.startswith("stickslip: 3 points, 3 to simulate in ")
    assert line.endswith("; run mine: 1 curve (distribution mueth), from --configfile my.yaml")
    assert "reconcile" not in line


def _damage(point):
    """Flip one byte in the middle of a point, its size and time kept (only its checksum tells)."""
    import os

    stat = point.stat()
    data = bytearray(point.read_bytes())
    data[len(data) // 2] ^= 0xFF
    point.write_bytes(bytes(data))
    os.utime(point, ns=(stat.st_atime_ns, stat.st_mtime_ns))


CONFIG = "--configfile=config/test.yaml"


def test_a_successful_run_prints_a_concise_console(tiny_run):
    # The whole tiny run, as the shared fixture ran it (tests/runs.py).
    lines = (tiny_run / TINY_CONSOLE).read_text().splitlines()
    assert len(lines) <= 40, "\n".join(lines)
    assert sum(line.startswith("stickslip: ") and " points" in line for line in lines) == 1  # the plan
    progress = [line for line in lines if " jobs done (" in line]
    assert progress and re.match(r"stickslip: (\d+) of \1 jobs done \(100 %\) in ", progress[-1])
    assert not any(line.startswith(("rule ", "localrule ", "Finished jobid", "Shell command")) for line in lines)


def test_a_failed_run_shows_the_failing_jobs_error_and_log(tiny_run_copy):
    point = sorted((tiny_run_copy / "results/points").rglob("T*.nc"))[1]
    _damage(point)
    out = snakemake(tiny_run_copy, "--cores", "1", CONFIG, "--forcerun", "aggregate", check=False)
    text = out.stdout + out.stderr
    assert out.returncode != 0
    assert "Error in rule aggregate:" in text and "log: results/logs/test/aggregate.log" in text
    assert "CRITICAL CorruptPoint" in text  # the job's log, shown (show-failed-logs)
    assert str(point.relative_to(tiny_run_copy)) in text
