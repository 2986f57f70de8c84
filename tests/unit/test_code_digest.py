"""Code digests follow the import graph: an edit reruns exactly the rules whose scripts load it."""

from pathlib import Path

from stickslip import code_digests
from stickslip.code_digests import code_digest, imported_modules, module_closure

ROOT = Path(__file__).resolve().parents[2]
PIPELINE_SCRIPTS = sorted(path for path in (ROOT / "scripts").glob("*.py") if path.name != "in_venv.py")


def test_imported_modules_reads_every_import_form(tmp_path):
    package = _tree(
        tmp_path / "pkg",
        {f"{name}.py": "" for name in ("__init__", "forces", "grid", "io", "laws", "fitting", "plotting", "wall_law")},
    )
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
    assert imported_modules(source, package) == {"__init__", "forces", "grid", "io", "laws", "fitting", "plotting"}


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
        code_digests._imports_of_module.cache_clear()
        after = digests()
        assert {name for name in scripts if before[name] != after[name]} == expect_changed, edited


def test_every_rule_with_a_script_passes_its_code_digest_and_depends_on_its_code_stamp():
    """No rule's script can change what it loads without the rule seeing it, with or without .snakemake/."""
    import re

    from stickslip.workflow.call_plan import RULE_SCRIPTS

    common = (ROOT / "rules/common.smk").read_text()
    for path in [ROOT / "Snakefile", *sorted((ROOT / "rules").glob("*.smk"))]:
        for rule, body in re.findall(r"^rule (\w+):\n(.*?)(?=^rule |\Z)", path.read_text(), re.S | re.M):
            script = re.search(r'script:\s+"\.\./scripts/(\w+)\.py"', body)
            if script:
                name = script.group(1)
                assert f'code=CODE["{name}"]' in body and name in RULE_SCRIPTS, rule
                # Its points record the simulation's code; compare's inputs are a function's (comparison_inputs).
                stamped = f'code=code_stamp("{name}")' in body or rule in ("simulate", "compare")
                assert stamped, rule
    assert '"code": code_stamp("compare")(wildcards)' in common


def _tree(root, files):
    """A package folder from ``{"relative/path.py": source}``, subfolders made as needed."""
    for relative, source in files.items():
        path = root / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(source)
    return root


def _staged_package(tmp_path):
    # forces -> model -> (model.constants); analysis stands apart; forces/__init__ imports its families.
    return _tree(
        tmp_path / "pkg",
        {
            "__init__.py": "",
            "forces/__init__.py": "from .families import F\n",
            "forces/families.py": "from ..model import laws\nF = 1\n",
            "model/__init__.py": "",
            "model/laws.py": "def f():\n    from . import constants\n",
            "model/constants.py": "C = 1\n",
            "analysis/__init__.py": "",
            "analysis/fitting.py": "from stickslip.model.constants import C\n",
            "other.py": "Z = 0\n",
        },
    )


def test_imported_modules_follows_subpackages_and_relative_imports(tmp_path):
    package = _staged_package(tmp_path)
    assert imported_modules("from stickslip.forces.families import F\n", package) == {"forces", "forces.families"}
    assert imported_modules("import stickslip.analysis.fitting\n", package) == {"analysis", "analysis.fitting"}
    assert imported_modules("from stickslip.forces import families\n", package) == {"forces", "forces.families"}
    # relative imports resolve from the importing module's own package
    assert imported_modules("from ..model import laws\n", package, "forces.families") == {"model", "model.laws"}
    assert imported_modules("from . import constants\n", package, "model.laws") == {"model", "model.constants"}
    # in a subpackage's __init__, `.` is that subpackage
    assert imported_modules("from .families import F\n", package, "forces") == {"forces", "forces.families"}


def test_closure_follows_subpackages_their_inits_and_relative_imports(tmp_path):
    package = _staged_package(tmp_path)
    closure = module_closure("from stickslip.forces.families import F\n", package)
    assert closure == ["__init__", "forces", "forces.families", "model", "model.constants", "model.laws"]
    assert module_closure("import stickslip.analysis.fitting\n", package) == [
        "__init__",
        "analysis",
        "analysis.fitting",
        "model",
        "model.constants",
    ]


