"""What a user sees, where it takes another process: scripts/in_venv.py run from elsewhere, the plan of a dry run."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest
import yaml
from runs import REPO, TINY_CONSOLE, TINY_SIMULATION_CONSOLE, copy_workflow, snakemake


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


@pytest.mark.parametrize("console", [TINY_SIMULATION_CONSOLE, TINY_CONSOLE])
def test_a_successful_run_prints_a_concise_console(tiny_run, console):
    # The tiny run's two calls, as the shared fixtures ran them (tests/runs.py): the one that simulates
    # and the one that makes everything else.
    lines = (tiny_run / console).read_text().splitlines()
    assert len(lines) <= 40, "\n".join(lines)
    assert sum(line.startswith("stickslip: ") and " points" in line for line in lines) == 1  # the plan
    progress = [line for line in lines if " jobs done (" in line]
    assert progress and re.match(r"stickslip: (\d+) of \1 jobs done \(100 %\) in ", progress[-1])
    assert not any(line.startswith(("rule ", "localrule ", "Finished jobid", "Shell command")) for line in lines)
