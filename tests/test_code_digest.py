"""Code digests follow the import graph: an edit reruns exactly the rules whose scripts load it."""

import json
import subprocess
import sys
from pathlib import Path

from stickslip import provenance
from stickslip.provenance import PACKAGE_DIR, code_digest, imported_modules, module_closure

ROOT = Path(__file__).resolve().parents[1]
PIPELINE_SCRIPTS = sorted(path for path in (ROOT / "scripts").glob("*.py") if path.name != "in_venv.py")


def test_imported_modules_reads_every_import_form():
    source = """
import stickslip
import stickslip.forces
from stickslip.grid import POINT_PATTERN
from stickslip import io, __version__
from . import laws
from .fitting import fit_all
import numpy
from numpy import array

def lazy():
    from stickslip.plotting import save_figure

def __getattr__(name):
    from stickslip import wall_law
"""
    assert imported_modules(source) == {"__init__", "forces", "grid", "io", "laws", "fitting", "plotting"}


def _package(directory, modules):
    directory.mkdir()
    for name, source in modules.items():
        (directory / f"{name}.py").write_text(source)
    return directory


def test_an_edit_changes_exactly_the_digests_of_scripts_that_load_it(tmp_path):
    # a imports b, b imports c (lazily), d imports nothing; scripts load a, d, and c.
    package = _package(
        tmp_path / "pkg",
        {
            "__init__": "",
            "a": "from .b import f\n",
            "b": "def f():\n    from . import c\n",
            "c": "X = 1\n",
            "d": "Y = 2\n",
        },
    )
    scripts = {}
    for name, source in {
        "uses_a": "from stickslip.a import f\n",
        "uses_d": "import stickslip.d\n",
        "uses_c": "from stickslip import c\n",
    }.items():
        scripts[name] = tmp_path / f"{name}.py"
        scripts[name].write_text(source)
    assert module_closure(scripts["uses_a"].read_text(), package) == ["__init__", "a", "b", "c"]

    def digests():
        return {name: code_digest(path, package) for name, path in scripts.items()}

    for edited, expect_changed in {
        "c": {"uses_a", "uses_c"},
        "a": {"uses_a"},
        "d": {"uses_d"},
        "__init__": set(scripts),
    }.items():
        before = digests()
        with open(package / f"{edited}.py", "a") as handle:
            handle.write("# edited\n")
        provenance._imports_of_file.cache_clear()
        after = digests()
        assert {name for name in scripts if before[name] != after[name]} == expect_changed, edited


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


def test_every_rule_with_a_script_passes_its_code_digest():
    """No rule's script can change what it loads without the rule seeing it."""
    import re

    for path in [ROOT / "Snakefile", *sorted((ROOT / "rules").glob("*.smk"))]:
        for rule, body in re.findall(r"^rule (\w+):\n(.*?)(?=^rule |\Z)", path.read_text(), re.S | re.M):
            script = re.search(r'script:\s+"\.\./scripts/(\w+)\.py"', body)
            if script:
                assert f'code=code_digest(SCRIPTS / "{script.group(1)}.py")' in body, rule