def test_an_edit_in_a_subpackage_changes_the_digests_of_scripts_that_load_it(tmp_path):
    package = _staged_package(tmp_path)
    scripts = {}
    for name, source in {
        "uses_forces": "from stickslip.forces.families import F\n",
        "uses_fitting": "import stickslip.analysis.fitting\n",
        "uses_other": "from stickslip import other\n",
    }.items():
        scripts[name] = tmp_path / f"{name}.py"
        scripts[name].write_text(source)

    def digests():
        return {name: code_digest(path, package) for name, path in scripts.items()}

    for edited, expect_changed in {
        "model/constants.py": {"uses_forces", "uses_fitting"},
        "forces/__init__.py": {"uses_forces"},
        "model/__init__.py": {"uses_forces", "uses_fitting"},
        "analysis/fitting.py": {"uses_fitting"},
        "other.py": {"uses_other"},
    }.items():
        before = digests()
        with open(package / edited, "a") as handle:
            handle.write("# edited\n")
        code_digests._imports_of_module.cache_clear()
        after = digests()
        assert {name for name in scripts if before[name] != after[name]} == expect_changed, edited


def test_every_module_of_the_package_is_read_by_some_closure():
    """Each module file of the installed package, subpackages included, has a name the closure can follow."""
    from stickslip.code_digests import PACKAGE_DIR, module_file

    for path in PACKAGE_DIR.rglob("*.py"):
        relative = path.relative_to(PACKAGE_DIR).with_suffix("")
        parts = relative.parts[:-1] if relative.name == "__init__" else relative.parts
        name = ".".join(parts) or "__init__"
        assert module_file(name, PACKAGE_DIR) == path, name


#: The pipeline's scripts that read a grid (every one but those that only draw or copy a product).
GRID_SCRIPTS = {
    "forces",
    "simulate",
    "aggregate",
    "trace",
    "fit",
    "compare",
    "figures",
    "summary",
    "limits",
    "reconcile",
    "wall_law",
    "phases",
    "flows",
}


def test_an_edit_of_one_of_the_packages_modules_changes_the_digests_of_exactly_the_scripts_that_read_it(tmp_path):
    """Which rules an edit reruns, decided on the package itself (the pipeline tier checks a few through Snakemake)."""
    import shutil

    from stickslip.code_digests import PACKAGE_DIR
    from stickslip.workflow.call_plan import RULE_SCRIPTS, rule_code_digests

    package = Path(shutil.copytree(PACKAGE_DIR, tmp_path / "stickslip", ignore=shutil.ignore_patterns("__pycache__")))

    def digests():
        # A comment changes no module's imports: the closures read once stay right.
        return {script: code_digest(ROOT / "scripts" / f"{script}.py", package) for script in RULE_SCRIPTS}

    figures = {"figures", "figure_constants", "figure_coulomb_limit", "figure_reconcile", "flows_figures", "limits"}
    before = digests()
    for module, expect_changed in {
        "figures/style": figures,
        "analysis/checks/summary": {"summary"},
        # The fits' module: what reruns after them in the DAG (the wall law, the scan figures) reads it not.
        "analysis/fitting/least_squares": {"fit", "compare", "summary", "figures", "limits", "reconcile"},
        # The compiled kernels: the points, the trace and the phases, not the force tables, which never integrate.
        "model/dynamics": {"simulate", "trace", "phases"},
        # The integrators' names and the distributions are read wherever a grid is, the force tables' script among them.
        "model/integrators": GRID_SCRIPTS,
        "forces/distributions": GRID_SCRIPTS,
        "model/asymptotics": {"limits", "summary", "wall_law"},
    }.items():
        path = package / f"{module}.py"
        original = path.read_text()
        path.write_text(original + "\n# an edit\n")
        try:
            changed = {script for script, digest in digests().items() if digest != before[script]}
        finally:
            path.write_text(original)
        assert changed == expect_changed, module
    assert digests() == before  # every module back as it was: no digest changed

    # A script's own edit changes its digest only.
    scripts = Path(shutil.copytree(ROOT / "scripts", tmp_path / "scripts"))
    unedited = rule_code_digests(scripts)
    with open(scripts / "figures.py", "a") as handle:
        handle.write("\n# an edit\n")
    edited = rule_code_digests(scripts)
    assert {script for script in RULE_SCRIPTS if edited[script] != unedited[script]} == {"figures"}
