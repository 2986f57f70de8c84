"""The package's import graph: acyclic, lazy imports included, and flowing one way along the data's stages.

The stages, in the order the data go through them, are the subpackages of
:data:`STAGES`; a module imports only from its own stage or earlier ones, and
from the base modules (``storage``, ``netcdf``, ``logs``, ``provenance``, ...), which import no stage.
The command line (``cli``) sits above every stage. A stage split into rooms
(``analysis``: the fits, the wall law, ...) orders its rooms the same way.
"""

import ast
import functools
from graphlib import CycleError, TopologicalSorter

import pytest

from stickslip.code_digests import PACKAGE_DIR, imported_modules

#: The base modules first, then the stages in the data's order, then the command line.
STAGES = (
    "base",
    "forces",
    "model",
    "simulation",
    "products",
    "analysis",
    "analysis.fitting",
    "analysis.wall_law",
    "analysis.comparison",
    "analysis.checks",
    "analysis.reconciliation",
    "flows",
    "reports",
    "figures",
    "workflow",
    "benchmarks",
    "command",
)
COMMAND = {"cli", "__main__"}


def _module_names():
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        parts = path.relative_to(PACKAGE_DIR).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts) or "__init__", path


@functools.cache
def import_graph() -> dict[str, set[str]]:
    """Module -> the package modules it can import, in functions and a module-level ``__getattr__`` too.

    Built once per process, as each module's tree (:func:`_tree`), for the tests that read them: do not change it.
    """
    return {
        name: imported_modules(path.read_text(), PACKAGE_DIR, name, getattr_imports=True) - {name}
        for name, path in _module_names()
    }


@functools.cache
def _tree(path) -> ast.Module:
    """The syntax tree of a source file, parsed once per process: do not change it."""
    return ast.parse(path.read_text())


@functools.cache
def _nodes(path) -> tuple[ast.AST, ...]:
    """Every node of a source file's tree (``ast.walk``), listed once per process."""
    return tuple(ast.walk(_tree(path)))


def stage_of(module: str) -> str:
    """The stage of a module: its room (``analysis.fitting``) where its stage has rooms, else its subpackage."""
    parts = module.split(".")
    if parts[0] in COMMAND:
        return "command"
    room = ".".join(parts[:2])
    if room in STAGES:
        return room
    return parts[0] if parts[0] in STAGES else "base"


def test_the_graph_sees_every_module_and_the_stages_are_the_subpackages():
    graph = import_graph()
    assert {"forces.distributions", "model.laws", "analysis.wall_law.law", "workflow.planning", "cli"} <= set(graph)
    subpackages = {path.parent.name for path in PACKAGE_DIR.glob("*/__init__.py")}
    assert subpackages == {stage.split(".")[0] for stage in STAGES} - {"base", "command"}
    rooms = {f"analysis.{path.parent.name}" for path in (PACKAGE_DIR / "analysis").glob("*/__init__.py")}
    assert rooms == {stage for stage in STAGES if stage.startswith("analysis.")}
    assert {path.stem for path in (PACKAGE_DIR / "analysis").glob("*.py")} == {"__init__"}  # every module in a room
    # relative imports resolved, across rooms too
    assert graph["analysis.checks.limits"] >= {"analysis.fitting.least_squares", "model.laws"}


def test_the_import_graph_is_acyclic():
    try:
        tuple(TopologicalSorter(import_graph()).static_order())
    except CycleError as error:
        pytest.fail(f"import cycle: {' -> '.join(error.args[1])}")


def test_imports_flow_one_way_along_the_stages():
    backwards = [
        f"{module} ({stage_of(module)}) imports {target} ({stage_of(target)})"
        for module, targets in import_graph().items()
        for target in targets
        if target != "__init__" and STAGES.index(stage_of(target)) > STAGES.index(stage_of(module))
    ]
    assert backwards == []


def test_no_module_imports_a_private_name_of_another():
    """Neither ``from .x import _y`` nor ``x._y`` on an imported package module, in the package and the scripts."""
    sources = [path for _, path in _module_names()] + sorted((PACKAGE_DIR.parents[1] / "scripts").glob("*.py"))
    found = []
    for path in sources:
        modules = set()
        for node in _nodes(path):
            if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("stickslip")):
                for alias in node.names:
                    if alias.name.startswith("_") and not alias.name.startswith("__"):
                        found.append(f"{path.name}:{node.lineno} imports {alias.name}")
                    modules.add(alias.asname or alias.name)
        for node in _nodes(path):
            if (
                isinstance(node, ast.Attribute)
                and isinstance(node.value, ast.Name)
                and node.value.id in modules
                and node.attr.startswith("_")
                and not node.attr.startswith("__")
            ):
                found.append(f"{path.name}:{node.lineno} uses {node.value.id}.{node.attr}")
    assert found == []


def _module_level_names(path) -> set[str]:
    names = set()
    for node in _tree(path).body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Assign):
            names |= {target.id for target in node.targets if isinstance(target, ast.Name)}
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return {name for name in names if not name.startswith("_")}


def test_no_public_name_means_two_things():
    """A public name is defined in one module only (``main``, each program's entry point, aside)."""
    where: dict[str, list[str]] = {}
    for module, path in _module_names():
        for name in _module_level_names(path) - {"main"}:
            where.setdefault(name, []).append(module)
    assert {name: modules for name, modules in where.items() if len(modules) > 1} == {}


def test_no_package_module_shadows_the_standard_library():
    import sys

    shadowing = {module for module, _ in _module_names() if module.split(".")[-1] in sys.stdlib_module_names}
    assert shadowing == set()


def test_missing_numbers_are_converted_in_one_place():
    """Only ``storage`` defines a NaN/None converter; every module uses its ``none_for_nan`` and ``nan_for_none``."""
    import re

    converters = re.compile(r"^_?(nan|none)_(for|to|if)_(nan|none|null)$")
    found = []
    for module, path in _module_names():
        for node in _nodes(path):
            if isinstance(node, ast.FunctionDef) and converters.match(node.name):
                found.append(f"{module}.{node.name}")
    assert sorted(found) == ["storage.nan_for_none", "storage.none_for_nan"]
