"""What only a new interpreter shows: what a module loads, process-wide state, the command as a program.

Each test starts one or a few fresh Python processes, with this checkout's
sources first on the path: the import graph as a point job sees it, the
umask and SIGTERM (process-wide, so not to be changed inside the test
process), and ``python -m stickslip`` run as a user runs it.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time

import pytest
from runs import REPO

import stickslip
from stickslip.code_digests import PACKAGE_DIR, module_closure
from stickslip.model import laws

SRC = REPO / "src"
TINY = ["--intervals", "300", "--burn-in", "20", "--replicas", "3", "--seed", "7"]
PIPELINE_SCRIPTS = sorted(path for path in (REPO / "scripts").glob("*.py") if path.name != "in_venv.py")


# -- the command as a program --------------------------------------------------------


def run_module(*args: str) -> subprocess.CompletedProcess:
    """``python -m stickslip ARGS`` in a fresh interpreter, this checkout's sources first."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(SRC), os.environ.get("PYTHONPATH")])))
    return subprocess.run(
        [sys.executable, "-m", "stickslip", *args], capture_output=True, text=True, env=env, timeout=300
    )


def test_python_dash_m_stickslip_runs_as_a_program(tmp_path):
    # Few calls: each fresh interpreter pays for importing numba and xarray.
    path = tmp_path / "run.nc"
    result = run_module("simulate", "0.4", *TINY, "--output", str(path))
    assert result.returncode == 0, result.stderr
    info = run_module("info", str(path))
    assert info.returncode == 0, info.stderr
    assert "velocity_mean (T, replica)" in info.stdout
    usage = run_module("simulate", "0.5", "--bogus")
    assert usage.returncode == 2 and "unrecognized arguments: --bogus" in usage.stderr


# -- what a module loads ---------------------------------------------------------------


# Run in one interpreter that imports the heavy third-party packages once and
# forks a child per script, so that each child starts with no stickslip module
# loaded and the probe costs little more than one script's imports.
_PROBE = """
import json, os, sys
import matplotlib, netCDF4, numba, numpy, scipy.optimize, scipy.stats, xarray, yaml
result = {}
for name, imports in json.loads(sys.argv[1]).items():
    read, write = os.pipe()
    if os.fork() == 0:
        os.close(read)
        exec(imports)
        names = [m for m in sys.modules if m.split(".")[0] == "stickslip"]
        loaded = sorted(m.split(".", 1)[1] if "." in m else "__init__" for m in names)
        os.write(write, json.dumps(loaded).encode())
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as pipe:
        result[name] = json.loads(pipe.read())
    os.wait()
print(json.dumps(result))
"""


def test_closure_covers_every_module_a_script_loads():
    """What each script's top-level imports load at run time is within its digest's module set."""
    imports = {
        script.name: "\n".join(
            line for line in script.read_text().splitlines() if line.startswith(("import stickslip", "from stickslip"))
        )
        for script in PIPELINE_SCRIPTS
    }
    probe = subprocess.run(
        [sys.executable, "-c", _PROBE, json.dumps(imports)], capture_output=True, text=True, check=True
    )
    loaded = json.loads(probe.stdout)
    assert set(loaded) == set(imports)
    for script in PIPELINE_SCRIPTS:
        assert loaded[script.name], script.name  # the probe saw the package at all
        assert set(loaded[script.name]) <= set(module_closure(script.read_text(), PACKAGE_DIR)), script.name


