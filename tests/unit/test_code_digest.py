"""Code digests follow the import graph: an edit reruns exactly the rules whose scripts load it."""

from pathlib import Path

from stickslip import provenance
from stickslip.provenance import code_digest, imported_modules, module_closure

ROOT = Path(__file__).resolve().parents[2]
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


def test_every_rule_with_a_script_passes_its_code_digest():
    """No rule's script can change what it loads without the rule seeing it."""
    import re

    for path in [ROOT / "Snakefile", *sorted((ROOT / "rules").glob("*.smk"))]:
        for rule, body in re.findall(r"^rule (\w+):\n(.*?)(?=^rule |\Z)", path.read_text(), re.S | re.M):
            script = re.search(r'script:\s+"\.\./scripts/(\w+)\.py"', body)
            if script:
                assert f'code=code_digest(SCRIPTS / "{script.group(1)}.py")' in body, rule