def test_a_point_job_of_the_default_distribution_loads_no_xarray_pandas_or_scipy_stats(tmp_path):
    """What scripts/simulate.py does loads no xarray, pandas or scipy.stats.

    It does load scipy.special and scipy.integrate (the force families) and
    scipy.linalg (numba's BLAS check, and scipy.integrate's imports): once a
    process, which a batch of points pays once.
    """
    code = (
        "import sys\n"
        "from stickslip.netcdf import write_numeric_dataset\n"
        "from stickslip.simulation.replicas import simulate_dict\n"
        "for stream in (1, 2):\n"
        "    point = simulate_dict([0.5], mu=0.6, intervals=1000, replicas=2, stream=stream)\n"
        f"    write_numeric_dataset(point, {str(tmp_path / 'point.nc')!r})\n"
        "heavy = ('scipy.stats', 'xarray', 'pandas')\n"
        "print(sorted(m for m in sys.modules if m.startswith(heavy)))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out


def test_wall_law_is_the_top_level_export_whichever_module_is_imported_first():
    # The model's laws no longer re-export WallLaw (that closed an import cycle): stickslip.WallLaw is its one alias.
    for first in ("stickslip.analysis.wall_law.law", "stickslip.model.laws", "stickslip"):
        code = (
            f"import {first}; from stickslip import WallLaw; import stickslip.analysis.wall_law.law; "
            "assert WallLaw is stickslip.analysis.wall_law.law.WallLaw"
        )
        subprocess.run([sys.executable, "-c", code], check=True, cwd=REPO)
    with pytest.raises(AttributeError, match="has no attribute 'WallLaw'"):
        laws.WallLaw  # noqa: B018


def test_a_symbol_changed_in_its_record_reaches_every_report(tmp_path):
    # Edit the one line of alpha's record in a copy of the package, then build reports with the copy.
    package = tmp_path / "stickslip"
    shutil.copytree(os.path.dirname(stickslip.__file__), package, ignore=shutil.ignore_patterns("__pycache__"))
    source = (package / "model/constants.py").read_text()
    record = 'Constant("alpha", "α", r"$\\alpha$"'
    assert source.count(record) == 1
    (package / "model/constants.py").write_text(source.replace(record, 'Constant("alpha", "ALPHA", r"$A$"'))
    code = """
from stickslip.analysis.comparison import paper as comparison
from stickslip.analysis.reconciliation import verdicts
from stickslip.analysis.checks import summary
from stickslip.reports import comparison as comparison_report, limits
from stickslip.model import constants, laws
from stickslip.figures import paper
from stickslip import render
assert constants.SYMBOLS["alpha"] == comparison.SYMBOLS["alpha"] == verdicts.SYMBOLS["alpha"] == "ALPHA"
assert "ALPHA" in laws.LAWS["eq1"].limits["T'->1"] and constants.CONSTANTS["alpha"].latex == "$A$"
text = render.markdown([*comparison_report._precision_section({"max_relative_se_velocity": 0.01, "T_at_max_relative_se": 0.5,
    "n_T": 3, "T_min": 0.1, "T_max": 0.9, "alpha_half_width": 0.1, "beta_half_width": 0.2}),
    *comparison_report._coulomb_limit_section({"exact": 1, "variance": 1, "alpha_c1": 1, "ratio": 1, "c1_forced": 1, "c1": 1}),
    *limits._eq1_limit_section({"curves": []})])
assert "α" not in text and text.count("ALPHA") == 5, text
"""
    env = os.environ | {"PYTHONPATH": os.pathsep.join([str(tmp_path), *sys.path])}
    subprocess.run([sys.executable, "-c", code], check=True, env=env, cwd=tmp_path)


# -- process-wide state: umask and signals ------------------------------------------------


UMASKS = (0o022, 0o027, 0o077)


def test_products_get_the_mode_open_would_give(tmp_path):
    # In a child process: the umask is process-wide, and setting it here would race with other tests' threads.
    # One child for the three umasks, each writing its own folder: only the child's one thread writes.
    code = f"""
import os, pathlib, sys
sys.path.insert(0, {str(REPO / "tests/unit")!r})
from test_io import _write_each_kind
for umask in {UMASKS!r}:
    os.umask(umask)
    folder = pathlib.Path({str(tmp_path)!r}) / oct(umask)
    folder.mkdir()
    for path in _write_each_kind(folder):
        print(oct(umask), path.name, oct(path.stat().st_mode & 0o777))
    with open(folder / "plain.txt", "w"):
        pass
    print(oct(umask), "plain.txt", oct((folder / "plain.txt").stat().st_mode & 0o777))
"""
    lines = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    modes = {umask: {} for umask in map(oct, UMASKS)}
    for line in lines.splitlines():
        umask, name, mode = line.split()
        modes[umask][name] = mode
    for umask in UMASKS:
        written = modes[oct(umask)]
        assert written.pop("plain.txt") == oct(0o666 & ~umask), oct(umask)
        assert set(written) == {"a.nc", "point.nc", "a.json", "a.md", "fig.pdf", "fig.png"}, oct(umask)
        assert set(written.values()) == {oct(0o666 & ~umask)}, oct(umask)


_WRITER = textwrap.dedent(
    """
    import sys
    import numpy as np
    import xarray as xr
    from stickslip.netcdf import write_dataset

    # Several large variables: writing takes seconds, and between variables
    # control returns to Python, where the SIGTERM handler runs (it would be
    # delayed, not lost, inside one long C call).
    rng = np.random.default_rng(0)
    ds = xr.Dataset({f"x{i}": ("n", rng.random(3_000_000)) for i in range(6)}, attrs={"title": "large"})
    print("writing", flush=True)
    write_dataset(ds, sys.argv[1])
    """
)


def test_sigterm_during_a_write_leaves_no_temporary_file(tmp_path):
    out = tmp_path / "out" / "large.nc"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO / "src"), os.environ.get("PYTHONPATH", "")]))
    process = subprocess.Popen([sys.executable, "-c", _WRITER, str(out)], stdout=subprocess.PIPE, env=env, text=True)
    try:
        assert process.stdout.readline().strip() == "writing"
        deadline = time.monotonic() + 60
        while not list(out.parent.glob(".large.*.tmp.nc")):
            assert process.poll() is None and time.monotonic() < deadline, "the write never started"
            time.sleep(0.01)
        time.sleep(0.3)  # inside the write (the temporary file exists and is being filled)
        process.send_signal(signal.SIGTERM)
        returncode = process.wait(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
    # Killed by SIGTERM, as without the handler, but before the file was complete:
    assert returncode == -signal.SIGTERM
    assert not out.exists(), "the write finished before the signal; the test did not test the interruption"
    assert list(out.parent.iterdir()) == []


# -- scripts run as programs ------------------------------------------------------------


def test_the_shipped_example_file_is_what_its_script_writes(tmp_path):

    out = tmp_path / "again.txt"
    subprocess.run(
        [sys.executable, str(REPO / "scripts/example_force_data.py"), str(out)], check=True, capture_output=True
    )
    assert out.read_bytes() == (REPO / "config/data/mueth-samples.txt").read_bytes()


# -- the suite's own rules -------------------------------------------------------------


def test_a_skipped_system_test_fails_under_ci_and_only_there(tmp_path):
    # tests/system/conftest.py, beside a test that skips, in a pytest of its own.
    system = tmp_path / "system"
    system.mkdir()
    shutil.copy(REPO / "tests/system/conftest.py", system / "conftest.py")
    (system / "test_probe.py").write_text('import pytest\n\n\ndef test_probe():\n    pytest.skip("no such system")\n')
    outcomes = {}
    for ci in ("true", ""):
        result = subprocess.run(
            [
                sys.executable,
                "-m",
                "pytest",
                "-q",
                "-p",
                "no:xdist",
                "-p",
                "no:cacheprovider",
                "-c",
                "/dev/null",
                "system",
            ],
            cwd=tmp_path,
            env=os.environ | {"CI": ci},
            capture_output=True,
            text=True,
        )
        outcomes[ci] = (result.returncode, result.stdout)
    assert outcomes["true"][0] == 1 and "skipped under CI=true" in outcomes["true"][1]
    assert outcomes[""][0] == 0 and "1 skipped" in outcomes[""][1]


def test_no_script_import_loads_scipy_integrate():
    """No script's imports load scipy.integrate: only a partial moment of the mueth family does, when it is taken."""
    imports = "\n".join(
        line
        for script in PIPELINE_SCRIPTS
        for line in script.read_text().splitlines()
        if line.startswith(("import ", "from ")) and "__future__" not in line
    )
    code = f"{imports}\nimport sys\nprint(sorted(m for m in sys.modules if m.startswith('scipy.integrate')))\n"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(SRC), os.environ.get("PYTHONPATH")])))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env).stdout
    assert out.strip() == "[]", out


#: The scripts that draw forces or simulate: the only ones that need the compiled kernels.
SAMPLING_SCRIPTS = {"simulate.py", "trace.py", "phases.py", "forces.py", "example_force_data.py"}


def test_the_jobs_that_draw_nothing_load_no_numba():
    """Reading a distribution's laws (as planning and the analysis jobs do) compiles and loads nothing of numba."""
    imports = "\n".join(
        line
        for script in PIPELINE_SCRIPTS
        if script.name not in SAMPLING_SCRIPTS
        for line in script.read_text().splitlines()
        if line.startswith(("import stickslip", "from stickslip"))
    )
    code = (
        f"{imports}\n"
        "import sys\n"
        "from stickslip.forces.distributions import make_distribution\n"
        "for spec in ({'family': 'mueth'}, {'family': 'mueth', 'truncate': [0.5, None]}, {'family': 'gamma', 'k': 2}):\n"
        "    law = make_distribution(spec)\n"
        "    law.mean, law.variance, law.cdf(0.5)\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'numba'))\n"
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(SRC), os.environ.get("PYTHONPATH")])))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env).stdout
    assert out.strip() == "[]", out
